"""node_main.run, the main() every node executable shares: how a node process ends."""
import subprocess
import sys
import textwrap

import pytest

# A node whose first timer tick fails the way a signal can make rclpy fail: pybind11 turns a
# KeyboardInterrupt raised inside rclpy's C++ message conversion into a RuntimeError.
SCRIPT = textwrap.dedent("""
    import os, signal, sys, time
    from rclpy.node import Node
    from quadruped_runtime.node_main import UNINTERRUPTED, run

    SIGNAL = sys.argv[1] == "signal"
    GUARDED = sys.argv[1] == "guarded"
    ERROR = {"RuntimeError": RuntimeError, "ValueError": ValueError}[sys.argv[2]]

    class Probe(Node):
        def __init__(self):
            super().__init__("node_main_probe")
            self.create_timer(0.01, self.tick)

        def tick(self):
            if GUARDED:      # a message being written to a bag when Ctrl-C comes
                with UNINTERRUPTED:
                    os.kill(os.getpid(), signal.SIGINT)
                    time.sleep(0.2)
                    print("the block finished", flush=True)
                print("not reached: the interrupt comes at the end of the block", flush=True)
            if not SIGNAL:
                raise ERROR("a real fault")
            try:
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(5)
            except KeyboardInterrupt:
                raise ERROR("Unable to convert call argument '0' to Python object")

    run(Probe, "probe", on_exit=lambda node: print("on_exit ran", flush=True))
""")


def run_probe(mode, error):
    return subprocess.run([sys.executable, "-c", SCRIPT, mode, error], capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("error", ["RuntimeError", "ValueError"])
def test_an_error_raised_after_sigint_is_a_clean_stop(error):
    p = run_probe("signal", error)
    assert p.returncode == 0, p.stderr
    assert "on_exit ran" in p.stdout


def test_sigint_inside_an_uninterrupted_block_stops_the_node_after_the_block():
    p = run_probe("guarded", "RuntimeError")
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == "the block finished on_exit ran".split(), p.stdout


def test_a_runtime_error_without_a_signal_is_a_failure():
    p = run_probe("fault", "RuntimeError")
    assert p.returncode == 1
    assert "RuntimeError: a real fault" in p.stderr
    assert "on_exit ran" in p.stdout


def test_a_value_error_without_a_signal_exits_2_naming_it():
    p = run_probe("fault", "ValueError")
    assert p.returncode == 2
    assert "probe: a real fault" in p.stderr


def test_executables_keep_dds_on_loopback_unless_told_otherwise():
    from quadruped_runtime.node_main import loopback_defaults, loopback_env
    ours = {"FASTRTPS_DEFAULT_PROFILES_FILE": "/p/fastdds_loopback.xml", "ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT"}
    assert loopback_defaults({}, "/p/fastdds_loopback.xml") == ours                  # nothing chosen: our profile
    assert loopback_defaults({"ROS_AUTOMATIC_DISCOVERY_RANGE": ""}, "/p/fastdds_loopback.xml") == ours
    assert loopback_defaults({}).get("FASTRTPS_DEFAULT_PROFILES_FILE", "").endswith("fastdds_loopback.xml")  # installed
    assert loopback_defaults({"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}) == {}     # a graph across machines
    for own in ({"FASTRTPS_DEFAULT_PROFILES_FILE": "/mine.xml"}, {"RMW_IMPLEMENTATION": "rmw_cyclonedds_cpp"}):
        assert loopback_defaults(own) == {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    # what tests and a trial's processes get: always loopback, whatever the shell chose
    assert loopback_env({"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"})["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert loopback_env({"ROS_AUTOMATIC_DISCOVERY_RANGE": "SYSTEM_DEFAULT"})["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert loopback_env(ours) == ours
