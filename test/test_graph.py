"""Whole-graph tests: real `ros2 run` processes, lock-step over DDS, the walk, bags.

The reference walk (20 s of sim time) runs once per session and is shared by the
tests that check the gait, the bag and the summary.
"""
import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader

from quadruped_description import model
from quadruped_runners import inprocess
from quadruped_runners.spec import build
from quadruped_runners.bringup import run_composed, run_graph
from quadruped_trials.cli import main as cli
from test_sim_node import Commander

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
    offered = {ch.topic: yaml.safe_load(ch.metadata["offered_qos_profiles"]) for ch in summary.channels.values()}
    infinite = {"sec": 9223372036, "nsec": 854775807}          # as rosbag2 writes what discovery announced
    assert offered["/clock"] == [{"history": "unknown", "depth": 0, "reliability": "reliable", "durability": "volatile",
                                  "deadline": infinite, "lifespan": infinite, "liveliness": "automatic",
                                  "liveliness_lease_duration": infinite, "avoid_ros_namespace_conventions": False}]
    assert [q["durability"] for q in offered["/tf_static"]] == ["transient_local"]        # one publisher each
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

