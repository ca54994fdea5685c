from setuptools import setup

# config/ is a link to the repository's config/: the parameter files this package's node reads
package_name = 'leg_controller'

setup(
    name=package_name,
    version='0.2.0',
    packages=[package_name],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', ['config/ref.yaml', 'config/lng.yaml', 'config/fst.yaml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='Leg controller of Maufroy 2009 Sec 4.4: phase oscillator, App. C trajectories, load-based stance/swing transitions.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'leg_controller = leg_controller.leg_controller_node:main',
            'leg_controllers = leg_controller.leg_controller_node:main_container',
        ],
        'quadruped.controllers': [
            'thesis = leg_controller.plugin:CONTROLLER',
        ],
    },
)
