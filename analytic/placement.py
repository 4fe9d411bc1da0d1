"""Where an object can be put between the unloaded fingers before a grip (docs/model.md's sequence:
the object is placed where it is clear of both fingers, then the drive closes them on it)."""

from __future__ import annotations

import numpy as np

from .contact import Ellipse, Polygon, finger_surfaces, inside_polygon, measure_contact, zone_polygon
from .errors import ConvergenceError, ParameterError
from .gripper import GripperConfig, bend_lines, smallest_stroke

CLEAR_SEARCH_STEP_L = 0.0025
"""Step of the clear-stroke search, in L: strokes d +- k 0.0025 L are tried nearest first."""
CLEAR_SEARCH_STEPS = 80
"""Steps each way: the search reaches 0.2 L from the grip's stroke."""
CLEAR_STROKE_MAX_L = 0.9
"""The search stays below this stroke (in L): past it the fingers fold onto themselves."""
CLEAR_STROKE_MIN_MARGIN_L = 1e-3
"""And above the smallest stroke by this much (in L): at it the fingers are straight."""


def clear_stroke(config: GripperConfig, shape: Ellipse | Polygon, margin: float) -> float | None:
    """A stroke within 0.2 L of ``config.stroke`` at which ``shape`` lies inside the gripping zone
    and both finger surfaces clear it by at least ``margin`` (length), the nearest found; None when
    there is none (an ideal object that touches a finger in two places is pinched at every other
    stroke)."""
    L = config.finger.length
    d_min = smallest_stroke(config)
    step = CLEAR_SEARCH_STEP_L * L
    outline = shape.outline_local() + shape.centroid
    for k in range(1, CLEAR_SEARCH_STEPS + 1):
        for sign in (+1, -1):
            d = config.stroke + sign * k * step
            if not d_min + CLEAR_STROKE_MIN_MARGIN_L * L < d < CLEAR_STROKE_MAX_L * L:
                continue
            try:
                upper, lower = bend_lines(config.with_stroke(d))
                su, sl = finger_surfaces(upper, lower)
            except (ConvergenceError, ParameterError):
                continue
            cm = measure_contact(shape, su, sl, delta_c=margin, length_scale=L)
            if cm.min_clearance < margin:
                continue
            if np.all(inside_polygon(outline, zone_polygon(su, sl))):
                return d
    return None


def placement_overlap(config: GripperConfig, shape: Ellipse | Polygon, stroke: float) -> tuple[float, str, bool]:
    """How ``shape`` at its pose meets the unloaded fingers of ``config`` at ``stroke`` (length):
    (deepest overlap (length, 0 when clear), the finger it overlaps, whether its centre lies
    inside the gripping zone)."""
    upper, lower = bend_lines(config.with_stroke(stroke))
    su, sl = finger_surfaces(upper, lower)
    cm = measure_contact(shape, su, sl, length_scale=config.finger.length)
    k = int(np.argmin([c.min() for c in cm.clearances]))
    inside = bool(inside_polygon(shape.centroid[None, :], zone_polygon(su, sl))[0])
    return max(-cm.min_clearance, 0.0), ("upper", "lower")[k], inside
