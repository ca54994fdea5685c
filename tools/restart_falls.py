"""How often a controller restarted after a kill topples the robot, in-process (docs/benchmark.md, fourteenth round).

`python tools/restart_falls.py --lost 0.3 --first 2.0:3.0:0.0125`: for each first kill time, the legs' controllers
are killed in turn (FL, HR, FR, HL, ``--gap`` s of sim time apart). A killed leg gets ``World.stand`` (what the
simulator gives a lost leg) for ``--lost`` s of sim time. Then a fresh core answers it, started from App. D (the
code as it is, ``--start app_d``) or from the leg's measured state (``--start measured``: a loaded foot in stance, as
far through it as the foot is behind the front of the stroke; a foot in the air in swing). It prints each run and
the falls over the runs. The world and the cores are stepped as quadruped_runners.inprocess steps them (lock-step,
no DDS), so this measures the physics and the cores alone, not the graph's timing.
"""
from __future__ import annotations

import argparse
import collections
import math

import numpy as np

from quadruped_description.kinematics import forward
from quadruped_description.model import LEGS
from quadruped_description.timebase import nanoseconds
from quadruped_runners import inprocess
from quadruped_runners.spec import build
from quadruped_runtime.controllers import make_core
from quadruped_runtime.lockstep import Answerer
from quadruped_sim.world import World
from quadruped_analysis.series import Series

ORDER = ("FL", "HR", "FR", "HL")         # test_ownership's order


def measured_phase(theta, f_n: float, L_str: float):
    """(stance, phi) with the swing ending at pi, from the leg's joint angles and foot force."""
    x = forward(theta)[0]
    done = (L_str / 2 - x) / L_str if f_n > 0 else (x + L_str / 2) / L_str
    done = min(max(done, 0.0), 1.0 - 1e-6)
    return (True, math.pi * (1 + done)) if f_n > 0 else (False, math.pi * done)


def run(first: float, lost: float, gap: float, start: str = "app_d", order=ORDER, pattern: str = "ref"):
    """The leg whose restart preceded a fall and the fall's sim time, or (None, None)."""
    spec = build(pattern, duration=first + gap * len(order))
    world = World(spec.world_config())
    try:
        h = world.config.control_period
        cores = [make_core(spec.legs[leg]) for leg in LEGS]
        answerers = [Answerer(nanoseconds(h)) for _ in LEGS]
        sent = [collections.deque(maxlen=1) for _ in LEGS]
        kills = {leg: (round((first + gap * j) / h), round((first + gap * j + lost) / h)) for j, leg in enumerate(order)}
        series, state, outs = Series(), world.state(), None
        for k in range(round(spec.duration / h) + 1):
            new = []
            for i, leg in enumerate(LEGS):
                k0, k1 = kills.get(leg, (-1, -1))
                if k0 <= k < k1:                       # killed: the simulator stands the leg
                    if k == k0:
                        world.stand(i)
                    new.append(outs[i])
                    continue
                if k == k1:                            # the new process's controller
                    cores[i], answerers[i] = make_core(spec.legs[leg]), Answerer(nanoseconds(h))
                    if start == "measured":
                        theta = state.position[3 * i:3 * i + 3]
                        stance, phi = measured_phase(theta, float(state.foot_force[i]), spec.legs[leg]["L_str"])
                        cores[i].take_over(stance, phi, theta, (0.0, 0.0, 0.0), 0.0, phi_aep=math.pi)
                new.append(inprocess._answer(i, cores[i], answerers[i], state, (0.0, 0.0), sent[i], world))
            outs = new
            if inprocess._record(series, state, outs, world):
                t = series.t[-1]
                return [leg for leg in order if kills[leg][0] * h <= t][-1], t
            world.step()
            state = world.state()
        return None, None
    finally:
        world.close()


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lost", type=float, default=0.3, help="sim s a killed leg stands before its restart")
    ap.add_argument("--first", default="2.0:3.0:0.05", help="first kill times, START:STOP:STEP (sim s)")
    ap.add_argument("--gap", type=float, default=3.5, help="sim s between two kills")
    ap.add_argument("--start", choices=("app_d", "measured"), default="app_d", help="where a restarted core starts")
    ap.add_argument("--legs", default=",".join(ORDER), help="the legs killed, in order")
    a = ap.parse_args(argv)
    lo, hi, step = (float(v) for v in a.first.split(":"))
    falls = runs = 0
    for first in np.arange(lo, hi, step):
        leg, t = run(float(first), a.lost, a.gap, a.start, tuple(a.legs.split(",")))
        runs, falls = runs + 1, falls + (leg is not None)
        print(f"first kill {first:.4f} s: " + (f"fell at {t:.3f} s after {leg}'s restart" if leg else "walked on"),
              flush=True)
    print(f"{falls} of {runs} runs fell (start {a.start}, lost {a.lost:g} s, kills {a.gap:g} s apart)")


if __name__ == "__main__":
    main()
