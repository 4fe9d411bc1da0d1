"""The named things of leafgrip, defined once: strip materials, the thesis's finger elements A-D,
and the embedded default gripper. Studies, the command line, the simulation, tests and docs all
take them from here.

Units: SI (m, Pa, kg/m^3); element segments in fractions of the finger length L.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import ParameterError
from .finger import Finger, Reinforcement
from .gripper import GripperConfig, Model


@dataclass(frozen=True)
class Strip:
    """A strip material and section: width, thickness, length (m), youngs_modulus (Pa), density
    (kg/m^3), yield_strength (Pa)."""

    name: str
    width: float
    thickness: float
    length: float
    youngs_modulus: float
    density: float
    yield_strength: float

    def finger(self, reinforcements=()) -> Finger:
        """A finger cut from this strip with the given reinforced segments."""
        return Finger.from_strip(
            self.length, self.width, self.thickness, self.youngs_modulus, tuple(reinforcements), density=self.density
        )


STRIPS = {
    "steel": Strip(
        "steel", width=0.010, thickness=0.3e-3, length=0.100, youngs_modulus=200e9, density=7850.0, yield_strength=1.6e9
    ),
    "polyester": Strip(
        "polyester",
        width=0.010,
        thickness=1.0e-3,
        length=0.100,
        youngs_modulus=4.0e9,
        density=1390.0,
        yield_strength=80e6,
    ),
}
"""Spring steel 100 x 10 x 0.3 mm (the default), and a 1 mm polyester strip."""

ELEMENTS = {
    "A": (),
    "B": ((0.3, 0.6, 10.0),),
    "C": ((0.2, 0.4, 50.0), (0.6, 0.8, 50.0)),
    "D": ((0.1, 0.3, 50.0), (0.4, 0.6, 50.0), (0.7, 0.9, 50.0)),
}
"""The thesis's finger elements (figs 2.8-2.11) with leafgrip's default segments (start, end,
stiffness factor): A plain; B one segment, [0.3, 0.6] L x10, whose ends fall on cell boundaries at
10, 20, 40, 80 and 160 elements; C two and D three x50 segments."""

DEFAULT_PHI0_DEG = 23.0
"""The thesis's Model 2 base clamp angle, degrees."""
DEFAULT_Y0_L = 0.1
"""The thesis's base offset, fraction of L."""
DEFAULT_STROKE_L = 0.15
"""The thesis's stroke, fraction of L."""
DEFAULT_STRIP = STRIPS["steel"]
LENGTH = DEFAULT_STRIP.length
"""m"""
WIDTH = DEFAULT_STRIP.width
"""m"""
THICKNESS = DEFAULT_STRIP.thickness
"""m"""
YOUNGS_MODULUS = DEFAULT_STRIP.youngs_modulus
"""Pa, spring steel"""
DENSITY = DEFAULT_STRIP.density
"""kg/m^3, spring steel"""
YIELD_STRENGTH = DEFAULT_STRIP.yield_strength
"""Pa, hardened spring steel (about 1.4-1.8 GPa)"""


def element(name: str) -> tuple[Reinforcement, ...]:
    """The reinforced segments of element ``name`` (A-D)."""
    if not isinstance(name, str) or name not in ELEMENTS:
        raise ParameterError("element", name, f"one of {sorted(ELEMENTS)}")
    return tuple(Reinforcement(*r) for r in ELEMENTS[name])


def default_finger(reinforcements=()) -> Finger:
    """The default steel strip as a finger, with the given reinforced segments."""
    return DEFAULT_STRIP.finger(reinforcements)


def default_gripper(reinforcements=()) -> GripperConfig:
    """The embedded default gripper (SI): Model 2, y0 = 0.1 L, phi0 = 23 deg, d = 0.15 L, symmetric,
    on the default steel strip."""
    L = DEFAULT_STRIP.length
    return GripperConfig(
        model=Model.CLAMPED_CLAMPED,
        y0=DEFAULT_Y0_L * L,
        stroke=DEFAULT_STROKE_L * L,
        finger=default_finger(reinforcements),
        phi0=math.radians(DEFAULT_PHI0_DEG),
    )
