"""What nodes agree on besides topics, spelled once (quadruped_description.interface), and a leg node's name as
every place that needs it has it."""
from importlib import import_module
from importlib.metadata import entry_points

import pytest

from quadruped_description import interface
from quadruped_description.model import LEGS
from quadruped_runtime.controllers import ControllerCore, core_mismatches, registry


@pytest.mark.parametrize("leg", LEGS)
def test_a_command_entry_names_its_leg_and_nothing_else_does(leg):
    assert interface.diag_command_leg(interface.diag_command(leg)) == leg
    for other in (interface.DIAG_LOCKSTEP, interface.RECORDER, f"simulator: {leg} commands", "simulator: XX command"):
        assert interface.diag_command_leg(other) is None


def test_the_simulator_services_are_its_node_names():
    assert interface.SIMULATOR_PAUSE == f"/{interface.SIMULATOR}/pause"
    assert interface.SIMULATOR_RESET == f"/{interface.SIMULATOR}/reset"


@pytest.mark.parametrize("name", sorted(registry()))
def test_a_controllers_node_name_prefix_is_its_executable_and_its_node_class_name(name):
    """Ownership of a leg goes by the node's name (<prefix>_<LEG>): the registry's prefix, the node class's NAME
    and the console script `ros2 run` starts must be one name."""
    c = registry()[name]
    module, _, cls = c.node.partition(":")
    node_class = getattr(import_module(module), cls)
    assert node_class.NAME == c.prefix
    if c.package is not None:
        scripts = {e.name: e.value for e in entry_points(group="console_scripts")}
        assert c.executable in scripts and scripts[c.executable].startswith(module + ":"), scripts.get(c.executable)


@pytest.mark.parametrize("name", sorted(registry()))
def test_every_registered_core_satisfies_the_controller_protocol(name):
    from quadruped_runners.spec import build
    from quadruped_runtime.controllers import make_core
    core = make_core(build("ref", controllers=[name] if name != "thesis" else []).legs["FL"])
    assert isinstance(core, ControllerCore) and core_mismatches(core) == []


def test_a_core_that_differs_is_told_how():
    class Wrong:
        params = {}

        def step(self, dt, angles, f_n):
            pass

        def update(self, changes):
            pass
    assert core_mismatches(Wrong()) == ["no take_over", "step(dt, angles, f_n): expected (dt, theta, f_n, omega_mod, "
                                        "chi_mod)"]
    assert not isinstance(Wrong(), ControllerCore)
