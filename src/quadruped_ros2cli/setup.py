from setuptools import setup

package_name = 'quadruped_ros2cli'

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
    description="ros2's graph verbs (node, topic, service, param, lifecycle, interface) where ros2cli is not installed, in ros2cli's output format.",
    license='Apache-2.0',
)
