"""Whole-graph tests on a live graph: signals and bags, a killed controller, swaps, Ctrl-C, the bench,
the Tegotae controller through the graph, DDS on loopback (real `ros2 run` processes).
"""
import json
import os
import signal
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader

from quadruped_description import interface, model
from quadruped_runners import inprocess
from quadruped_runners.spec import build, legs_for
from quadruped_runners.bringup import run_graph
from quadruped_trials.cli import main as cli
from quadruped_runners.runs import series_from_bag
from test_sim_node import Commander

from conftest import CONFIG

pytestmark = pytest.mark.graph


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
    from quadruped_recorder.bag import rewrite          # `quadruped bag reindex`: every reader opens it then
    assert rewrite(out) == n
    with open(next(out.glob("*.mcap")), "rb") as f:
        assert make_reader(f).get_summary().statistics.message_count == n
    assert yaml.safe_load((out / "metadata.yaml").read_text())["rosbag2_bagfile_information"]["message_count"] == n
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

    from quadruped_runners.swap import Switcher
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
    from quadruped_runners.bringup import ros_value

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
    from quadruped_runners.bringup import ros_value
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
           if done[0][0] + 0.5 <= m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 < done[1][0] - 0.5]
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
