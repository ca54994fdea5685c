from setuptools import setup

package_name = 'quadruped_trials'

setup(
    name=package_name,
    version='0.2.0',
    packages=[package_name, package_name + '.experiments'],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='Walking trials of the whole graph: bring-up, reports, figures, experiments, benchmark, live swaps; the quadruped CLI.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
        ],
    },
)
