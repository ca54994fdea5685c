from setuptools import setup

package_name = 'quadruped_view'

setup(
    name=package_name,
    version='0.2.0',
    packages=[package_name],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='Seeing the robot: /tf records without tf2_msgs, and the live graph in the Foxglove app.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'foxglove_view = quadruped_view.foxglove_node:main',
        ],
    },
)
