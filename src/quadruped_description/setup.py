from setuptools import setup

package_name = 'quadruped_description'

setup(
    name=package_name,
    version='0.2.0',
    packages=[package_name],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/urdf', ['urdf/quadruped.urdf']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description='The thesis quadruped (Maufroy 2009, Table 4.2): URDF, leg kinematics (App. C.3), timing (App. E.1) and the topic conventions; pure Python.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
        ],
    },
)
