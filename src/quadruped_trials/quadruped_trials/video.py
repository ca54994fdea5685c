"""`quadruped video BAG`: the robot walking, rendered from a trial's bag (no display needed).

Each frame puts the URDF's links where the bag says they were, /odom's base_link pose and the
/joint_states angles at that instant, in a PyBullet DIRECT client, and renders it with PyBullet's
offscreen TinyRenderer; the camera follows the trunk from its right-front (right legs blue, left orange). Drawn on the frame: the
sim time, and the last second of the gait (each leg's stance as a bar, from its phase states, as
in the gait diagram). Written as an animated GIF (Pillow) or an MP4 (imageio's ffmpeg).
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from quadruped_description.timebase import nanoseconds, NS, seconds
from quadruped_description import interface
from quadruped_description import model
from quadruped_description.model import LEGS
from quadruped_description.orientation import rotate


COLOURS = {"HL": (214, 96, 40), "FL": (240, 150, 80), "HR": (40, 110, 200), "FR": (100, 160, 230)}


def _read(bag, start: float, end: float):
    """Poses (odom ns -> base_link position, orientation), joint angles (ns -> 12), stance (ns -> 4 bools)."""
    from quadruped_recorder.bag import decoded
    from quadruped_runtime.stamps import to_ns

    topics = {interface.ODOM, interface.JOINT_STATES} | {interface.phase_state_topic(leg) for leg in model.LEGS}
    poses, joints, stance = {}, {}, {}
    lo, hi = nanoseconds(start - 1.0), nanoseconds(end)
    for topic, _, msg in decoded(bag, topics):
        ns = to_ns(msg.header.stamp)
        if not lo <= ns <= hi:
            continue
        if topic == interface.ODOM:
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            poses[ns] = ((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
        elif topic == interface.JOINT_STATES:
            joints[ns] = list(msg.position)
        else:
            leg = topic.split("/")[1]
            stance.setdefault(ns, {})[leg] = bool(msg.stance)
    return poses, joints, stance


class Renderer:
    """A DIRECT PyBullet client holding the model and a ground plane, posed frame by frame."""

    def __init__(self, width: int, height: int):
        import pybullet as pb
        self.pb, self.size = pb, (width, height)
        self.client = pb.connect(pb.DIRECT)
        with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
            f.write(model.urdf())
        try:
            self.robot = pb.loadURDF(f.name, flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=self.client)
        finally:
            os.unlink(f.name)
        plane = pb.createVisualShape(pb.GEOM_BOX, halfExtents=(50, 50, 0.001), rgbaColor=(0.82, 0.82, 0.78, 1),
                                     physicsClientId=self.client)
        pb.createMultiBody(0, -1, plane, (0, 0, -0.001), physicsClientId=self.client)
        for x in range(-2, 60):          # a line every 0.5 m, to see the robot move
            line = pb.createVisualShape(pb.GEOM_BOX, halfExtents=(0.004, 3, 0.0005), rgbaColor=(0.6, 0.6, 0.55, 1),
                                        physicsClientId=self.client)
            pb.createMultiBody(0, -1, line, (0.5 * x, 0, 0.0), physicsClientId=self.client)
        names = {pb.getJointInfo(self.robot, i, physicsClientId=self.client)[1].decode(): i
                 for i in range(pb.getNumJoints(self.robot, physicsClientId=self.client))}
        self.joints = [names[n] for n in model.JOINT_NAMES]
        self.proj = pb.computeProjectionMatrixFOV(40, width / height, 0.02, 20)

    def frame(self, position, orientation, angles) -> np.ndarray:
        pb, c = self.pb, self.client
        off = rotate(orientation, (model.COM_X, 0.0, 0.0))          # PyBullet places the centre of mass
        com = tuple(p + o for p, o in zip(position, off))
        pb.resetBasePositionAndOrientation(self.robot, com, orientation, physicsClientId=c)
        for j, a in zip(self.joints, angles):
            pb.resetJointState(self.robot, j, a, 0.0, physicsClientId=c)
        target = (position[0], position[1], 0.12)
        view = pb.computeViewMatrixFromYawPitchRoll(target, 0.75, 35, -18, 0, 2)
        w, h = self.size
        img = pb.getCameraImage(w, h, view, self.proj, renderer=pb.ER_TINY_RENDERER, physicsClientId=c)[2]
        return np.reshape(np.asarray(img, dtype=np.uint8), (h, w, 4))[:, :, :3]

    def close(self):
        self.pb.disconnect(self.client)


def _overlay(rgb: np.ndarray, t: float, history):
    """Sim time, and the last second's stance of each leg (bars, newest at the right)."""
    from PIL import Image, ImageDraw
    img = Image.fromarray(rgb)
    d = ImageDraw.Draw(img)
    w, h = img.size
    d.rectangle((0, 0, w, 18), fill=(255, 255, 255))
    d.text((6, 3), f"t = {t:6.2f} s  (sim)", fill=(0, 0, 0))
    x0, x1, y0, row = w - 170, w - 10, h - 74, 13
    d.rectangle((x0 - 30, y0 - 4, x1 + 4, y0 + 4 * row + 16), fill=(255, 255, 255))
    for k, leg in enumerate(LEGS):
        y = y0 + k * row
        d.text((x0 - 26, y - 1), leg, fill=(0, 0, 0))
        for ts, st in history:
            if st.get(leg):
                x = x1 - (t - ts) * (x1 - x0)
                d.line((x, y + 2, x, y + row - 3), fill=COLOURS[leg])
    d.text((x0, y0 + 4 * row + 2), "stance, the last 1 s", fill=(80, 80, 80))
    return np.asarray(img)


def render(bag, out, start: float | None = None, end: float | None = None, fps: float = 25.0,
           size=(480, 320), progress: bool = True) -> int:
    """Render the bag's walk between sim times ``start`` and ``end`` (s) to ``out`` (.gif or .mp4);
    returns the number of frames."""
    from tqdm import tqdm

    out = Path(out)
    if out.suffix not in (".gif", ".mp4"):
        raise ValueError(f"{out}: the video is written as .gif or .mp4")
    from quadruped_recorder.bag import info
    d = info(bag)
    t0, t1 = d["start_s"], d["start_s"] + d["duration_s"]
    start = t0 if start is None else max(start, t0)
    end = t1 if end is None else min(end, t1)
    if end <= start:
        raise ValueError(f"nothing to render between {start:.3f} s and {end:.3f} s (the bag spans "
                         f"{t0:.3f}-{t1:.3f} s)")
    poses, joints, stance = _read(bag, start, end)
    step = round(NS / fps)
    times = [ns for ns in sorted(joints) if ns in poses and nanoseconds(start) <= ns <= nanoseconds(end)]
    chosen, nxt = [], None
    for ns in times:                       # one frame every 1/fps of sim time
        if nxt is None or ns >= nxt:
            chosen.append(ns)
            nxt = ns + step
    if not chosen:
        raise ValueError(f"{bag}: no /odom with /joint_states between {start:.3f} s and {end:.3f} s")
    stance_times = sorted(stance)
    r = Renderer(*size)
    frames = []
    try:
        for ns in tqdm(chosen, desc="rendering", unit="frame", disable=not progress):
            t = seconds(ns)
            hist = [(seconds(s), stance[s]) for s in stance_times if ns - NS <= s <= ns]
            frames.append(_overlay(r.frame(*poses[ns], joints[ns]), t, hist))
    finally:
        r.close()
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix == ".gif":
        from PIL import Image
        imgs = [Image.fromarray(f).quantize(colors=128) for f in frames]
        imgs[0].save(out, save_all=True, append_images=imgs[1:], duration=round(1000 / fps), loop=0,
                     optimize=True)
    else:
        import imageio.v2 as imageio
        with imageio.get_writer(out, fps=fps, codec="libx264", quality=7, macro_block_size=16) as w:
            for f in frames:
                w.append_data(f)
    return len(frames)
