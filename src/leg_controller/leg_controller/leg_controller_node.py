"""`ros2 run leg_controller leg_controller --ros-args -p leg:=FL`: one leg's controller (thesis Sec 4.4).

The shared leg-controller node (quadruped_runtime.leg_node.LegNode: lifecycle, lock-step answers, the
per-leg topics of docs/interfaces.md) around the thesis's core. `ros2 run leg_controller leg_controllers
[LEG ...]` holds several in one process.
"""
from __future__ import annotations

from quadruped_runtime import leg_node

from .controller import LegController
from .params import PARAMETERS, validate


class LegControllerNode(leg_node.LegNode):
    CORE, PARAMETERS, VALIDATE, NAME = LegController, PARAMETERS, staticmethod(validate), "leg_controller"
    SHOWN = ("stance_exit",)


main, main_container = leg_node.mains(LegControllerNode)      # the console scripts (setup.py)


if __name__ == "__main__":
    main()
