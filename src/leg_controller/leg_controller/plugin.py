"""How `quadruped` finds this controller: the entry point ``quadruped.controllers: thesis`` (setup.py)."""
from quadruped_runtime.controllers import Controller

# Sec 5.4's walking patterns: REF (Table 4.3), LNG (T_sw = 0.25 s with the Fig 4.11 adjustments), FST (beta = 0.60)
CONTROLLER = Controller(
    name="thesis", core="leg_controller.controller:LegController", params="leg_controller.params",
    node="leg_controller.leg_controller_node:LegControllerNode", package="leg_controller",
    executable="leg_controller", container="leg_controllers",
    patterns={"ref": ("ref.yaml",), "lng": ("ref.yaml", "lng.yaml"), "fst": ("ref.yaml", "fst.yaml")},
    speed_knob=("beta", (0.5, 0.55, 0.6, 0.65, 0.7, 0.75)))      # Fig 4.15: beta^ at T_sw 0.15 s, no adjustment
