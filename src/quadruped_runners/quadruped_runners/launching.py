"""What `ros2 launch quadruped_runners walk.launch.py` starts: the trial's graph from the one list both trial
layouts read (bringup.graph_nodes), for a launch system instead of the trial's own bring-up.

The launch file (launch/walk.launch.py) only maps each node to launch_ros's ``Node``; everything it starts is
decided here, so `ros2 launch`, `quadruped trial --layout nodes` and the README's `ros2 run` lines start the
same nodes with the same parameters. Two differences, both because no bring-up drives the graph: every leg
controller configures and activates itself at start-up (the trial's bring-up configures them in order, after
the recorder follows their topics), and the simulator starts unpaused (lock-step waits for the four legs to
answer; the recorder may miss the first periods a trial's bag would hold).
"""
from __future__ import annotations

from pathlib import Path

from .bringup import GraphNode, graph_nodes
from .spec import TrialSpec, build

# the launch arguments: name -> (default, description)
ARGUMENTS = {
    "pattern": ("ref", "walking pattern: ref, lng, fst (Sec 5.4), or a pattern file"),
    "coordination": ("false", "run the ascending coordination (Sec 5.3)"),
    "push_leg": ("", "push at this leg's swing onset (HL, FL, HR, FR); empty: no push"),
    "push_force": ("10.0", "the push's force toward the left (N)"),
    "push_after": ("5.0", "count swing onsets from this sim time (s)"),
    "out": ("", "record the bag here (a directory that does not exist yet); empty: bags/launch_<time>"),
    "foxglove": ("", "serve the live graph to Foxglove on this port (127.0.0.1); empty: no"),
    "duration": ("20.0", "sim seconds; the simulator holds there"),
    "set": ("", "more KEY=VALUE items of the trial grammar, separated by spaces (quadruped_runners/spec.py)"),
}


def spec_of(values: dict) -> TrialSpec:
    """The TrialSpec the launch arguments ask for (ValueError names a bad one)."""
    unknown = sorted(set(values) - set(ARGUMENTS))
    if unknown:
        raise ValueError(f"unknown launch argument(s) {', '.join(unknown)}: expected {', '.join(ARGUMENTS)}")
    v = {k: str(values.get(k, d)).strip() for k, (d, _) in ARGUMENTS.items()}
    sets = v["set"].split() if v["set"] else []
    if v["push_leg"]:
        sets += [f"push.leg={v['push_leg']}", f"push.force={v['push_force']}", f"push.after={v['push_after']}"]
    if v["coordination"].lower() not in ("true", "false"):
        raise ValueError(f"coordination:={v['coordination']}: expected true or false")
    try:
        duration = float(v["duration"])
        foxglove = int(v["foxglove"]) if v["foxglove"] else None
    except ValueError as e:
        raise ValueError(f"duration:= or foxglove:=: {e}") from None
    return build(v["pattern"], sets, duration=duration, layout="nodes", foxglove=foxglove,
                 coordination=v["coordination"].lower() == "true")


def launch_nodes(values: dict, bag_dir: Path) -> list[GraphNode]:
    """Every node `ros2 launch` starts, with its parameters: graph_nodes, the leg controllers self-starting and
    the simulator unpaused."""
    spec = spec_of(values)
    spec.refuse_for("processes")
    out = []
    for n in graph_nodes(spec, Path(bag_dir)):
        params = dict(n.params)
        if n.leg is not None:
            # the first answer waits for the recorder too: the bag holds the commands and phase states from t = 0
            params.update({"leg": n.leg, "configure_at_start": True, "wait_for_subscribers": ["/recorder"]})
        if n.name == "simulator":       # unpaused; the first step waits for the recorder (the bag holds t = 0 on)
            params["start_paused"] = False
            params["wait_for_subscribers"] = ["/recorder"]
        out.append(GraphNode(n.name, n.package, n.executable, n.node, params, n.params_file, n.leg))
    return out
