from setuptools import setup

package_name = 'quadruped_analysis'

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
    description='What a trial is and what it measured: trial specification, registered controllers, series, gait metrics, summary (no rclpy).',
    license='Apache-2.0',
)
