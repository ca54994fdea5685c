"""What a recorded run says, read from its bag (quadruped_recorder.bag): the Series, the simulator's last
timing report, the push's outcome, and summary.json (its schema: quadruped_analysis.summary)."""
from __future__ import annotations

from quadruped_analysis.series import Series, SeriesBuilder
from quadruped_analysis.survival import SETTLE, walk_persists
from quadruped_description.timebase import seconds
from quadruped_description import interface
from quadruped_description.model import CONTROL_PERIOD
from quadruped_recorder.bag import decoded
from quadruped_runtime.stamps import to_ns

TIMING_STATUS = interface.DIAG_LOCKSTEP    # the simulator's /diagnostics entry that carries its timing


def series_from_bag(bag) -> Series:
    """The Series of a recorded trial (any bag with the project's topics)."""
    b = SeriesBuilder()
    for topic, _, msg in decoded(bag, set(SeriesBuilder.TOPICS + SeriesBuilder.POWER_TOPICS)):
        if topic != interface.ODOM and not (hasattr(msg, "header") and hasattr(msg, "leg")):
            raise ValueError(f"{bag}: recorded with an earlier layout of its {topic}, which this version does not read: "
                             + ("quadruped_msgs 0.3's builtin_interfaces/Time stamp (0.4 carries a std_msgs/Header)"
                                if hasattr(msg, "stamp") else "recorded before quadruped_msgs, a labelled "
                                "sensor_msgs/JointState (version 0.2)"))
        b.add(topic, msg)
    s = b.series()
    if not s.t:
        raise ValueError(f"{bag}: no complete samples of {', '.join(SeriesBuilder.TOPICS)}")
    return s


def timing_from_bag(bag) -> dict:
    """The simulator's last timing report in a bag (achieved real-time factor, answer latency
    p50/p99, late and missing shares; quadruped_sim.timing), numbers as floats; {} if none."""
    last = None
    for _, _, msg in decoded(bag, {interface.DIAGNOSTICS}):
        for st in msg.status:
            if st.name == TIMING_STATUS:
                last = st
    out = {}
    for kv in (last.values if last is not None else []):
        try:
            out[kv.key] = float(kv.value)
        except ValueError:
            if kv.key == "pace":         # free-running: why the pace is what it is
                out[kv.key] = kv.value
    out.pop("sim_time_s", None)
    return out


def push_outcome(series, bag, push: dict) -> dict:
    """When the push was applied (from the bag) and whether the walk survived it, judged as the
    experiments judge Fig 5.4 (Sec 5.2.3: no fall, and the walk persists SETTLE s after the push on)."""
    applied = None
    for _, _, msg in decoded(bag, {interface.PUSH_APPLIED}):
        applied = seconds(to_ns(msg.header.stamp))
    fell = series.summary()["fell"]
    survived = applied is not None and not fell and walk_persists(series, applied + SETTLE)
    return {"leg": push["leg"], "force": push["force"], "cycle": push["cycle"], "applied_at_s": applied,
            "fell": fell, "survived": bool(survived)}


def trial_summary(spec, run) -> dict:
    """summary.json of a graph trial: ``run`` is what the runner gave (series, bag, wall, cpu)."""
    s = run.series.summary()
    s["layout"] = spec.layout
    s["wall_duration_s"] = run.wall
    s["real_time_factor"] = s["sim_duration_s"] / run.wall if run.wall > 0 else None
    s["timing"] = timing_from_bag(run.bag)
    if spec.push:
        s["push"] = push_outcome(run.series, run.bag, spec.push)
    periods = s["sim_duration_s"] / CONTROL_PERIOD
    if run.cpu and periods > 0:
        s["cpu_ms_per_period"] = {k: 1e3 * v / periods for k, v in run.cpu.items()}
    s["configuration"] = spec.record()
    return s
