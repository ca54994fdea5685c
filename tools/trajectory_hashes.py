"""SHA-256 of 13 in-process trajectories, to show a refactoring changed no number:
`python tools/trajectory_hashes.py before.json`, change the code, `python tools/trajectory_hashes.py after.json`,
then compare the two files (every key equal). Cases: the three patterns, rigid joints, the coordination, pushes
with and without it, a step, a slope, another stance gain, Tegotae, the contact bounce, f_n as the total force."""
import hashlib
import json
import sys

import numpy as np

from quadruped_runners import inprocess
from quadruped_runners.spec import build

CASES = {
    "ref": ("ref", [], {}), "lng": ("lng", [], {}), "fst": ("fst", [], {}),
    "ref_rigid": ("ref", ["sim.joints=rigid"], {}),
    "ref_acm": ("ref", [], {"coordination": True}),
    "push_hl": ("ref", ["push.leg=HL", "push.force=6", "push.after=1"], {}),
    "push_hl_acm": ("ref", ["push.leg=HL", "push.force=10", "push.after=1"], {"coordination": True}),
    "step": ("ref", ["terrain.type=hind_step", "terrain.height=0.02", "terrain.at_time=1.5"], {}),
    "slope": ("ref", ["terrain.type=slope", "terrain.angle_deg=5", "terrain.start_x=0.1"], {}),
    "c_0.75": ("ref", ["c=0.75"], {}),
    "tegotae": ("ref", ["controller=tegotae"], {}),
    "bounce": ("ref", ["sim.contact_restitution=0.5"], {}),
    "total": ("ref", ["sim.foot_force=total"], {}),
}
FIELDS = ("t", "stance", "phi", "f_n", "chi", "base", "joints", "power", "ground")


def main(path: str) -> None:
    out = {}
    for name, (pattern, sets, fields) in CASES.items():
        s = inprocess.simulate(build(pattern, sets, duration=4.0, **fields))
        h = hashlib.sha256()
        for key in FIELDS:
            h.update(np.asarray(getattr(s, key), dtype=float).tobytes())
        out[name] = h.hexdigest()
        print(name, out[name][:16], flush=True)
    with open(path, "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1])
