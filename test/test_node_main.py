"""node_main.run, the main() every node executable shares: how a node process ends."""
import os
import subprocess
import sys
import textwrap

import pytest

# A probe node, in one of these modes (argv[1]):
#   signal       SIGINT while the node is made, raised as rclpy can raise it: pybind11 turns a KeyboardInterrupt
#                raised inside rclpy's C++ message conversion into another error (argv[2])
#   guarded      SIGINT inside an UNINTERRUPTED block while the node is made
#   callback     SIGINT inside a timer callback
#   bookkeeping  SIGINT while the EventsExecutor registers the node's subscriptions (its first wait)
#   fault        a timer callback raises argv[2] with no signal
SCRIPT = textwrap.dedent("""
    import os, signal, sys, time
    from rclpy.node import Node
    from rclpy.subscription import Subscription
    from std_msgs.msg import Empty
    from quadruped_runtime.node_main import UNINTERRUPTED, run

    MODE = sys.argv[1]
    ERROR = {"RuntimeError": RuntimeError, "ValueError": ValueError}[sys.argv[2]]

    class Probe(Node):
        def __init__(self):
            super().__init__("node_main_probe")
            self.create_timer(0.01, self.tick)
            for topic in ("a", "b", "c"):
                self.create_subscription(Empty, topic, lambda msg: None, 1)
            if MODE == "guarded":      # a message being written to a bag when Ctrl-C comes
                with UNINTERRUPTED:
                    os.kill(os.getpid(), signal.SIGINT)
                    time.sleep(0.2)
                    print("the block finished", flush=True)
                print("not reached: the interrupt comes at the end of the block", flush=True)
            if MODE == "signal":
                try:
                    os.kill(os.getpid(), signal.SIGINT)
                    time.sleep(5)
                except KeyboardInterrupt:
                    raise ERROR("Unable to convert call argument '0' to Python object")

        def tick(self):
            if MODE == "fault":
                raise ERROR("a real fault")
            if MODE == "callback":
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.2)
                print("the callback finished", flush=True)

    if MODE == "bookkeeping":    # the executor reads each subscription's handle as it registers its callback
        handle, reads = Subscription.handle, []

        def interrupted_handle(self):
            reads.append(1)
            if len(reads) == 2:
                os.kill(os.getpid(), signal.SIGINT)
            return handle.fget(self)
        Subscription.handle = property(interrupted_handle)
    run(Probe, "probe", on_exit=lambda node: print("on_exit ran", flush=True))
""")


def run_probe(mode, error="RuntimeError"):
    env = {**os.environ, "QUADRUPED_EXECUTOR": "events"}
    return subprocess.run([sys.executable, "-c", SCRIPT, mode, error], capture_output=True, text=True, timeout=60,
                          env=env)


@pytest.mark.parametrize("error", ["RuntimeError", "ValueError"])
def test_an_error_raised_after_sigint_is_a_clean_stop(error):
    p = run_probe("signal", error)
    assert p.returncode == 0, p.stderr
    assert "Traceback" not in p.stderr and "Error" not in p.stderr, p.stderr     # not reported as a fault


def test_sigint_inside_an_uninterrupted_block_stops_the_node_after_the_block():
    p = run_probe("guarded")
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == "the block finished".split(), p.stdout      # and no node was made


def test_sigint_inside_a_callback_stops_the_node_once_the_callback_is_done():
    p = run_probe("callback")
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == "the callback finished on_exit ran".split(), p.stdout


def test_sigint_while_the_executor_registers_a_node_does_not_abort_its_exit():
    """rclpy 7.1.6's EventsExecutor aborted the recorder at exit in CI run 25 ("Destroying callback manager with
    callbacks remaining"): a KeyboardInterrupt between registering a subscription's callback and recording it."""
    p = run_probe("bookkeeping")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "callbacks remaining" not in p.stdout + p.stderr
    assert "on_exit ran" in p.stdout


def test_a_runtime_error_without_a_signal_is_a_failure():
    p = run_probe("fault")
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
