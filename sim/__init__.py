"""leafgrip.sim: the gripper simulated in MuJoCo with elastic rod fingers and the object, built on
the types of ``analytic`` (GripperConfig, Finger, Ellipse, Polygon): flex rods under mujoco >= 4.0,
or cable fingers under mujoco 3.17 (``SimSettings(fingers="cable")``, ``sim.cable``).

Rendering is headless: each renderer (``sim.render.OffscreenRenderer``) chooses its OpenGL
backend when it is made: the one asked for, else MUJOCO_GL, else EGL when libEGL is found, else
OSMesa (Debian's libosmesa6). Importing leafgrip changes no environment variable.

MuJoCo is imported on first use of a name that needs it (``sim.simulate_grip``, say), not by
``import sim``: the command line's analytic subcommands run without it, and a MuJoCo that cannot be
loaded is reported as an environment problem (``load_mujoco``)."""

import os as _os

from .errors import SimulationError
from .objects import GraspObject
from .settings import SimSettings

_LAZY = {
    "Contacts": "results",
    "GripResult": "results",
    "PullOutcome": "results",
    "PullTest": "results",
    "simulate_grip": "protocol",
}


def load_mujoco():
    """The mujoco module, or an EnvironmentProblem that says why it cannot be loaded (not
    installed, or MUJOCO_GL names a backend this machine does not have)."""
    from ..analytic.errors import EnvironmentProblem

    try:
        import mujoco
    except ImportError as err:
        raise EnvironmentProblem("mujoco", f"cannot be imported ({err})", 'pip install "mujoco>=4.0,<4.2"') from None
    except RuntimeError as err:  # MuJoCo checks MUJOCO_GL when it is imported
        raise EnvironmentProblem(
            f"MUJOCO_GL={_os.environ.get('MUJOCO_GL', '')!r}",
            str(err),
            "use egl or osmesa, or unset it to let leafgrip choose",
        ) from None
    return mujoco


def __getattr__(name):
    if name in _LAZY:
        import importlib

        load_mujoco()
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value  # found directly from now on
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "Contacts",
    "GraspObject",
    "GripResult",
    "PullOutcome",
    "PullTest",
    "SimSettings",
    "SimulationError",
    "simulate_grip",
]
