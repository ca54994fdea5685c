from setuptools import setup

package_name = 'quadruped_trials'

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
    description='The quadruped command line and its tools: trials, reports, bags, sweeps, experiments, benchmark, live swaps, video, docs.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
        ],
    },
)
