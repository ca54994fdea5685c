"""`ros2 run tegotae_controller tegotae_controller --ros-args -p leg:=FL`: one leg's Tegotae controller.

The thesis leg controller's node (leg_controller.leg_controller_node: lifecycle, lock-step answers, the
same topics and labels: /<LEG>/leg_state in, /<LEG>/joint_command and /<LEG>/phase_state out) around the
Tegotae core, so the simulator, the recorder, the gait metrics, the bring-up and `quadruped swap` take it
unchanged. Its node is ``tegotae_controller_<LEG>``; its parameters: docs/interfaces.md, config/tegotae.yaml.
`ros2 run tegotae_controller tegotae_controllers [LEG ...]` holds several in one process.
"""
from __future__ import annotations

from leg_controller import leg_controller_node as base

from .controller import TegotaeController
from .params import PARAMETERS, validate


class TegotaeControllerNode(base.LegControllerNode):
    CORE, PARAMETERS, VALIDATE, NAME = TegotaeController, PARAMETERS, staticmethod(validate), "tegotae_controller"
    SHOWN = ("omega", "sigma")


def main(args=None):
    base.main(args, TegotaeControllerNode)


def main_container(args=None):
    base.main_container(args, TegotaeControllerNode)


if __name__ == "__main__":
    main()
