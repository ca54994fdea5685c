from setuptools import setup

package_name = 'quadruped_recorder'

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
    description='Records every topic of a live rclpy graph to a rosbag2-compatible MCAP bag (sim-time log times), and reads such bags; reusable by any graph.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'recorder = quadruped_recorder.recorder_node:main',
        ],
    },
)
