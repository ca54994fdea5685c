from setuptools import setup

package_name = 'coordination'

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
    description='Ascending coordination of Maufroy 2009 Sec 5.3 (Eq 5.2-5.4): hind-leg phase modulates the ipsilateral foreleg.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'ascending_coordination = coordination.coordination_node:main',
        ],
    },
)
