from setuptools import setup

# config/ is a link to the repository's config/: the parameter file this package's node reads
package_name = 'tegotae_controller'

setup(
    name=package_name,
    version='0.2.0',
    packages=[package_name],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', ['config/tegotae.yaml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='Tegotae leg controller (Owaki et al. 2013, Owaki & Ishiguro 2017) with the thesis leg controller\'s interfaces.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'tegotae_controller = tegotae_controller.tegotae_node:main',
            'tegotae_controllers = tegotae_controller.tegotae_node:main_container',
        ],
        'quadruped.controllers': [
            'tegotae = tegotae_controller.plugin:CONTROLLER',
        ],
    },
)
