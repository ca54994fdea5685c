from setuptools import setup

package_name = 'quadruped_studies'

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
    description="Studies beyond the thesis: App. E.2's joint models, model ablations, leg stiffness, Tegotae.",
    license='Apache-2.0',
)
