"""Strength check: the peak bending stress E t |kappa| / 2 of a strip finger against its yield strength."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .errors import ParameterError, require_positive
from .finger import Finger


class YieldWarning(UserWarning):
    """A finger is bent past the yield strength of its strip."""


@dataclass(frozen=True)
class StrengthCheck:
    """Peak bending stress ``max_stress`` (stress units of E) at arc length ``s_max`` (length) with
    curvature ``kappa_max``; ``yield_strength`` and ``margin`` = yield / max_stress (< 1: yields)."""

    max_stress: float
    s_max: float
    kappa_max: float
    yield_strength: float
    margin: float

    @property
    def exceeded(self) -> bool:
        return self.margin < 1.0

    def to_dict(self) -> dict:
        return {
            "max_stress": self.max_stress,
            "s_max": self.s_max,
            "kappa_max": self.kappa_max,
            "yield_strength": self.yield_strength,
            "margin": self.margin,
            "exceeded": self.exceeded,
        }


def bending_stress(finger: Finger, kappa) -> np.ndarray:
    """Surface bending stress E t |kappa| / 2 of the plain strip (needs finger.youngs_modulus and
    thickness) for curvatures ``kappa`` (1/length)."""
    if finger.youngs_modulus is None or not finger.thickness > 0:
        raise ParameterError("finger", "no youngs_modulus or thickness", "a strip (Finger.from_strip) for stresses")
    return 0.5 * finger.youngs_modulus * finger.thickness * np.abs(np.asarray(kappa, dtype=float))


def strength_check(finger: Finger, s, kappa, yield_strength: float, name: str = "finger") -> StrengthCheck:
    """The peak of ``bending_stress`` over samples (s, kappa) against ``yield_strength``; warns with
    a YieldWarning naming the finger when it is exceeded."""
    y = require_positive("yield_strength", yield_strength)
    sigma = bending_stress(finger, kappa)
    k = int(np.argmax(sigma))
    check = StrengthCheck(
        float(sigma[k]),
        float(np.asarray(s)[k]),
        float(abs(np.asarray(kappa)[k])),
        y,
        y / float(sigma[k]) if sigma[k] > 0 else float("inf"),
    )
    if check.exceeded:
        warnings.warn(
            f"{name}: peak bending stress {check.max_stress:.4g} at s = {check.s_max:.4g} exceeds the "
            f"yield strength {y:.4g} (margin {check.margin:.3f})",
            YieldWarning,
            stacklevel=2,
        )
    return check


def bend_line_strength(bend, yield_strength: float, name: str = "finger") -> StrengthCheck:
    """``strength_check`` of a BendLine (its curvature samples, every segment edge among them)."""
    return strength_check(bend.finger, bend.s, bend.kappa, yield_strength, name)
