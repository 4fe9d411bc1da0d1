"""Offscreen clips of a simulated grip: frames from the fixed camera "front" of models/scene.xml,
written as MP4 (imageio-ffmpeg), GIF and a PNG of the final state; files appear only once complete."""

from __future__ import annotations

import os
import tempfile
import warnings
from pathlib import Path

import mujoco
import numpy as np

from ..analytic.errors import EnvironmentProblem, ParameterError
from ..analytic.outputs import check_output_file

CAMERA = "front"
CLIP_SUFFIXES = (".mp4", ".gif")


def clip_paths(clip=None, gif=None) -> dict:
    """The files of a clip: ``clip`` (.mp4 or .gif, by its extension) with the final frame as a PNG of
    the same name beside it, and ``gif`` (.gif) besides; each checked writable before any work.
    Keyword arguments of ``ClipRecorder.write`` (empty when no clip is asked for)."""
    out = {}
    if clip is not None:
        path = check_output_file(clip, "--clip", CLIP_SUFFIXES)
        out["mp4" if path.suffix.lower() == ".mp4" else "gif"] = path
        out["png"] = path.with_suffix(".png")
    if gif is not None:
        path = check_output_file(gif, "--gif", (".gif",))
        if "gif" in out and Path(os.path.abspath(out["gif"])) != Path(os.path.abspath(path)):
            raise ParameterError("--gif", str(gif), f"unset when --clip is a GIF already ({out['gif']})")
        out["gif"] = path
    return out


def check_renderer() -> None:
    """EnvironmentProblem unless an offscreen OpenGL context can be made here (MUJOCO_GL): found
    before a long run, not after it."""
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(size=[0.01, 0.0, 0.0])
    model = spec.compile()
    try:
        with warnings.catch_warnings():  # GLFW warns before it fails; the error below says it all
            warnings.simplefilter("ignore")
            renderer = mujoco.Renderer(model, 16, 16)
    except Exception as exc:
        raise EnvironmentProblem(
            f"offscreen rendering (MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r})",
            f"no OpenGL context ({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})",
            "install libegl1 (or libosmesa6) and set MUJOCO_GL=egl (or osmesa), or run without clips",
        ) from None
    renderer.close()


class ClipRecorder:
    """Captures a frame every ``frame_time`` seconds of simulated time (the default gives a clip of
    about 15 s at ``fps`` for a full grip with both pulls). ``width`` x ``height`` pixels."""

    def __init__(self, width: int = 640, height: int = 360, frame_time: float = 0.05, fps: int = 30):
        if not (16 <= width <= 1280 and 16 <= height <= 720):
            raise ParameterError(
                "width/height", (width, height), "16..1280 x 16..720 pixels (models/scene.xml offscreen buffer)"
            )
        if not frame_time > 0:
            raise ParameterError("frame_time", frame_time, "> 0 s")
        if not 1 <= fps <= 120:
            raise ParameterError("fps", fps, "1..120")
        self.width, self.height, self.frame_time, self.fps = int(width), int(height), float(frame_time), int(fps)
        self.frames: list[np.ndarray] = []
        self.renderer = None
        self._next = 0.0

    def start(self, sim) -> None:
        try:
            self.renderer = mujoco.Renderer(sim.m, self.height, self.width)
        except Exception as exc:
            raise EnvironmentProblem(
                f"offscreen rendering (MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r})",
                f"no OpenGL context ({type(exc).__name__}: {exc})",
                "install libegl1 (or libosmesa6) and set MUJOCO_GL=egl (or osmesa)",
            ) from None
        self._next = sim.d.time
        self.maybe_capture(sim)

    def maybe_capture(self, sim) -> None:
        if self.renderer is None or sim.d.time + 1e-12 < self._next:
            return
        self.capture(sim)
        self._next = sim.d.time + self.frame_time

    def capture(self, sim) -> np.ndarray:
        self.renderer.update_scene(sim.d, camera=CAMERA)
        frame = self.renderer.render().copy()
        self.frames.append(frame)
        return frame

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None

    def write(
        self, mp4: str | Path | None = None, gif: str | Path | None = None, png: str | Path | None = None
    ) -> list[Path]:
        """Write the clip (MP4, GIF) and the last frame (PNG) into existing folders; every file is
        written to a temporary name beside it first and all are renamed once all are complete, so a
        crash never leaves a half-written file or a clip beside another run's frame."""
        if not self.frames:
            raise RuntimeError("no frames were captured")
        import imageio.v2 as imageio

        written: list[tuple[str, Path]] = []
        try:
            for path, kind in ((mp4, "mp4"), (gif, "gif"), (png, "png")):
                if path is None:
                    continue
                path = Path(path)
                fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".{kind}", dir=path.parent)
                os.close(fd)
                written.append((tmp, path))
                if kind == "mp4":
                    imageio.mimwrite(
                        tmp, self.frames, fps=self.fps, codec="libx264", macro_block_size=8, ffmpeg_log_level="error"
                    )
                elif kind == "gif":
                    step = max(1, len(self.frames) // 150)
                    imageio.mimwrite(tmp, self.frames[::step], duration=1000.0 * step / self.fps, loop=0)
                else:
                    imageio.imwrite(tmp, self.frames[-1])
                os.chmod(tmp, 0o644)
        except BaseException:
            for tmp, _ in written:
                Path(tmp).unlink(missing_ok=True)
            raise
        for tmp, path in written:  # every file complete: only now do they replace what was there
            os.replace(tmp, path)
        return [path for _, path in written]
