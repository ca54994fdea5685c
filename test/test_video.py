"""quadruped video: frames that show the robot where the bag says it was."""
import numpy as np
import pytest
from PIL import Image

from quadruped_description.kinematics import inverse
from quadruped_trials.video import Renderer, render


def test_a_frame_shows_the_robot_and_follows_it():
    r = Renderer(240, 160)
    try:
        q, _ = inverse((0.0, 0.18), (0.0, 0.0))
        here = r.frame((0.0, 0.0, 0.19), (0, 0, 0, 1), list(q) * 4)
        moved = r.frame((3.0, 0.0, 0.19), (0, 0, 0, 1), list(q) * 4)     # the camera follows the trunk
        r.pb.resetBasePositionAndOrientation(r.robot, (0, 0, -50), (0, 0, 0, 1), physicsClientId=r.client)
        view = r.pb.computeViewMatrixFromYawPitchRoll((0.0, 0.0, 0.12), 0.75, 35, -18, 0, 2)
        empty = np.reshape(np.asarray(r.pb.getCameraImage(240, 160, view, r.proj, renderer=r.pb.ER_TINY_RENDERER,
                                                          physicsClientId=r.client)[2], dtype=np.uint8),
                           (160, 240, 4))[:, :, :3]
    finally:
        r.close()
    robot_pixels = np.any(np.abs(here.astype(int) - empty.astype(int)) > 30, axis=2).mean()
    assert 0.05 < robot_pixels < 0.6                    # the robot fills part of the frame
    centre = lambda img: img[40:120, 60:180].astype(int)  # noqa: E731
    assert np.abs(centre(here) - centre(moved)).mean() < 25   # the same robot at the centre, 3 m on


@pytest.mark.graph
def test_video_of_a_bag_as_gif_and_mp4(tmp_path):
    from quadruped_trials.cli import main as cli
    import json
    assert cli(["trial", "--out", str(tmp_path / "t"), "--duration", "4"]) == 0
    clip = Image.open(tmp_path / "t" / "clip.gif")             # the trial's own clip: its last 3 s
    assert clip.n_frames == 76 and clip.size == (480, 320)
    assert json.loads((tmp_path / "t" / "summary.json").read_text())["sim_duration_s"] == pytest.approx(4.0)
    assert render(tmp_path / "t" / "bag", tmp_path / "a.mp4", 1.0, 2.0, progress=False) == 26
    import imageio.v2 as imageio
    assert imageio.get_reader(tmp_path / "a.mp4").count_frames() == 26
    with pytest.raises(ValueError, match="nothing to render"):
        render(tmp_path / "t" / "bag", tmp_path / "b.gif", 9.0, 10.0, progress=False)
