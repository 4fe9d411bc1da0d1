"""leafgrip.sim: the gripper simulated in MuJoCo (>= 4.0) with elastic rod fingers and the object,
built on the types of ``analytic`` (GripperConfig, Finger, Ellipse, Polygon).

Rendering is headless: unless MUJOCO_GL is set (or a display is there), the first import picks
EGL when libEGL is found and falls back to OSMesa (Debian's libosmesa6)."""

import ctypes.util as _ctypes_util
import os as _os


def _pick_gl() -> None:
    if _os.environ.get("MUJOCO_GL") or _os.environ.get("DISPLAY"):
        return
    for backend, library in (("egl", "EGL"), ("osmesa", "OSMesa")):
        if _ctypes_util.find_library(library):
            _os.environ["MUJOCO_GL"] = backend
            return


_pick_gl()

from .errors import SimulationError  # noqa: E402
from .objects import GraspObject  # noqa: E402
from .settings import SimSettings  # noqa: E402
from .simulate import Contacts, GripResult, PullTest, simulate_grip  # noqa: E402

__all__ = ["Contacts", "GraspObject", "GripResult", "PullTest", "SimSettings", "SimulationError", "simulate_grip"]
