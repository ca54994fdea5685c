from setuptools import setup

package_name = 'quadruped_testing'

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
    description='Launch-free pytest node tests: isolated rclpy contexts, ros2 run processes, a lock-step simulator harness.',
    license='Apache-2.0',
    entry_points={
        'pytest11': [
            'quadruped_testing = quadruped_testing.plugin',
        ],
    },
)
