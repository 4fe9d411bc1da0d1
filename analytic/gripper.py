"""The two-finger gripper of docs/model.md: supports from the model and stroke, arrangements of the fingers.

Frame: gripper axis along x. Upper finger: base at ``(0, +y0)``, drive at ``(L - d, 0)`` clamped
parallel to the axis; ``d`` is the stroke. Model 1 "clamped-pinned": pinned base. Model 2
"clamped-clamped": base clamped at ``theta(0) = +phi0`` (radians, positive away from the axis).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ParameterError, require_finite
from .finger import Finger, Support
from .frozen import TextEnum
from .rod import DEFAULT_TOL, BendLine, solve_finger


class Model(TextEnum):
    """How a finger is held (docs/model.md): clamped at the base and pinned at the drive (Model 1),
    or clamped at both (Model 2, base clamp angle phi0)."""

    CLAMPED_PINNED = "clamped-pinned"
    CLAMPED_CLAMPED = "clamped-clamped"


class Arrangement(TextEnum):
    """How the lower finger is placed: the upper finger's mirror image, the upper finger rotated
    180 degrees about the span's centre, or described on its own (``LowerFinger``)."""

    SYMMETRIC = "symmetric"
    TRANSPOSED = "transposed"
    CUSTOM = "custom"


MODELS = tuple(m.value for m in Model)
ARRANGEMENTS = tuple(a.value for a in Arrangement)
BASE_SIDES = ("left", "right")


def _member(enum, value, name):
    """``value`` as a member of ``enum``, or a ParameterError naming ``name`` and the members."""
    try:
        return enum(value)
    except (ValueError, TypeError):
        raise ParameterError(name, value, f"one of {tuple(m.value for m in enum)}") from None


def _check_model(model, phi0, name_model, name_phi0):
    model = _member(Model, model, name_model)
    if model is Model.CLAMPED_PINNED:
        if phi0 is not None:
            raise ParameterError(name_phi0, phi0, "None for the clamped-pinned model (the base angle is free)")
        return model, None
    phi0 = 0.0 if phi0 is None else require_finite(name_phi0, phi0)
    if not abs(phi0) < np.pi / 2:
        raise ParameterError(name_phi0, phi0, "in (-pi/2, pi/2) rad")
    return model, phi0


def _check_y0(y0, name):
    y0 = require_finite(name, y0)
    if y0 < 0.0:
        raise ParameterError(name, y0, ">= 0 (the base sits on its own side of the axis)")
    return y0


def _least_stroke(finger: Finger, y0: float, span_length: float) -> float:
    """The stroke at which a finger's supports are L apart: span_length - sqrt(L^2 - y0^2) (length)."""
    r = y0 / finger.length
    return span_length - finger.length * float(np.sqrt(max((1.0 - r) * (1.0 + r), 0.0)))


def _check_span(finger: Finger, y0: float, stroke: float, span_length: float, name_y0: str):
    """Supports closer than the finger length: sqrt((L - d)^2 + y0^2) < L."""
    if not y0 < finger.length:
        raise ParameterError(name_y0, y0, f"< finger length {finger.length:g} (the supports must be closer than L)")
    dist = float(np.hypot(span_length - stroke, y0))
    if not dist < finger.length:
        d_min = _least_stroke(finger, y0, span_length)
        raise ParameterError(
            "stroke",
            stroke,
            f"> {d_min:.6g} so that the supports are closer than the finger length "
            f"{finger.length:g} (distance {dist:.6g} with {name_y0} = {y0:g})",
        )


@dataclass(frozen=True)
class LowerFinger:
    """The lower finger of a ``custom`` arrangement, described like an upper finger and then placed.

    finger, model, y0 (length), phi0 (rad, positive away from the axis), branch (+1: away from the
    axis). base_side "left": base at ``(0, -y0)``, drive at ``(L - d, 0)`` (mirror placement); "right":
    base at ``(L - d, -y0)``, drive at ``(0, 0)`` (transposed placement). L is the upper finger's length.
    """

    finger: Finger
    model: Model
    y0: float
    phi0: float | None = None
    branch: int = 1
    base_side: str = "left"

    def __post_init__(self):
        if not isinstance(self.finger, Finger):
            raise ParameterError("lower.finger", self.finger, "a Finger")
        model, phi0 = _check_model(self.model, self.phi0, "lower.model", "lower.phi0")
        object.__setattr__(self, "model", model)
        object.__setattr__(self, "phi0", phi0)
        object.__setattr__(self, "y0", _check_y0(self.y0, "lower.y0"))
        if self.branch not in (1, -1):
            raise ParameterError("lower.branch", self.branch, "+1 or -1")
        if self.base_side not in BASE_SIDES:
            raise ParameterError("lower.base_side", self.base_side, f"one of {BASE_SIDES}")


@dataclass(frozen=True)
class GripperConfig:
    """A two-finger gripper in the load condition (docs/model.md).

    model: ``Model`` (or its text) "clamped-pinned" (Model 1) or "clamped-clamped" (Model 2).
    y0: base offset from the axis (length, >= 0). stroke: d, shortening of the span, drive at
    x = L - d (length). finger: the upper finger (and the lower one unless
    ``arrangement="custom"``). phi0: base clamp angle of Model 2 (rad; None means 0); must be None
    for Model 1. arrangement: ``Arrangement`` (or its text) "symmetric" (lower = mirror image),
    "transposed" (lower = upper rotated 180 degrees about ((L - d)/2, 0)) or "custom" (``lower``
    gives the lower finger). branch: +1 the upper finger bows away from the axis, -1 towards it.
    """

    model: Model
    y0: float
    stroke: float
    finger: Finger
    phi0: float | None = None
    arrangement: Arrangement = Arrangement.SYMMETRIC
    branch: int = 1
    lower: LowerFinger | None = None

    def __post_init__(self):
        if not isinstance(self.finger, Finger):
            raise ParameterError("finger", self.finger, "a Finger")
        model, phi0 = _check_model(self.model, self.phi0, "model", "phi0")
        object.__setattr__(self, "model", model)
        object.__setattr__(self, "phi0", phi0)
        object.__setattr__(self, "y0", _check_y0(self.y0, "y0"))
        stroke = require_finite("stroke", self.stroke)
        L = self.finger.length
        if stroke <= 0.0:
            raise ParameterError("stroke", self.stroke, "> 0")
        if stroke >= L:
            raise ParameterError("stroke", self.stroke, f"< finger length {L:g}")
        object.__setattr__(self, "stroke", stroke)
        if self.branch not in (1, -1):
            raise ParameterError("branch", self.branch, "+1 or -1")
        object.__setattr__(self, "arrangement", _member(Arrangement, self.arrangement, "arrangement"))
        if self.arrangement is Arrangement.CUSTOM:
            if not isinstance(self.lower, LowerFinger):
                raise ParameterError("lower", self.lower, "a LowerFinger for the custom arrangement")
        elif self.lower is not None:
            raise ParameterError("lower", self.lower, f"None for the {self.arrangement} arrangement")
        _check_span(self.finger, self.y0, stroke, L, "y0")
        if self.lower is not None:
            _check_span(self.lower.finger, self.lower.y0, stroke, L, "lower.y0")

    @property
    def span(self) -> float:
        """x of the drive support of the upper finger, L - d (length)."""
        return self.finger.length - self.stroke

    @property
    def span_center(self) -> np.ndarray:
        """Centre of the span ((L - d)/2, 0): the centre of the transposed arrangement's half turn."""
        return np.array([0.5 * self.span, 0.0])

    def with_stroke(self, stroke) -> "GripperConfig":
        """The same gripper at another stroke."""
        from dataclasses import replace

        return replace(self, stroke=stroke)


def smallest_stroke(config: "GripperConfig") -> float:
    """The least stroke at which both fingers fit between their supports (length): below it a
    finger's supports are farther apart than its length."""
    L = config.finger.length
    d = _least_stroke(config.finger, config.y0, L)
    if config.lower is not None:
        d = max(d, _least_stroke(config.lower.finger, config.lower.y0, L))
    return d


def upper_supports(model: str, y0: float, phi0: float | None, span: float) -> tuple[Support, Support]:
    """Base and drive supports of a finger placed as the upper finger of docs/model.md."""
    base = Support(0.0, y0, None if model == Model.CLAMPED_PINNED else phi0)
    return base, Support(span, 0.0, 0.0)


def _solve_upper_style(finger, model, y0, phi0, span, branch, guess, tol) -> BendLine:
    base, drive = upper_supports(model, y0, phi0, span)
    return solve_finger(finger, base, drive, branch=branch, guess=guess, tol=tol)


def bend_lines(
    config: GripperConfig, tol: float = DEFAULT_TOL, guess: tuple[BendLine, BendLine] | None = None
) -> tuple[BendLine, BendLine]:
    """Load-condition bend lines ``(upper, lower)`` of both fingers (docs/model.md arrangements).

    ``guess``: the bend lines of the same gripper at a nearby stroke, to warm-start the solver.
    """
    if not isinstance(config, GripperConfig):
        raise ParameterError("config", config, "a GripperConfig")
    g_upper = g_lower = None
    if guess is not None:
        g_upper = guess[0]
        if config.lower is not None:
            g_lower = _unplace(guess[1], config.lower.base_side)
    upper = _solve_upper_style(
        config.finger, config.model, config.y0, config.phi0, config.span, config.branch, g_upper, tol
    )
    if config.arrangement is Arrangement.SYMMETRIC:
        lower = upper.mirrored()
    elif config.arrangement is Arrangement.TRANSPOSED:
        lower = upper.rotated_half_turn(config.span_center)
    else:
        lw = config.lower
        assert lw is not None  # GripperConfig requires it for the custom arrangement
        source = _solve_upper_style(lw.finger, lw.model, lw.y0, lw.phi0, config.span, lw.branch, g_lower, tol)
        lower = source.mirrored() if lw.base_side == "left" else source.rotated_half_turn(config.span_center)
    return upper, lower


def _unplace(lower: BendLine, base_side: str) -> BendLine:
    """The upper-style finger whose placement gave ``lower`` (both placements are involutions)."""
    if base_side == "left":
        return lower.mirrored()
    return lower.rotated_half_turn((0.5 * lower.base.x, 0.0))


def stroke_sweep(config: GripperConfig, strokes, tol: float = DEFAULT_TOL) -> list[tuple[BendLine, BendLine]]:
    """Bend lines along a sequence of strokes, each solve warm-started from the previous one."""
    strokes = np.asarray(strokes, dtype=float)
    if strokes.ndim != 1 or strokes.size == 0:
        raise ParameterError("strokes", strokes, "a non-empty 1-D sequence")
    out = []
    guess = None
    for d in strokes:
        pair = bend_lines(config.with_stroke(float(d)), tol=tol, guess=guess)
        out.append(pair)
        guess = pair
    return out


def contact_surface(bend: BendLine, other: BendLine, s=None) -> np.ndarray:
    """The finger's contact surface facing ``other``: its centreline offset by t/2 along the normal
    that points towards the other finger, as an (N, 2) array at arc lengths ``s`` (default: the
    BendLine's samples) (length)."""
    if s is None:
        pts, theta = bend.points, bend.theta
    else:
        st = bend.at(s)
        pts, theta = np.column_stack([st.x, st.y]), st.theta
    normal = np.column_stack([-np.sin(theta), np.cos(theta)])
    towards = np.mean(np.sum(normal * (other.points.mean(axis=0) - pts), axis=1))
    sign = 1.0 if towards >= 0.0 else -1.0
    return pts + sign * 0.5 * bend.finger.thickness * normal


def finger_crossings(upper: BendLine, lower: BendLine) -> list[tuple[float, float]]:
    """Points (length) where the two centrelines cross each other away from the supports they may
    share (y0 = 0 puts both bases on the axis, the drive holds both ends): fingers that cross
    enclose no gripping zone (a branch -1 finger that bows across the axis, say)."""
    from .contact import _crossings

    ends = np.array([upper.points[0], upper.points[-1], lower.points[0], lower.points[-1]])
    near = 1e-6 * max(upper.length, lower.length)
    out = []
    for _, _, point in _crossings(upper.points, lower.points):
        if np.min(np.hypot(*(ends - point).T)) > near:
            out.append((float(point[0]), float(point[1])))
    return out


def check_fingers_apart(upper: BendLine, lower: BendLine) -> None:
    """ParameterError when the fingers cross each other (``finger_crossings``): every gripping-zone
    answer would be wrong, not just inexact."""
    crossings = finger_crossings(upper, lower)
    if crossings:
        x, y = crossings[0]
        raise ParameterError(
            "upper/lower",
            f"fingers crossing at ({x:.6g}, {y:.6g})",
            "fingers that do not cross each other: they enclose no gripping zone",
            "branch -1 bows a finger towards the axis; raise y0 or use branch +1",
        )
    if np.mean(upper.y) <= np.mean(lower.y):
        raise ParameterError(
            "upper/lower",
            "the upper finger below the lower one",
            "the upper finger first, the lower one second (swapped arguments?)",
        )


def gripping_zone(upper: BendLine, lower: BendLine) -> np.ndarray:
    """Closed polygon (N, 2) of the region between the two contact surfaces (docs/model.md gripping zone),
    from the upper surface's base end along it, back along the lower surface. ParameterError when
    the fingers cross or are given swapped (``check_fingers_apart``)."""
    check_fingers_apart(upper, lower)
    return close_zone(contact_surface(upper, lower), contact_surface(lower, upper))


def close_zone(top: np.ndarray, bottom: np.ndarray) -> np.ndarray:
    """Closed polygon from the upper surface points along them, then back along the lower surface
    (reversed if needed so that it starts near the upper surface's end), first vertex repeated."""
    if np.hypot(*(bottom[0] - top[-1])) > np.hypot(*(bottom[-1] - top[-1])):
        bottom = bottom[::-1]
    return np.vstack([top, bottom, top[:1]])
