"""`ros2 run tegotae_controller tegotae_controller --ros-args -p leg:=FL`: one leg's Tegotae controller.

The shared leg-controller node (quadruped_runtime.leg_node.LegNode: lifecycle, lock-step answers, the
same topics and labels: /<LEG>/leg_state in, /<LEG>/joint_command and /<LEG>/phase_state out) around the
Tegotae core, so the simulator, the recorder, the gait metrics, the bring-up and `quadruped swap` take it
unchanged. Its node is ``tegotae_controller_<LEG>``; its parameters: docs/interfaces.md, config/tegotae.yaml.
`ros2 run tegotae_controller tegotae_controllers [LEG ...]` holds several in one process.
"""
from __future__ import annotations

from quadruped_runtime import leg_node

from .controller import TegotaeController
from .params import PARAMETERS, validate


class TegotaeControllerNode(leg_node.LegNode):
    CORE, PARAMETERS, VALIDATE, NAME = TegotaeController, PARAMETERS, staticmethod(validate), "tegotae_controller"
    SHOWN = ("omega", "sigma")


main, main_container = leg_node.mains(TegotaeControllerNode)      # the console scripts (setup.py)


if __name__ == "__main__":
    main()
