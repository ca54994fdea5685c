from setuptools import setup

package_name = 'leg_controller'

setup(
    name=package_name,
    version='0.1.0',
    packages=[package_name],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='Leg controller of Maufroy 2009 Sec 4.4: phase oscillator, App. C trajectories, load-based stance/swing transitions.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'leg_controller = leg_controller.leg_controller_node:main'
        ],
    },
)
