from setuptools import setup

package_name = 'quadruped_runners'

setup(
    name=package_name,
    version='0.2.0',
    packages=[package_name],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', ['launch/walk.launch.py']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    description="The runners of a TrialSpec: the specification itself, the in-process runner, sweeps (Dask), the graph's bring-up as processes or composed, its monitor and lifecycle switcher, and what a recorded run says.",
    license='Apache-2.0',
)
