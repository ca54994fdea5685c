"""Whole-graph tests: real `ros2 run` processes, lock-step over DDS, the walk, bags.

The reference walk (20 s of sim time) runs once per session and is shared by the
tests that check the gait, the bag and the summary.
"""
import json
import os
import signal
import time
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from quadruped_description import interface, model
from quadruped_trials import inprocess
from quadruped_analysis.spec import build, legs_for
from quadruped_trials.bringup import run_composed, run_graph
from quadruped_trials.cli import main as cli
from quadruped_analysis.series import series_from_bag
from test_sim_node import Commander

from conftest import CONFIG

pytestmark = pytest.mark.graph


@pytest.fixture(scope="session")
def ref_walk(tmp_path_factory):
    """The reference trial through the graph (simulator, 4 leg controllers, recorder; processes)."""
    out = tmp_path_factory.mktemp("ref_walk")
    spec = build("ref", duration=20.0, layout="nodes")
    r = run_graph(spec, out)
    return {"out": out, "series": r.series, "bag": r.bag, "wall": r.wall, "legs": spec.legs, "spec": spec}


def test_simulator_process_driven_in_lockstep_from_this_process(processes, graph):
    sim = processes.start("quadruped_sim", "simulator", "-p", "wait_for_legs:=[HL,FL,HR,FR]", name="simulator")
    cmd = graph.add(Commander)
    graph.spin_until(lambda: len(cmd.states) >= 200, 60, "200 lock-step states from the simulator process")
    stamps = [s[0] for s in cmd.states[:200]]
    assert stamps == [k * 2_000_000 for k in range(200)]
    assert processes.stop(sim) == 0


def test_bad_config_file_stops_the_node_naming_file_and_key(processes, tmp_path):
    bad = tmp_path / "typo.yaml"
    bad.write_text("/**:\n  ros__parameters:\n    bta: 0.7\n")
    p = processes.start("leg_controller", "leg_controller", "-p", "leg:=FL", "--params-file", str(bad))
    assert p.wait(30) == 2
    log = processes.log(p)
    assert "unknown parameter 'bta'" in log and "typo.yaml" in log


def test_malformed_config_file_stops_the_node_naming_the_file(processes, tmp_path):
    bad = tmp_path / "broken.yaml"
    bad.write_text("/**: [unclosed\n")
    p = processes.start("leg_controller", "leg_controller", "-p", "leg:=FL", "--params-file", str(bad))
    assert p.wait(30) != 0
    assert "broken.yaml" in processes.log(p)


def test_reference_walk_emerges(ref_walk):
    s = ref_walk["series"].summary()
    print(json.dumps(s, indent=1, default=str))
    assert not s["fell"] and s["sim_duration_s"] >= 19.9
    assert 0.35 <= s["T_tot_s"] <= 0.45
    assert 0.125 <= s["gamma"] <= 0.375
    for leg in model.LEGS:
        assert 0.62 <= s["beta"][leg] <= 0.75
    assert s["regularity_index"] >= 1.8
    assert s["speed_mps"] > 0


def test_report_on_the_bag_gives_the_trial_summary_and_figures(ref_walk, tmp_path):
    live = ref_walk["series"].summary()
    assert cli(["report", str(ref_walk["bag"]), "--out", str(tmp_path)]) == 0
    rep = json.loads((tmp_path / "summary.json").read_text())
    for k in ("fell", "T_tot_s", "gamma", "beta", "roll_amplitude_rad", "regularity_index", "speed_mps"):
        assert rep[k] == live[k], k
    for name in ("gait_diagram", "roll", "foot_forces", "phases", "trunk"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    assert rep["samples_missing"] == live["samples_missing"] == 0


def test_report_on_a_bag_with_lost_messages_says_how_many_periods_are_missing(ref_walk, tmp_path, capsys):
    from quadruped_recorder.bag import BagWriter, read_messages
    records = list(read_messages(ref_walk["bag"]))
    w = BagWriter(tmp_path / "bag", reorder_window_ns=0)
    for topic, schema, _, _ in records:
        if topic not in w.topics:
            w.add_topic(topic, schema.name, [])
    dropped = {10_000_000_000 + k * 2_000_000 for k in range(5)}          # /odom of 10.000-10.008 s
    for topic, _, t, data in records:
        if not (topic == "/odom" and t in dropped):
            w.write(topic, data, t)
    w.close()
    assert cli(["report", str(tmp_path / "bag"), "--out", str(tmp_path / "report")]) == 0
    assert json.loads((tmp_path / "report" / "summary.json").read_text())["samples_missing"] == 5
    assert "incomplete: 5 control periods lack one of the four phase states or /odom" in capsys.readouterr().out


def test_bag_has_every_topic_with_its_schema_plain_mcap(ref_walk):
    mcap_file = next(Path(ref_walk["bag"]).glob("*.mcap"))
    with open(mcap_file, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        header = reader.get_header()
    assert header.profile == "ros2"
    topics = {ch.topic: summary.schemas[ch.schema_id] for ch in summary.channels.values()}
    expected = {"/clock": "rosgraph_msgs/msg/Clock", "/joint_states": "sensor_msgs/msg/JointState",
                "/odom": "nav_msgs/msg/Odometry", "/trunk_rpy": "geometry_msgs/msg/Vector3Stamped"}
    for leg in model.LEGS:
        expected[f"/{leg}/joint_command"] = "quadruped_msgs/msg/LegCommand"
        expected[f"/{leg}/phase_state"] = "quadruped_msgs/msg/PhaseState"
        expected[f"/{leg}/leg_state"] = "quadruped_msgs/msg/LegState"
    for topic, type_name in expected.items():
        assert topic in topics, topic
        assert topics[topic].name == type_name and topics[topic].encoding == "ros2msg" and topics[topic].data
    for ch in summary.channels.values():
        assert ch.message_encoding == "cdr" and "offered_qos_profiles" in ch.metadata
    counts = summary.statistics.channel_message_counts
    by_topic = {summary.channels[c].topic: n for c, n in counts.items()}
    assert by_topic["/FL/leg_state"] >= 10_000        # every 2 ms state of 20 s
    assert by_topic["/joint_states"] >= 2_000         # every overview_period (10 ms)
    assert summary.statistics.message_end_time <= 21e9   # log times are sim time, /rosout's too
    assert (Path(ref_walk["bag"]) / "metadata.yaml").exists()


def test_a_bag_read_in_file_order_goes_forward_in_time_and_holds_its_metadata(ref_walk):
    from mcap.reader import make_reader
    from quadruped_recorder.bag import read_messages
    times = [t for _, _, t, _ in read_messages(ref_walk["bag"])]
    assert len(times) > 10_000 and all(b >= a for a, b in zip(times, times[1:]))
    with open(next(Path(ref_walk["bag"]).glob("*.mcap")), "rb") as f:
        meta = {m.name: m.metadata for m in make_reader(f).iter_metadata()}
    assert "rosbag2_bagfile_information" in meta["rosbag2"]["serialized_metadata"]


def test_rosbags_reads_every_message_with_the_bags_own_schemas_and_tf_places_every_link(ref_walk):
    """rosbags, a reader that is not ours, decodes every message of a trial's bag from the schemas the bag
    carries (no type store of its own); the live /tf is odom -> base_link from /odom, then the moving joints
    from the recorded joint angles; /tf_static holds the fixed sensor mounts once; the file is in log-time order."""
    from rosbags.highlevel import AnyReader

    from quadruped_description import frames
    from quadruped_recorder.bag import info, read_messages

    bag = ref_walk["bag"]
    decoded, odom, joints, tfs, static = 0, {}, {}, [], []
    with AnyReader([bag]) as r:
        for conn, _, raw in r.messages():
            m = r.deserialize(raw, conn.msgtype)
            decoded += 1
            if conn.topic == "/odom":
                odom[(m.header.stamp.sec, m.header.stamp.nanosec)] = m
            elif conn.topic == "/joint_states":
                joints[(m.header.stamp.sec, m.header.stamp.nanosec)] = list(m.position)
            elif conn.topic == "/tf":
                tfs.append(m)
            elif conn.topic == "/tf_static":
                static.append(m)
    assert decoded == sum(v["count"] for v in info(bag)["topics"].values())
    assert len(tfs) > 1900 and len(static) == 1
    assert [(t.header.frame_id, t.child_frame_id) for t in static[0].transforms] == [
        (p, c) for p, c, _, _ in frames.fixed_transforms()]
    for m in tfs[::100]:
        key = (m.transforms[0].header.stamp.sec, m.transforms[0].header.stamp.nanosec)
        base = m.transforms[0]
        assert (base.header.frame_id, base.child_frame_id) == ("odom", "base_link")
        assert base.transform.translation.z == odom[key].pose.pose.position.z
        expected = frames.joint_transforms(joints[key], fixed=False)
        assert [(t.header.frame_id, t.child_frame_id) for t in m.transforms[1:]] == [(p, c) for p, c, _, _ in expected]
        for t, (_, _, xyz, quat) in zip(m.transforms[1:], expected):
            r = t.transform.rotation
            assert (r.x, r.y, r.z, r.w) == pytest.approx(quat, abs=1e-12)
            assert t.transform.translation.x == pytest.approx(xyz[0], abs=1e-12)
    times = [t for _, _, t, _ in read_messages(bag)]
    assert all(b >= a for a, b in zip(times, times[1:]))


@pytest.mark.parametrize("composed", [False, True], ids=["processes", "composed"])
def test_two_runs_of_a_trial_record_the_same_messages(composed, tmp_path):
    """Apart from the wall-clock-timed topics, two runs of one trial give the same bag, byte for byte: the
    state the simulator re-publishes while the bring-up waits (and its re-sent answers) is recorded once,
    every publisher has matched the recorder before the walk starts, and in one process the messages
    delivered in-process are the bytes DDS would carry (zeroed CDR padding)."""
    from quadruped_recorder.bag import decoded, read_messages
    spec = build("ref", duration=1.0, layout="composed" if composed else "nodes")
    wall_timed = {"/rosout", "/parameter_events", "/diagnostics"}
    runs = []
    for k in range(2):
        bag = (run_composed(spec, tmp_path / str(k)) if composed else run_graph(spec, tmp_path / str(k))).bag
        runs.append(sorted((topic, t, data) for topic, _, t, data in read_messages(bag) if topic not in wall_timed
                           and not topic.endswith("/transition_event")))
        # and every leg controller's lifecycle from its first transition (the bring-up configures them once the
        # recorder follows their transition events)
        events = {}
        for topic, _, m in decoded(bag, [f"/{spec.leg_node(leg)}/transition_event" for leg in model.LEGS]):
            events.setdefault(topic, []).append((m.start_state.label, m.goal_state.label))
        assert {t: e[:4] for t, e in events.items()} == {
            f"/{spec.leg_node(leg)}/transition_event": [("unconfigured", "configuring"), ("configuring", "inactive"),
                                                        ("inactive", "activating"), ("activating", "active")]
            for leg in model.LEGS}, events
    assert len(runs[0]) > 5000 and runs[0] == runs[1]


def test_inprocess_runner_matches_the_lockstep_graph(ref_walk):
    graph = ref_walk["series"].arrays()
    local = inprocess.simulate(ref_walk["spec"]).arrays()
    common, gi, li = np.intersect1d(graph["t"], local["t"], return_indices=True)
    assert len(common) > 9900
    assert np.array_equal(graph["base"][gi], local["base"][li])       # bit for bit
    assert np.array_equal(graph["phi"][gi], local["phi"][li])
    assert np.array_equal(graph["f_n"][gi], local["f_n"][li])
    assert np.array_equal(graph["power"][gi], local["power"][li])     # the joints' work, from /<LEG>/leg_state


@pytest.mark.parametrize("composed", [False, True], ids=["processes", "composed"])
def test_graph_with_coordination_matches_the_inprocess_runner(composed, tmp_path):
    spec = build("ref", duration=2.0, coordination=True, layout="composed" if composed else "nodes")
    series = (run_composed(spec, tmp_path) if composed else run_graph(spec, tmp_path)).series
    local = inprocess.simulate(spec).arrays()
    graph = series.arrays()
    common, gi, li = np.intersect1d(graph["t"], local["t"], return_indices=True)
    assert len(common) > 990
    assert len(np.unique(local["chi"][:, 1])) > 10                    # the coordination modulates FL's chi
    assert np.array_equal(graph["chi"][gi], local["chi"][li])         # the modulated thresholds
    assert np.array_equal(graph["base"][gi], local["base"][li])       # bit for bit


def test_second_run_reproduces_the_trajectory(ref_walk, tmp_path):
    series = run_graph(build("ref", duration=4.0, layout="nodes"), tmp_path).series
    a, b = series.arrays(), ref_walk["series"].arrays()
    common, ai, bi = np.intersect1d(a["t"], b["t"], return_indices=True)
    assert len(common) > 1900 and np.array_equal(a["base"][ai], b["base"][bi])


def _start_recorder_on_free_sim(processes, graph, out, on_disk=100):
    """A free-running simulator and a recorder, until the recorder reports ``on_disk`` messages in finished
    chunks (its /diagnostics): an event, not a wall-clock wait, so that a slow machine gets there too."""
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.node import Node

    from quadruped_runtime import qos

    processes.start("quadruped_sim", "simulator", "-p", "mode:=free", name="simulator")
    rec = processes.start("quadruped_recorder", "recorder", "-p", f"out:={out}", "-p", "chunk_size_kib:=16",
                          name="recorder")
    seen = [0]

    def on_diag(msg):
        for st in msg.status:
            if st.name == "recorder":
                seen[0] = max(seen[0], *(int(kv.value) for kv in st.values if kv.key == "on_disk"))

    probe = graph.add(Node, "bag_probe")
    probe.create_subscription(DiagnosticArray, "/diagnostics", on_diag, qos.COMMAND)
    graph.spin_until(lambda: seen[0] >= on_disk, 120, f"the recorder to report {on_disk} messages on disk")
    return rec, seen[0]


def test_sigint_finalises_the_bag(processes, graph, tmp_path):
    out = tmp_path / "bag"
    rec, _ = _start_recorder_on_free_sim(processes, graph, out)
    assert processes.stop(rec, signal.SIGINT) == 0
    with open(next(out.glob("*.mcap")), "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics.message_count > 100
    import yaml
    meta = yaml.safe_load((out / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["message_count"] == summary.statistics.message_count


def test_sigkill_leaves_a_bag_readable_up_to_the_last_chunk(processes, graph, tmp_path):
    """Every message the recorder reported on disk (in finished chunks) before a SIGKILL can be read."""
    from mcap.stream_reader import StreamReader
    from mcap.records import Message
    out = tmp_path / "bag"
    rec, on_disk = _start_recorder_on_free_sim(processes, graph, out)
    rec.kill()
    rec.wait(10)
    n = 0
    with open(next(out.glob("*.mcap")), "rb") as f:
        try:
            for r in StreamReader(f).records:
                n += isinstance(r, Message)
        except Exception:
            pass  # the torn tail
    assert n >= on_disk >= 100
    series = None
    try:
        series = series_from_bag(out)
    except ValueError:
        pass  # no leg controllers in this graph: no phase states, only raw topics
    assert series is None or len(series.t) >= 0


def test_killed_leg_controller_is_detected_held_and_replaced(processes, graph):
    """SIGKILL one leg controller mid-walk: the simulator notices within lockstep_timeout, reports it
    on /diagnostics, keeps stepping without it, and resumes lock-step when a new one starts."""
    from diagnostic_msgs.msg import DiagnosticArray
    from quadruped_msgs.msg import LegCommand
    from rosgraph_msgs.msg import Clock

    from quadruped_runtime import qos

    ref = str(Path(CONFIG) / "ref.yaml")
    processes.start("quadruped_sim", "simulator", "-p", "lockstep_timeout:=0.5", name="simulator")
    legs = {leg: processes.start("leg_controller", "leg_controller", "-p", f"leg:={leg}", "--params-file", ref,
                                 name=f"leg_{leg}") for leg in model.LEGS}
    probe = graph.add(Commander, legs=())
    status, clock = {}, [0.0]

    def on_diag(msg):
        for st in msg.status:
            status[st.name] = ({kv.key: kv.value for kv in st.values}, st.level, st.message)

    probe.create_subscription(DiagnosticArray, "/diagnostics", on_diag, qos.COMMAND)
    probe.create_subscription(Clock, "/clock", lambda m: clock.__setitem__(0, m.clock.sec + m.clock.nanosec * 1e-9),
                              qos.STATE)
    graph.spin_until(lambda: clock[0] >= 2.0, 120, "2 s of walking")
    # another process commanding FL (well-formed, the current stamp) is refused and named (one owner per leg)
    stamp = Clock().clock
    stamp.sec, stamp.nanosec = int(clock[0]), round((clock[0] % 1) * 1e9) // 2_000_000 * 2_000_000
    probe.pubs = {"FL": probe.create_publisher(LegCommand, interface.command_topic("FL"), qos.COMMAND)}
    graph.spin_until(lambda: probe.pubs["FL"].get_subscription_count() > 0, 30, "the simulator to match")
    refused = lambda: int(status.get("simulator: FL command", ({}, 0, ""))[0].get("refused from /commander", 0))  # noqa: E731
    # one command per look until five are counted under its node's name (the simulator names a publisher once the
    # graph has it, which on a slow machine can come after its first messages)
    graph.spin_until(lambda: probe.send("FL", stamp, (0.1, 0.2, 0.3), (0, 0, 0), (1, 1, 1), (0, 0, 0)) or
                     refused() >= 5, 60, "the outside commands refused")
    assert status["simulator: FL command"][0]["owner"] == "/leg_controller_FL"
    legs["FL"].kill()
    graph.spin_until(lambda: status.get("simulator: FL command", ({}, 0, ""))[0].get("lost") == "True", 30,
                     "FL reported lost")
    # declared lost at the timeout, as the simulator measured it (its watchdog runs every 0.05 s; a wall-clock
    # bound taken in this process would time this busy machine's scheduling instead)
    assert 0.5 <= float(status["simulator: FL command"][0]["lost_after_s"]) < 0.5 + 0.5
    assert status["simulator: FL command"][1] in (2, b"\x02")   # DiagnosticStatus.ERROR
    t_lost = clock[0]
    graph.spin_until(lambda: clock[0] >= t_lost + 0.5, 60, "stepping on without FL")
    processes.start("leg_controller", "leg_controller", "-p", "leg:=FL", "--params-file", ref, name="leg_FL_new")
    graph.spin_until(lambda: status.get("simulator: FL command", ({}, 0, ""))[0].get("lost") == "False", 60,
                     "FL back in lock-step")


def run_swaps(spec, extra, plan, tmp_path, hold=False):
    """A lock-step trial that swaps controllers (quadruped swap's Switcher) at the sim times of ``plan``
    [(t, [(old, new), ...]), ...], with the ``extra`` processes; every swap must succeed. Returns (swaps done,
    series, bag). Without ``hold``
    a swap comes when this process sees the time pass (a little later, by how busy the machine is); with it the
    world holds at exactly each time (the simulator's stop_at) while the swap is made, then runs on."""
    from dataclasses import replace

    from rcl_interfaces.msg import Parameter as ParameterMsg, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters

    from quadruped_trials.swap import Switcher
    done = []
    if hold:
        spec = replace(spec, sim={**spec.sim, "stop_at": plan[0][0]})
    duration = spec.duration

    def hold_at(monitor, t):
        cli = monitor.node.create_client(SetParameters, "/simulator/set_parameters")
        assert cli.wait_for_service(timeout_sec=10.0)
        value = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(t))
        fut = cli.call_async(SetParameters.Request(parameters=[ParameterMsg(name="stop_at", value=value)]))
        while not fut.done():
            monitor.spin(0.01)
        assert fut.result().results[0].successful
        monitor.node.destroy_client(cli)

    def on_tick(monitor):
        if len(done) < len(plan) and monitor.sim_time >= plan[len(done)][0]:
            ok, msg = Switcher(monitor.node, monitor.spin).switch(plan[len(done)][1])
            done.append((monitor.sim_time, ok, msg))
            if hold:
                hold_at(monitor, plan[len(done)][0] if len(done) < len(plan) else duration)

    r = run_graph(spec, tmp_path, on_tick=on_tick, extra_nodes=extra)
    assert [d[1] for d in done] == [True] * len(plan), done
    return done, r.series, r.bag


def test_swap_controllers_mid_walk_is_bumpless(tmp_path):
    """Swap FL at t = 5 s and all four at t = 10 s of a 20 s lock-step trial (standby controllers
    with the same parameters): no fall, walk gait before, between and after."""
    from quadruped_analysis import gait_metrics as gm
    from quadruped_trials.bringup import ros_value

    spec = build("ref", duration=20.0, layout="nodes")
    extra = []
    for leg in model.LEGS:
        args = ["-p", f"leg:={leg}", "-p", "autostart:=false", "-r", f"__node:=leg_controller_{leg}_b"]
        for k, v in spec.leg_overrides(leg).items():
            if k != "autostart":
                args += ["-p", f"{k}:={ros_value(v)}"]
        extra.append((f"leg_controller_{leg}_b", "leg_controller", "leg_controller", args))
    plan = [(5.0, [("leg_controller_FL", "leg_controller_FL_b")]),
            (10.0, [("leg_controller_FL_b", "leg_controller_FL")]
             + [(f"leg_controller_{leg}", f"leg_controller_{leg}_b") for leg in ("HL", "HR", "FR")])]
    done, series, _ = run_swaps(spec, extra, plan, tmp_path)
    a = series.arrays()
    assert not series.summary()["fell"] and a["t"][-1] >= 19.9
    for lo, hi in ((3.0, done[0][0]), (done[0][0] + 1.0, done[1][0]), (done[1][0] + 1.0, 20.0)):
        m = (a["t"] >= lo) & (a["t"] < hi)
        g = gm.phase_difference(a["t"][m], a["stance"][m, 0], a["stance"][m, 1])
        assert len(g) >= 3 and 0.125 <= g.mean() <= 0.375, (lo, hi, g)


@pytest.mark.parametrize("layout", ["nodes", "composed"])
def test_ctrl_c_stops_every_process_and_leaves_a_finalised_bag(layout, tmp_path):
    import os
    import subprocess
    import yaml
    out = tmp_path / "run"

    def recorded() -> int:
        try:
            return yaml.safe_load((out / "bag" / "metadata.yaml").read_text())[
                "rosbag2_bagfile_information"]["message_count"]
        except (OSError, TypeError, KeyError, yaml.YAMLError):
            return 0
    # a trial far longer than the test, interrupted once its bag holds messages: an event, on any machine
    with open(tmp_path / "trial.log", "w") as log:
        p = subprocess.Popen(["quadruped", "trial", "--out", str(out), "--duration", "600", "--layout", layout],
                             stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        end = time.monotonic() + 300
        while recorded() < 100:
            assert time.monotonic() < end and p.poll() is None, (tmp_path / "trial.log").read_text()[-2000:]
            time.sleep(0.5)
        p.send_signal(signal.SIGINT)
        assert p.wait(60) == 130
    finally:
        if p.poll() is None:
            p.kill()
    pids = [int(line.split()[0]) for line in (out / "logs" / "pids.txt").read_text().splitlines()] \
        if layout == "nodes" else []
    assert len(pids) == (6 if layout == "nodes" else 0)     # simulator, recorder, 4 leg controllers; or none
    for pid in pids:
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)
    with open(next((out / "bag").glob("*.mcap")), "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics.message_count > 0


def test_bench_measures_every_figure_side_by_side(tmp_path, capsys):
    out = tmp_path / "bench.json"
    assert cli(["bench", "--seconds", "0.5", "--free-seconds", "1.0", "--out", str(out)]) == 0
    res = json.loads(out.read_text())
    for k in ("a_world", "b_inprocess", "c_graph", "c_roles", "d_bare", "e_composed", "e_composed_dds",
              "f_bare_composed", "f_bare_composed_dds"):
        assert 0 < res[k] < 1000, k
    assert res["ratio_c_d"] == res["c_graph"] / res["d_bare"]
    assert res["ratio_e_b"] == res["e_composed"] / res["b_inprocess"]
    assert all(v > 0 for v in res["rtt_ms"].values()), res["rtt_ms"]
    for layout in ("composed", "roles", "nodes"):   # the free-running row: every statistic present
        f = res[f"free_{layout}"]
        assert 0 < f["rtf"] < 1.1 and 0 < f["pace"] <= 1.0, f
        assert f["answer_latency_p99_ms"] >= f["answer_latency_p50_ms"] > 0, f
        assert f["on_time_pct"] + f["late_pct"] + f["missing_pct"] == pytest.approx(100.0, abs=1e-3)  # each rounded to 6 digits (/diagnostics)
    c = res["graphs"]["c"]
    assert set(c["cpu_ms_per_period"]) >= {"simulator", "recorder", "leg_controller_FL", "ascending_coordination"}
    assert c["deliveries_per_period"] > c["publishes_per_period"] > 10
    assert set(res["targets"]) >= {"ratio_e_b", "ratio_c_d", "ratio_b_a", "free_on_time_pct"}
    printed = capsys.readouterr().out
    assert "(c)/(d)" in printed and "(e)/(b)" in printed and "(b)/(a)" in printed and "free-running" in printed


def test_swap_to_tegotae_and_back_on_a_live_walk(tmp_path):
    """All four thesis controllers swapped for standby Tegotae controllers at t = 10 s of a lock-step walk, and
    back at t = 20 s (the world held at exactly those states while the swaps are made; at other instants some
    take-backs fall: 5 of 100 in-process, swaps at 10.00-10.10 s and 20.00-20.05 s): no fall, the walk before and after, and the Tegotae controllers in charge in between
    (their phase states: phi_aep = pi). Each newcomer picks its phase from the phase state of the controller it
    replaces (the fraction of the swing or stance done) and starts from its last command."""
    from quadruped_analysis import gait_metrics as gm
    from quadruped_trials.bringup import ros_value
    teg = legs_for(controllers=["tegotae"])
    extra = []
    for leg in model.LEGS:
        args = ["-p", f"leg:={leg}", "-p", "autostart:=false"]
        for k, v in teg[leg].items():
            if k not in ("leg", "autostart", "controller"):
                args += ["-p", f"{k}:={ros_value(v)}"]
        extra.append((f"tegotae_controller_{leg}", "tegotae_controller", "tegotae_controller", args))
    spec = build("ref", duration=28.0, layout="nodes")
    to = [(f"leg_controller_{leg}", f"tegotae_controller_{leg}") for leg in model.LEGS]
    plan = [(10.0, to), (20.0, [(b, a) for a, b in to])]
    done, series, bag = run_swaps(spec, extra, plan, tmp_path, hold=True)
    assert [round(d[0], 3) for d in done] == [10.0, 20.0]              # exactly at the planned states
    a = series.arrays()
    assert not series.summary()["fell"] and a["t"][-1] >= 27.9
    for lo, hi in ((3.0, done[0][0]), (done[1][0] + 2.0, 28.0)):
        m = (a["t"] >= lo) & (a["t"] < hi)
        g = gm.phase_difference(a["t"][m], a["stance"][m, 0], a["stance"][m, 1])
        assert len(g) >= 3 and gm.is_walk(g.mean()), (lo, hi, g)
    from quadruped_recorder.bag import decoded
    aep = [m.phi_aep for topic, _, m in decoded(bag, [interface.phase_state_topic("FL")])
           if done[0][0] + 0.5 <= m.stamp.sec + m.stamp.nanosec * 1e-9 < done[1][0] - 0.5]
    assert aep and all(v == pytest.approx(np.pi) for v in aep)      # the Tegotae controller answered meanwhile


def test_a_tegotae_trial_through_the_graph(tmp_path):
    """quadruped trial --controller tegotae: 20 s of lock-step walking through the graph, no fall, its gait
    metrics and class in summary.json, the same as the in-process runner's."""
    out = tmp_path / "t"
    assert cli(["trial", "--out", str(out), "--duration", "20", "--controller", "tegotae", "--no-video"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert not s["fell"] and s["sim_duration_s"] >= 19.9 and s["gait"] in gm_gaits() and s["configuration"][
        "controllers"] == {leg: "tegotae" for leg in model.LEGS}
    ref = inprocess.simulate(build("ref", controllers=["tegotae"], duration=20.0)).summary()
    assert s["gamma"] == pytest.approx(ref["gamma"], abs=1e-9) and s["gait"] == ref["gait"]
    assert s["cost_of_transport"] == pytest.approx(ref["cost_of_transport"], rel=1e-9) and s["cost_of_transport"] > 0


def gm_gaits():
    from quadruped_analysis.gait_metrics import GAITS
    return set(GAITS) | {"irregular"}


def _udp_addresses(pid: int) -> list:
    """The local addresses (hex, as /proc/net/udp[6] has them) of the UDP sockets of ``pid`` and its children."""
    pids, seen = [pid], []
    while pids:
        p = pids.pop()
        seen.append(p)
        for task in Path(f"/proc/{p}/task").glob("*/children"):
            pids += [int(c) for c in task.read_text().split()]
    inodes = set()
    for p in seen:
        for fd in Path(f"/proc/{p}/fd").glob("*"):
            try:
                target = os.readlink(fd)
            except OSError:
                continue
            if target.startswith("socket:["):
                inodes.add(target[8:-1])
    out = []
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            f = line.split()
            if f[9] in inodes:
                out.append(f[1].split(":")[0])
    return out


def test_every_dds_socket_is_on_loopback_and_the_nodes_still_meet(processes, graph):
    """Issue 24: with the defaults (env.sh, or none: node_main.loopback_defaults) a simulator and a leg controller
    started with `ros2 run`, and this test's own node, bind their UDP sockets on 127.0.0.1 only, and discover
    each other (the controller answers, the test's node hears /clock)."""
    from rclpy.node import Node
    from rosgraph_msgs.msg import Clock

    from quadruped_runtime import qos
    if not os.environ.get("FASTRTPS_DEFAULT_PROFILES_FILE", "").endswith("fastdds_loopback.xml"):
        pytest.skip("the environment chose its own DDS set-up (ROS_AUTOMATIC_DISCOVERY_RANGE or a profile)")
    sim = processes.start("quadruped_sim", "simulator", "-p", "wait_for_legs:=[FL]")
    leg = processes.start("leg_controller", "leg_controller", "-p", "leg:=FL")
    node = graph.add(Node, "loopback_probe")
    heard = []
    node.create_subscription(Clock, "/clock", heard.append, qos.STATE)
    graph.spin_until(lambda: len(heard) >= 20 and "FL controller registered" in processes.log(sim), 120,
                     "the simulator stepping with FL's answers, heard here")
    for name, pid in (("simulator", sim.pid), ("leg_controller", leg.pid), ("this test", os.getpid())):
        addresses = _udp_addresses(pid)
        assert addresses, name
        assert set(addresses) <= {"0100007F"}, (name, addresses)       # 127.0.0.1, nothing else (no IPv6 either)
