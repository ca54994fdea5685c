from setuptools import setup

package_name = 'perturbation'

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
    description='Lateral push of Maufroy 2009 Sec 5.2.1, timed on the swing onset of a leg.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'lateral_push = perturbation.lateral_push_node:main',
        ],
    },
)
