"""The walking trial's graph: `ros2 launch quadruped_runners walk.launch.py [pattern:=lng] [coordination:=true]
[push_leg:=HL push_force:=3.0] [out:=bags/my_walk] [foxglove:=8765] [duration:=20.0] [set:="c=0.8 sim.friction=0.8"]`.

The simulator, the four leg controllers, the recorder (and the coordination, the push, the Foxglove view when
asked), with the parameters `quadruped trial --layout nodes` gives them: quadruped_runners.launching decides
every node; this file only hands them to launch_ros. Ctrl-C stops every node; the recorder finalises the bag.
"""
import time
from pathlib import Path

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from quadruped_runners.launching import ARGUMENTS, launch_nodes


def _nodes(context):
    values = {name: LaunchConfiguration(name).perform(context) for name in ARGUMENTS}
    bag = Path(values["out"] or f"bags/launch_{time.strftime('%Y%m%d-%H%M%S')}").absolute()
    return [Node(package=n.package, executable=n.executable, name=n.name, output="screen",
                 parameters=([str(n.params_file)] if n.params_file else []) + [n.params])
            for n in launch_nodes(values, bag)]


def generate_launch_description():
    return LaunchDescription([DeclareLaunchArgument(name, default_value=default, description=text)
                              for name, (default, text) in ARGUMENTS.items()] + [OpaqueFunction(function=_nodes)])
