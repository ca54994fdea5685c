"""A ROS user's first commands at a running graph: `ros2 node list`, `topic list -t`, `topic echo --once`, `topic hz`,
`param get/set`, `lifecycle get/set`, `interface show`, `topic pub --once` (tools/ros2cli/ros2 ->
quadruped_ros2cli.verbs; on a stock Jazzy the real ros2cli answers the same commands)."""
import os
import signal
import subprocess
import time

import pytest
import yaml

pytestmark = pytest.mark.graph
TIMEOUT = 120        # s per command: discovery on a machine 4x slower, under load


def ros2(*args, check=True):
    r = subprocess.run(["ros2", *args], capture_output=True, text=True, timeout=TIMEOUT, env=dict(os.environ))
    if check:
        assert r.returncode == 0, f"ros2 {' '.join(args)}: {r.stdout}{r.stderr}"
    return r


@pytest.fixture(scope="module")
def walking(tmp_path_factory):
    """A trial of the 'nodes' layout, walking slowly (R = 0.25) long enough for every command."""
    out = tmp_path_factory.mktemp("verbs")
    log = open(out / "trial.log", "w")
    p = subprocess.Popen(["quadruped", "trial", "--out", str(out / "trial"), "--layout", "nodes", "--duration", "600",
                          "--realtime-factor", "0.25", "--no-video"], stdout=log, stderr=subprocess.STDOUT,
                         start_new_session=True)
    try:
        end = time.monotonic() + 300
        while "sim s" not in (out / "trial.log").read_text():      # the bring-up is done: the walk has begun
            assert p.poll() is None, (out / "trial.log").read_text()
            assert time.monotonic() < end, (out / "trial.log").read_text()
            time.sleep(0.5)
        yield p, out / "trial" / "bag"
    finally:
        stop(p)


def stop(p, after: float = 0.0):
    """End the trial (it may have ended on a fall): after ``after`` s, SIGINT, and it stops every process and
    finalises its bag."""
    end = time.monotonic() + after
    while p.poll() is None and time.monotonic() < end:
        time.sleep(0.2)
    if p.poll() is None:
        p.send_signal(signal.SIGINT)
        try:
            p.wait(60)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(10)


def until_listed(args, wanted, timeout=2 * TIMEOUT):
    """The lines of `ros2 ARGS`, asked again until they hold ``wanted`` or ``timeout`` s passed: without ros2cli's
    daemon each command discovers the graph afresh, and under a 0.5-CPU quota one `node list` saw only
    /trial_monitor (the graph quiet for its 3.5 s before the others' announcements were handled)."""
    end = time.monotonic() + timeout
    while True:
        lines = ros2(*args).stdout.splitlines()
        if set(wanted) <= set(lines) or time.monotonic() > end:
            return lines


def test_node_and_topic_lists_show_the_whole_graph(walking):
    wanted = ["/simulator", "/recorder", "/leg_controller_HL", "/leg_controller_FL", "/leg_controller_HR",
              "/leg_controller_FR"]
    nodes = until_listed(("node", "list"), wanted)
    assert set(wanted) <= set(nodes), nodes
    wanted = ["/FL/leg_state [quadruped_msgs/msg/LegState]", "/odom [nav_msgs/msg/Odometry]"]
    topics = until_listed(("topic", "list", "-t"), wanted)
    assert set(wanted) <= set(topics), topics


def test_echo_prints_a_message_by_its_fields(walking):
    msg = yaml.safe_load(ros2("topic", "echo", "--once", "/FL/leg_state").stdout.split("---")[0])
    assert msg["leg"] == "FL" and len(msg["position"]) == 3 and msg["foot_force"] >= 0.0
    assert set(msg["header"]["stamp"]) == {"sec", "nanosec"} and msg["header"]["frame_id"] == "FL_sensor"


def test_hz_reports_a_rate_in_sim_time(walking):
    out = ros2("topic", "hz", "/odom", "--use-sim-time", "--count", "1").stdout
    assert out.startswith("average rate: ") and float(out.split()[2]) > 0, out


def test_param_get_set_and_a_refused_value_gives_the_nodes_reason(walking):
    assert ros2("param", "get", "/leg_controller_FL", "chi").stdout.strip() == "Double value is: 10.0"
    assert ros2("param", "set", "/leg_controller_FL", "chi", "12.0").stdout.strip() == "Set parameter successful"
    assert ros2("param", "get", "/leg_controller_FL", "chi").stdout.strip() == "Double value is: 12.0"
    bad = ros2("param", "set", "/leg_controller_FL", "beta", "1.5", check=False)
    assert bad.returncode == 1 and bad.stdout.startswith("Setting parameter failed") and "beta" in bad.stdout


def test_lifecycle_deactivate_and_activate_a_leg_controller(walking):
    assert ros2("lifecycle", "get", "/leg_controller_HR").stdout.strip() == "active [3]"
    assert ros2("lifecycle", "set", "/leg_controller_HR", "deactivate").stdout.strip() == "Transitioning successful"
    assert ros2("lifecycle", "get", "/leg_controller_HR").stdout.strip() == "inactive [2]"
    assert ros2("lifecycle", "set", "/leg_controller_HR", "activate").stdout.strip() == "Transitioning successful"
    wrong = ros2("lifecycle", "set", "/leg_controller_HR", "fly", check=False)
    assert wrong.returncode == 1 and "- deactivate [4]" in wrong.stdout


def test_interface_show_prints_the_definition():
    out = ros2("interface", "show", "quadruped_msgs/msg/LegState").stdout
    assert "std_msgs/Header header" in out and "float64 foot_force" in out


def test_pub_once_pushes_the_trunk(walking):
    """Last (the push may end the walk): 50 N toward the left until 12 s of sim time from now, longer than the
    trial runs after it (the command takes wall seconds to arrive: at R = 0.25 a slow machine's are many sim periods;
    with 3 s, a late one pushed for a moment only, and the trunk moved 19.9 mm in one CI run); the bag shows the
    trunk thrown left (the trial stops on a fall, or here, and finalises the bag). The command waits for both
    subscribers and leaves once they acknowledged the message."""
    from quadruped_recorder.bag import decoded
    p, bag = walking
    clock = yaml.safe_load(ros2("topic", "echo", "--once", "/clock").stdout.split("---")[0])["clock"]
    now = clock["sec"] + clock["nanosec"] * 1e-9
    end = now + 12.0
    wrench = (f"{{header: {{stamp: {{sec: {int(end)}, nanosec: {round((end % 1) * 1e9)}}}}}, "
              "wrench: {force: {y: 50.0}}}")
    # -w 2: the simulator and the recorder subscribe (ros2cli's default, 1, may publish once the recorder matched)
    ros2("topic", "pub", "--once", "-w", "2", "/trunk_wrench", "geometry_msgs/msg/WrenchStamped", wrench)
    stop(p, after=30)
    ys = [(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, msg.pose.pose.position.y)
          for _, _, msg in decoded(bag, {"/odom"})]
    before = [y for t, y in ys if t <= now]
    after = [y for t, y in ys if t > now]
    # 5 cm: the walk's own sway spans about 3 cm (CI of stop 38: after a push that never came, y rose 9.7 mm);
    # the push threw the trunk 14 cm here
    assert before and after and max(after) > before[-1] + 0.05, (before[-1:], max(after, default=None))
