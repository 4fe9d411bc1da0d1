"""Headless clips: frames from the fixed camera are not blank and show the fingers; files are complete."""

import os

import numpy as np
import pytest
import tolerances as tol

from leafgrip.analytic.catalogue import default_gripper
from leafgrip.analytic.errors import EnvironmentProblem
from leafgrip.sim import SimSettings, simulate_grip

pytestmark = pytest.mark.slow  # simulates and renders a clip

render = pytest.importorskip("leafgrip.sim.render")

FINGER_RGB = np.array([0.10, 0.12, 0.16]) * 255  # material "finger" in models/leafgrip.xml


@pytest.fixture(scope="module")
def recorder():
    rec = render.ClipRecorder(width=320, height=180, frame_time=0.5)
    try:
        simulate_grip(default_gripper(), settings=SimSettings(elements=20), recorder=rec)
    except EnvironmentProblem as err:
        pytest.skip(f"no offscreen OpenGL here ({os.environ.get('MUJOCO_GL')}): {err}")
    yield rec
    rec.close()


def test_frames_are_not_blank_and_show_the_fingers(recorder):
    assert len(recorder.frames) >= 3
    last = recorder.frames[-1].astype(float)
    assert last.shape == (180, 320, 3)
    assert last.std() > 10.0
    finger = np.all(np.abs(last - FINGER_RGB) < 40, axis=2)
    # the fingers run across the middle of the picture, from the base plate to the drive plate
    cols = np.flatnonzero(finger.any(axis=0))
    assert finger.sum() > 100 and cols.max() - cols.min() > 0.3 * last.shape[1]
    # and the picture changes while the stroke ramps
    assert np.abs(recorder.frames[0].astype(float) - last).mean() > 0.5


def test_clip_files_are_written_whole(recorder, tmp_path):
    import imageio.v2 as imageio

    paths = recorder.write(mp4=tmp_path / "grip.mp4", gif=tmp_path / "grip.gif", png=tmp_path / "grip.png")
    assert [p.name for p in paths] == ["grip.mp4", "grip.gif", "grip.png"]
    assert all(p.stat().st_size > 1000 for p in paths)
    assert sorted(os.listdir(tmp_path)) == ["grip.gif", "grip.mp4", "grip.png"]  # no temporary leftovers
    frames = imageio.mimread(tmp_path / "grip.mp4", memtest=False)
    assert len(frames) == len(recorder.frames)
    png = imageio.imread(tmp_path / "grip.png")[..., :3]  # the last frame, a caption band above it
    assert png.shape == (180 + 40, 320, 3)
    assert np.abs(png[40:].astype(float) - recorder.frames[-1].astype(float)).mean() < 2.0


def test_the_scale_of_the_frames_is_the_fingers_span(recorder):
    """``metres_per_pixel`` (the final frame's scale bar) read against the picture: the fingers run
    from the base at x = 0 to the drive at x = L - d, and their clamped end edges half an element
    h beyond each (measured: 92.0 mm against 90.0 mm at 0.74 mm a pixel)."""
    cfg = default_gripper()
    h = cfg.finger.length / 20
    last = recorder.frames[-1].astype(float)
    finger = np.all(np.abs(last - FINGER_RGB) < 40, axis=2)
    cols = np.flatnonzero(finger.any(axis=0))
    span = (cols.max() - cols.min() + 1) * recorder.metres_per_pixel
    assert span == pytest.approx(cfg.finger.length - cfg.stroke + h, rel=tol.RENDER_SCALE_REL)
