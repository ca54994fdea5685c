from setuptools import setup

# config/ is a link to the repository's config/: the Fast DDS profiles the nodes can run with
package_name = 'quadruped_runtime'

setup(
    name=package_name,
    version='0.2.0',
    packages=[package_name],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', ['config/fastdds_loopback.xml', 'config/fastdds_data_sharing.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='How the project nodes run: executor, main(), QoS profiles, declared parameter tables, stamps, and the lock-step protocol (pure).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
        ],
    },
)
