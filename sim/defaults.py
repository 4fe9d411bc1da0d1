"""The embedded default gripper of the simulation (SI): the thesis's Model 2 geometry (y0 = 0.1 L,
phi0 = 23 deg, d = 0.15 L) on a 100 x 10 x 0.3 mm spring-steel strip."""

from __future__ import annotations

import math

from analytic.finger import Finger, Reinforcement
from analytic.gripper import GripperConfig

LENGTH = 0.100
"""m"""
WIDTH = 0.010
"""m"""
THICKNESS = 0.3e-3
"""m"""
YOUNGS_MODULUS = 200e9
"""Pa, spring steel"""
DENSITY = 7850.0
"""kg/m^3, spring steel"""
YIELD_STRENGTH = 1.6e9
"""Pa, hardened spring steel (about 1.4-1.8 GPa)"""


def default_finger(reinforcements: tuple[Reinforcement, ...] = ()) -> Finger:
    """The default strip as a Finger with its density."""
    return Finger.from_strip(LENGTH, WIDTH, THICKNESS, YOUNGS_MODULUS, reinforcements, density=DENSITY)


def default_gripper() -> GripperConfig:
    """Model 2 (clamped-clamped), y0 = 10 mm, phi0 = 23 deg, stroke 15 mm, symmetric."""
    return GripperConfig(model="clamped-clamped", y0=0.1 * LENGTH, stroke=0.15 * LENGTH, finger=default_finger(),
                         phi0=math.radians(23.0))
