"""leafgrip.sim: the gripper simulated in MuJoCo (>= 4.0) with elastic rod fingers and the object,
built on the types of ``analytic`` (GripperConfig, Finger, Ellipse, Polygon).

Rendering is headless: unless MUJOCO_GL is set (or a display is there), the first import picks
EGL when libEGL is found and falls back to OSMesa (Debian's libosmesa6).

MuJoCo is imported on first use of a name that needs it (``sim.simulate_grip``, say), not by
``import sim``: the command line's analytic subcommands run without it, and a MuJoCo that cannot be
loaded is reported as an environment problem (``load_mujoco``)."""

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

_LAZY = {"Contacts": "simulate", "GripResult": "simulate", "PullTest": "simulate", "simulate_grip": "simulate"}


def load_mujoco():
    """The mujoco module, or an EnvironmentProblem that says why it cannot be loaded (not
    installed, or MUJOCO_GL names a backend this machine does not have)."""
    from ..analytic.errors import EnvironmentProblem

    try:
        import mujoco
    except ImportError as err:
        raise EnvironmentProblem("mujoco", f"cannot be imported ({err})", 'pip install "mujoco>=4.0,<5"') from None
    except RuntimeError as err:  # MuJoCo checks MUJOCO_GL when it is imported
        raise EnvironmentProblem(f"MUJOCO_GL={_os.environ.get('MUJOCO_GL', '')!r}", str(err),
                                 "use egl or osmesa, or unset it to let leafgrip choose") from None
    return mujoco


def __getattr__(name):
    if name in _LAZY:
        import importlib

        load_mujoco()
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value  # found directly from now on
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["Contacts", "GraspObject", "GripResult", "PullTest", "SimSettings", "SimulationError", "simulate_grip"]
