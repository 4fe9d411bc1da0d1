"""Gripper configurations the simulation tests share (SI: the 100 x 10 x 0.3 mm steel strip)."""

import math

import mujoco
import pytest

from leafgrip.analytic import GripperConfig, LowerFinger
from leafgrip.analytic.catalogue import LENGTH, default_finger, element

L = LENGTH
REINFORCED = element("B")
"""Element B: one segment whose ends fall on cell boundaries at 10, 20, 40, 80 and 160 elements."""


def config(
    model="clamped-clamped", y0=0.1, stroke=0.15, phi0_deg=None, element="A", arrangement="symmetric", lower=None
):
    """A gripper with y0 and stroke in units of L; phi0 in degrees (Model 2 only, default 0)."""
    finger = default_finger(REINFORCED if element == "B" else ())
    phi0 = None if model == "clamped-pinned" else math.radians(phi0_deg or 0.0)
    return GripperConfig(
        model=model, y0=y0 * L, stroke=stroke * L, finger=finger, phi0=phi0, arrangement=arrangement, lower=lower
    )


def custom_config():
    """Fig. 5.8's kind of pair: a plain Model 2 upper finger and a reinforced Model 1 lower one."""
    lower = LowerFinger(default_finger(REINFORCED), "clamped-pinned", 0.08 * L)
    return config("clamped-clamped", 0.1, 0.15, 10.0, arrangement="custom", lower=lower)


CABLE_MUJOCO = int(mujoco.__version__.split(".")[0]) < 4
"""This environment's MuJoCo builds the cable fingers (3.17), not the flex ones (>= 4.0)."""
flex_only = pytest.mark.skipif(CABLE_MUJOCO, reason="flex fingers need mujoco >= 4.0")
cable_only = pytest.mark.skipif(
    not CABLE_MUJOCO, reason='cable fingers need mujoco 3.17: pip install ".[test]" "mujoco==3.17.0"'
)
FINGERS = [pytest.param("flex", marks=flex_only), pytest.param("cable", marks=cable_only)]
"""Both finger models as a parameter, each skipped where this MuJoCo cannot build it."""
