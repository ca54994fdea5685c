from setuptools import setup

# config/ is a link to the repository's config/: the parameter files this package's node reads
package_name = 'quadruped_sim'

setup(
    name=package_name,
    version='0.2.0',
    packages=[package_name],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', ['config/sim.yaml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='PyBullet simulator node of the thesis quadruped: PD actuation at 0.5 ms, lock-step with the leg controllers.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'simulator = quadruped_sim.simulator_node:main',
        ],
    },
)
