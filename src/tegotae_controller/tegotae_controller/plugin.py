"""How `quadruped` finds this controller: the entry point ``quadruped.controllers: tegotae`` (setup.py)."""
from quadruped_runtime.controllers import Controller

CONTROLLER = Controller(
    name="tegotae", core="tegotae_controller.controller:TegotaeController", params="tegotae_controller.params",
    node="tegotae_controller.tegotae_node:TegotaeControllerNode", package="tegotae_controller",
    executable="tegotae_controller", container="tegotae_controllers", files=("tegotae.yaml",),
    speed_knob=("omega", (8.0, 12.5, 20.0, 30.0, 40.0, 50.0)))   # its intrinsic frequency (rad/s)
