from setuptools import setup

package_name = 'quadruped_experiments'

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
    description="The thesis's Chapter 4-5 experiments (figures and tables), ours beside the thesis's.",
    license='Apache-2.0',
)
