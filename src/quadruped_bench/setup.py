from setuptools import setup

package_name = 'quadruped_bench'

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
    description='The benchmark: real-time factors of the graph and its limits side by side, the free-running pace against fixed R, DDS transport (quadruped bench).',
    license='Apache-2.0',
)
