from setuptools import setup

package_name = 'quadruped_sim'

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
    description='PyBullet simulator node of the thesis quadruped: PD actuation at 0.5 ms, lock-step with the leg controllers.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'simulator = quadruped_sim.simulator_node:main'
        ],
    },
)
