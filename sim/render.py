"""Offscreen clips of a simulated grip: frames from the fixed camera "front" of models/scene.xml,
written as MP4 (imageio-ffmpeg), GIF and a PNG of the final state; files appear only once complete."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import mujoco
import numpy as np

from analytic.errors import ParameterError

CAMERA = "front"


class ClipRecorder:
    """Captures a frame every ``frame_time`` seconds of simulated time (the default gives a clip of
    about 15 s at ``fps`` for a full grip with both pulls). ``width`` x ``height`` pixels."""

    def __init__(self, width: int = 640, height: int = 360, frame_time: float = 0.05, fps: int = 30):
        if not (16 <= width <= 1280 and 16 <= height <= 720):
            raise ParameterError("width/height", (width, height), "16..1280 x 16..720 pixels (models/scene.xml offscreen buffer)")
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
            raise RuntimeError(f"offscreen rendering failed with MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r} "
                               f"({exc}); install libegl1 or libosmesa6 and set MUJOCO_GL=egl or osmesa") from None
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

    def write(self, mp4: str | Path | None = None, gif: str | Path | None = None,
              png: str | Path | None = None) -> list[Path]:
        """Write the clip (MP4, GIF) and the last frame (PNG); each file is written to a temporary
        name in its directory and renamed, so a crash never leaves a half-written file."""
        if not self.frames:
            raise RuntimeError("no frames were captured")
        import imageio.v2 as imageio

        out = []
        for path, kind in ((mp4, "mp4"), (gif, "gif"), (png, "png")):
            if path is None:
                continue
            path = Path(path)
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(suffix=f".{kind}", dir=path.parent)
            os.close(fd)
            try:
                if kind == "mp4":
                    imageio.mimwrite(tmp, self.frames, fps=self.fps, codec="libx264", macro_block_size=8,
                                     ffmpeg_log_level="error")
                elif kind == "gif":
                    step = max(1, len(self.frames) // 150)
                    imageio.mimwrite(tmp, self.frames[::step], duration=1000.0 * step / self.fps, loop=0)
                else:
                    imageio.imwrite(tmp, self.frames[-1])
                os.chmod(tmp, 0o644)
                os.replace(tmp, path)
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
            out.append(path)
        return out
