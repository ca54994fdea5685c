"""node_main.run, the main() every node executable shares: how a node process ends."""
import os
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

    if sys.argv[1] == "bookkeeping":
        # SIGINT while rclpy's Subscription.handle runs, read by the EventsExecutor as it registers a subscription's
        # callback (the wrapper is compiled as rclpy's own code: what the executor calls there is rclpy's)
        import rclpy.subscription
        from std_msgs.msg import Empty
        reads = []
        wrapper = ("def handle(self):\\n    reads.append(1)\\n    if len(reads) == 2:\\n"
                   "        os.kill(os.getpid(), signal.SIGINT)\\n    return getter(self)\\n")
        space = {"reads": reads, "os": os, "signal": signal, "getter": rclpy.subscription.Subscription.handle.fget}
        exec(compile(wrapper, rclpy.subscription.__file__, "exec"), space)
        rclpy.subscription.Subscription.handle = property(space["handle"])

        class Probe(Node):
            def __init__(self):
                super().__init__("node_main_probe")
                for topic in ("a", "b", "c"):
                    self.create_subscription(Empty, topic, lambda msg: None, 1)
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
    assert "on_exit ran" in p.stdout


def test_sigint_inside_an_uninterrupted_block_stops_the_node_after_the_block():
    p = run_probe("guarded", "RuntimeError")
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == "the block finished on_exit ran".split(), p.stdout


def test_sigint_while_the_executor_registers_a_node_does_not_abort_its_exit():
    """rclpy 7.1.6's EventsExecutor aborted the recorder at exit in CI run 25 ("Destroying callback manager with
    callbacks remaining"): a KeyboardInterrupt between registering a subscription's callback and recording it."""
    p = run_probe("bookkeeping")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "callbacks remaining" not in p.stdout + p.stderr
    assert "on_exit ran" in p.stdout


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
