"""Offscreen clips of a simulated grip: frames from the fixed camera "front" of models/scene.xml,
written as MP4 (imageio-ffmpeg), GIF and a PNG of the final state; files appear only once complete."""

from __future__ import annotations

import ctypes.util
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


GL_BACKENDS = ("egl", "osmesa", "glfw")
"""OpenGL backends an offscreen renderer can use on Linux: EGL (libEGL, headless, GPU or Mesa),
OSMesa (Debian's libosmesa6, software) and GLFW (needs a display)."""


def choose_backend(backend: str | None = None) -> str:
    """The OpenGL backend of a new renderer: ``backend`` if given, else the environment's
    MUJOCO_GL, else EGL when libEGL is found, else OSMesa when libOSMesa is found. Chosen here,
    when a renderer is made, not when a module is imported; EnvironmentProblem when none fits."""
    source = "backend"
    if backend is None:
        backend, source = os.environ.get("MUJOCO_GL", "").strip().lower() or None, "MUJOCO_GL"
    if backend is None:
        for name, library in (("egl", "EGL"), ("osmesa", "OSMesa")):
            if ctypes.util.find_library(library):
                return name
        raise EnvironmentProblem(
            "offscreen rendering",
            "neither libEGL nor libOSMesa is installed",
            "install libegl1 (or libosmesa6), or run without clips",
        )
    if backend not in GL_BACKENDS:
        raise EnvironmentProblem(
            f"offscreen rendering ({source}={backend!r})",
            f"not one of {', '.join(GL_BACKENDS)}",
            "use egl or osmesa, or unset MUJOCO_GL to let leafgrip choose",
        )
    return backend


def _gl_context(backend: str, width: int, height: int):
    """A current OpenGL context of ``backend`` (its module imported only now). PyOpenGL binds one
    platform per process: a second backend in the same process fails with a clear error."""
    import importlib

    try:
        with warnings.catch_warnings():  # GLFW warns before it fails; the error below says it all
            warnings.simplefilter("ignore")
            module = importlib.import_module(f"mujoco.{backend}")
            context = module.GLContext(width, height)
            context.make_current()
    except Exception as exc:
        loaded = os.environ.get("PYOPENGL_PLATFORM")
        raise EnvironmentProblem(
            f"offscreen rendering (MUJOCO_GL={backend!r})",
            f"no OpenGL context ({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})"
            + (f"; this process already renders with {loaded!r}" if loaded and loaded != backend else ""),
            "install libegl1 (or libosmesa6) and set MUJOCO_GL=egl (or osmesa), or run without clips",
        ) from None
    return context


class OffscreenRenderer:
    """Renders a model's scene from one of its cameras into an RGB array, offscreen, with the
    OpenGL backend ``choose_backend(backend)`` picks now. ``width`` x ``height`` pixels, within the
    model's offscreen buffer (models/scene.xml: 1280 x 720)."""

    def __init__(self, model, width: int, height: int, backend: str | None = None):
        if not (16 <= width <= model.vis.global_.offwidth and 16 <= height <= model.vis.global_.offheight):
            raise ParameterError(
                "width/height",
                (width, height),
                f"16..{model.vis.global_.offwidth} x 16..{model.vis.global_.offheight} pixels (the model's "
                "offscreen buffer)",
            )
        self.backend = choose_backend(backend)
        self.model, self.width, self.height = model, int(width), int(height)
        self._context = _gl_context(self.backend, self.width, self.height)
        self._scene = mujoco.MjvScene(model, maxgeom=10000)
        self._option = mujoco.MjvOption()
        self._camera = mujoco.MjvCamera()
        self._perturb = mujoco.MjvPerturb()
        try:  # a backend may hand out a context that is none (GLFW without a display only warns)
            self._mjr = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
            mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._mjr)
        except Exception as exc:
            self._context = None
            raise EnvironmentProblem(
                f"offscreen rendering (MUJOCO_GL={self.backend!r})",
                f"no OpenGL context ({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})",
                "install libegl1 (or libosmesa6) and set MUJOCO_GL=egl (or osmesa), or run without clips",
            ) from None
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)
        self._pixels = np.empty((self.height, self.width, 3), dtype=np.uint8)

    def render(self, data, camera: str = CAMERA) -> np.ndarray:
        """The picture (height, width, 3) uint8 of ``data`` seen from the model's camera ``camera``."""
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._camera.fixedcamid = self.model.camera(camera).id
        self._context.make_current()
        mujoco.mjv_updateScene(
            self.model, data, self._option, self._perturb, self._camera, mujoco.mjtCatBit.mjCAT_ALL.value, self._scene
        )
        mujoco.mjr_render(self._rect, self._scene, self._mjr)
        mujoco.mjr_readPixels(self._pixels, None, self._rect, self._mjr)
        return np.flipud(self._pixels).copy()

    def close(self) -> None:
        if self._context is not None:
            self._context.make_current()
            self._mjr.free()
            self._context.free()
            self._context = None


def check_renderer(backend: str | None = None) -> str:
    """The backend a renderer would use here (``choose_backend``), after making one: an
    EnvironmentProblem is found before a long run, not after it."""
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(size=[0.01, 0.0, 0.0])
    spec.worldbody.add_camera(name=CAMERA)
    renderer = OffscreenRenderer(spec.compile(), 16, 16, backend)
    renderer.close()
    return renderer.backend


class ClipRecorder:
    """Captures a frame every ``frame_time`` seconds of simulated time (the default gives a clip of
    about 15 s at ``fps`` for a full grip with both pulls). ``width`` x ``height`` pixels; ``backend``:
    the OpenGL backend (``choose_backend``: None takes MUJOCO_GL or finds one), chosen at ``start``."""

    def __init__(
        self, width: int = 640, height: int = 360, frame_time: float = 0.05, fps: int = 30, backend: str | None = None
    ):
        if not (16 <= width <= 1280 and 16 <= height <= 720):
            raise ParameterError(
                "width/height", (width, height), "16..1280 x 16..720 pixels (models/scene.xml offscreen buffer)"
            )
        if not frame_time > 0:
            raise ParameterError("frame_time", frame_time, "> 0 s")
        if not 1 <= fps <= 120:
            raise ParameterError("fps", fps, "1..120")
        self.width, self.height, self.frame_time, self.fps = int(width), int(height), float(frame_time), int(fps)
        self.backend = backend
        self.frames: list[np.ndarray] = []
        self.renderer = None
        self._next = 0.0
        self.metres_per_pixel: float | None = None
        """The frames' scale in the fingers' plane z = 0 (m per pixel), known once started."""

    def start(self, sim) -> None:
        self.renderer = OffscreenRenderer(sim.m, self.width, self.height, self.backend)
        self.metres_per_pixel = metres_per_pixel(sim.m, CAMERA, self.height)
        self._next = sim.d.time
        self.maybe_capture(sim)

    def maybe_capture(self, sim) -> None:
        if self.renderer is None or sim.d.time + 1e-12 < self._next:
            return
        self.capture(sim)
        self._next = sim.d.time + self.frame_time

    def capture(self, sim) -> np.ndarray:
        frame = self.renderer.render(sim.d, CAMERA)
        self.frames.append(frame)
        return frame

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None

    def write(
        self,
        mp4: str | Path | None = None,
        gif: str | Path | None = None,
        png: str | Path | None = None,
        caption: str = "",
    ) -> list[Path]:
        """Write the clip (MP4, GIF) and the last frame (PNG: with a scale bar in the fingers' plane
        and ``caption`` above it, e.g. the object's pose) into existing folders; every file is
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
                elif self.metres_per_pixel is not None:
                    _annotated_frame(self.frames[-1], self.metres_per_pixel, caption, tmp)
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


def metres_per_pixel(model, camera: str, height: int) -> float:
    """The scale (m per pixel) of a ``height``-pixel frame of ``camera``, a camera of the world body
    looking straight down -z (models/scene.xml's "front"), in the plane z = 0 of the fingers."""
    cam = model.camera(camera)
    distance = float(model.cam_pos[cam.id][2])
    return 2.0 * distance * float(np.tan(np.radians(model.cam_fovy[cam.id]) / 2.0)) / height


SCALE_BARS = (1e-3, 2e-3, 5e-3, 10e-3, 20e-3, 50e-3, 100e-3)
"""Scale bar lengths (m): the longest that fits in a fifth of the frame's width."""


def _annotated_frame(frame: np.ndarray, metres_per_pixel: float, caption: str, path) -> None:
    """The frame as a PNG at its own pixel size with a scale bar (in the fingers' plane) in its lower
    left corner and ``caption`` above it."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    h, w = frame.shape[:2]
    dpi = 100.0
    fig = Figure(figsize=(w / dpi, (h + 40) / dpi), dpi=dpi)
    ax = fig.add_axes((0.0, 0.0, 1.0, h / (h + 40)))
    ax.imshow(frame, interpolation="nearest")
    ax.set_axis_off()
    fits = [b for b in SCALE_BARS if b / metres_per_pixel <= w / 5] or [SCALE_BARS[0]]
    bar = fits[-1]
    px = bar / metres_per_pixel
    ax.add_patch(Rectangle((12, h - 18), px, 6, color="white", ec="black", lw=0.8))
    ax.text(12 + px / 2, h - 24, f"{1e3 * bar:g} mm", color="white", ha="center", va="bottom", fontsize=9,
            bbox=dict(facecolor="black", alpha=0.5, lw=0, pad=1))  # fmt: skip
    fig.text(0.01, 1.0 - 20 / (h + 40), caption, fontsize=9, va="center", ha="left")
    fig.savefig(path, format="png", dpi=dpi)
