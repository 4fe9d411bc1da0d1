"""A grip solved exactly, not discretised: the centred circle of a symmetric gripper (issue 12's
first construction, the reference its general exact grip is checked against).

The gripper: Model 2 (clamped-clamped) with both clamps at angle 0 on the axis (y0 = 0, phi0 = 0),
symmetric arrangement, uniform fingers; the object: a circle of radius R centred on the axis at the
middle of the span. By symmetry about the span's middle and about the axis one half of the upper
finger is solved, in one of two contact kinds:

- ``"points"``: the finger touches the circle at s = b (and L - b), tangent to it; the surface
  offset t/2 lies on the circle there. Two spectral elastica pieces (``solve_finger``): [0, b]
  from the base clamp to the contact point and tangent, [b, L/2] from there to the span's middle
  at angle 0 (symmetry) and a free height. Unknowns b, the contact's polar angle and that height;
  equations: the moment continuous at b (no concentrated moment in a rod), the internal force's
  tangential part continuous (frictionless: the point force is normal), no vertical internal
  force at the middle (symmetry). Solved by Newton (scipy's hybrid method), continued from the
  load condition (preload 0, zero force) to the preload.
- ``"arc"``: the centreline follows the circle of radius R_c = R + t/2 on [a, L - a]. There
  theta' = -1/R_c, so M = -EI / R_c is constant, M' = 0 and the internal force is a tension T along
  the arc; the pressure is p = T / R_c, and the arc's ends carry point forces normal to the
  surface. The free piece [0, a] is clamped to the arc's start point and tangent; the one unknown,
  a, is the root of its end moment against -EI / R_c (Brent's method to 1e-14 L).

A kind's answer is admissible when its pressure and point forces are non-negative and every free
piece clears the object (checked densely); ``contact="auto"`` returns the admissible one (points
first: they are the small preloads' contact, which spreads into an arc as the fingers are pressed
on), and a ConvergenceError names what each kind violated when neither is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .contact import SURFACE_SAMPLES, ContactMeasure, Ellipse, HasContact, Surface, measure_contact
from .errors import ConvergenceError, ParameterError, require_finite
from .finger import Finger, Support
from .frozen import ReadOnlyArrays, freeze_arrays
from .gripper import Arrangement, GripperConfig, Model
from .rod import DEFAULT_TOL, BendLine, solve_finger

ARC_SCAN = 64
"""Arc starts tried between the base and the span's middle to bracket the root of the moment
condition before Brent's method refines it."""
ARC_XTOL_L = 1e-14
"""Brent's tolerance on the arc start, in L."""
GAP_SAMPLES = 2001
"""Points of each free piece checked for a positive gap to the object."""


CONTACT_KINDS = ("auto", "points", "arc")
"""``centred_circle_grip(contact=...)``: the contact kinds it constructs."""
CONTINUATION_STEPS = 8
"""Preload steps from the load condition to the preload asked for (points): each Newton solve
starts from the last."""
NEWTON_XTOL = 1e-13
"""Relative step tolerance of the points' Newton solve."""


@dataclass(frozen=True)
class CentredCircleGrip(HasContact, ReadOnlyArrays):
    """The exact grip of a centred circle (length and force units of the config; per finger unless
    said). kind: "points" (two point contacts per finger) or "arc" (a contact arc with point forces
    at its ends). contact_start: s of the first point contact, or where the arc begins (the contact
    is symmetric about L/2). arc_length: the centreline's length on the arc, L - 2 contact_start
    (0 for points). tension: T along the arc (> 0: tension; 0 for points). pressure: T / R_c, the
    arc's contact force per centreline length. point_force: each point contact's force, or each
    arc end's (normal to the surface, >= 0). normal_force_total: of both fingers. drive_force: x
    force of the drive carriage on both fingers. strain_energy: both fingers. contact: the
    ``ContactMeasure`` of docs/model.md's geometric definition on the exact surfaces
    (``contact_length`` & co. read it: within delta_c, so longer than the arc). pieces: the upper
    finger's elastica pieces of [0, L/2] that are not on the arc (bend lines in their own arc
    length). min_gap: least distance from those pieces' surface to the object (>= 0). center: the
    circle's."""

    config: GripperConfig
    radius: float
    preload: float
    stroke: float
    kind: str
    contact_start: float
    arc_length: float
    tension: float
    pressure: float
    point_force: float
    normal_force_total: float
    drive_force: float
    strain_energy: float
    contact: ContactMeasure
    pieces: tuple[BendLine, ...]
    min_gap: float
    center: np.ndarray

    def __post_init__(self):
        freeze_arrays(self)


def _check_config(config: GripperConfig) -> None:
    """The gripper this construction covers, or a ParameterError naming what differs."""
    if not isinstance(config, GripperConfig):
        raise ParameterError("config", config, "a GripperConfig")
    if config.model is not Model.CLAMPED_CLAMPED or (config.phi0 or 0.0) != 0.0 or config.y0 != 0.0:
        raise ParameterError(
            "config", f"{config.model}, y0 = {config.y0:g}, phi0 = {config.phi0}", "clamped-clamped, y0 = 0, phi0 = 0"
        )
    if config.arrangement is not Arrangement.SYMMETRIC or config.finger.reinforcements or config.branch != 1:
        raise ParameterError("config", "this arrangement or finger", "symmetric, uniform fingers, branch +1")


def _check(config: GripperConfig, radius: float) -> tuple[float, float]:
    _check_config(config)
    radius = require_finite("radius", radius)
    if radius <= 0.0:
        raise ParameterError("radius", radius, "> 0")
    return radius, radius + 0.5 * config.finger.thickness


def largest_centred_radius(config: GripperConfig, tol: float = DEFAULT_TOL) -> float:
    """The radius of the largest circle centred at ((L - d)/2, 0) that the load condition's finger
    surfaces (centreline offset by t/2 towards the axis) leave room for: the least distance from
    that centre to the upper surface (length; minimised on the exact bend line to 1e-14 L)."""
    from .gripper import bend_lines

    _check_config(config)
    upper, _ = bend_lines(config, tol=tol)
    f = config.finger
    center = np.array([0.5 * config.span, 0.0])

    def surface(s) -> np.ndarray:
        st = upper.at(s)
        t = 0.5 * f.thickness
        return np.column_stack([st.x + t * np.sin(st.theta), st.y - t * np.cos(st.theta)])

    def distance(s: float) -> float:
        return float(np.hypot(*(surface(np.array([s]))[0] - center)))

    samples = np.linspace(0.0, f.length, GAP_SAMPLES)
    k = int(np.argmin(np.hypot(*(surface(samples) - center).T)))
    lo, hi = samples[max(k - 1, 0)], samples[min(k + 1, len(samples) - 1)]
    best = minimize_scalar(distance, bounds=(lo, hi), method="bounded", options={"xatol": ARC_XTOL_L * f.length})
    return float(best.fun)


class _Problem:
    """The half finger's geometry at the preload: the circle's centre, R_c, where the contact
    point of polar angle beta (from the top, > 0 on the base's side) lies, and the gaps."""

    def __init__(self, config: GripperConfig, radius: float, preload: float, tol: float):
        self.config, self.radius, self.preload, self.tol = config, radius, preload, tol
        f = config.finger
        self.L, self.EI, self.t = f.length, f.EI, f.thickness
        self.rc = radius + 0.5 * self.t
        self.stroke = config.stroke + preload
        self.center = np.array([0.5 * (self.L - self.stroke), 0.0])

    def on_circle(self, beta: float) -> Support:
        """The centreline point and tangent over the circle at polar angle ``beta``, clamped."""
        return Support(self.center[0] - self.rc * math.sin(beta), self.rc * math.cos(beta), beta)

    def piece(self, length: float, start: Support, end: Support, branch: int) -> BendLine:
        return solve_finger(Finger(length, self.EI, thickness=self.t), start, end, branch, tol=self.tol)

    def gap(self, bend: BendLine) -> float:
        """Least distance from the piece's surface (offset t/2 towards the axis) to the circle."""
        st = bend.at(np.linspace(0.0, bend.finger.length, GAP_SAMPLES))
        x = st.x + 0.5 * self.t * np.sin(st.theta)
        y = st.y - 0.5 * self.t * np.cos(st.theta)
        return float(np.min(np.hypot(x - self.center[0], y)) - self.radius)

    def result(self, kind, start, arc, tension, point, drive_x, energy, pieces, gap, violated) -> CentredCircleGrip:
        if violated:
            raise ConvergenceError(
                f"{kind} contact from s = {start:.6g} is not admissible: " + "; ".join(violated), 0.0
            )
        pressure = tension / self.rc if arc > 0 else 0.0
        per_finger = pressure * arc + 2.0 * point
        return CentredCircleGrip(
            config=self.config,
            radius=self.radius,
            preload=self.preload,
            stroke=self.stroke,
            kind=kind,
            contact_start=start,
            arc_length=arc,
            tension=tension,
            pressure=pressure,
            point_force=point,
            normal_force_total=2.0 * per_finger,
            # the x component of the internal force is the same at s and L - s (mirror symmetry), so
            # the drive's x force on each finger is the first piece's
            drive_force=2.0 * drive_x,
            strain_energy=2.0 * energy,
            contact=measure_contact(
                Ellipse((float(self.center[0]), 0.0), (self.radius, self.radius)),
                *_surfaces(self, pieces, start, arc),
                length_scale=self.L,
            ),
            pieces=tuple(pieces),
            min_gap=max(gap, 0.0),
            center=self.center,
        )

    def admissible(self, point: float, gap: float, pressure: float | None = None) -> list[str]:
        """What makes the answer inadmissible, in words (empty: nothing)."""
        out = []
        if pressure is not None and pressure < 0.0:
            out.append(f"tensile contact pressure {pressure:.3g}")
        if point < 0.0:
            out.append(f"a pulling point force {point:.3g}")
        if gap < -ARC_XTOL_L * self.L - self.tol * self.L:
            out.append(f"a free piece penetrating the object by {-gap:.3g}")
        return out


def _arc_grip(pb: _Problem) -> CentredCircleGrip:
    L, EI, rc = pb.L, pb.EI, pb.rc

    def free(a: float) -> BendLine:
        """The free piece [0, a], clamped at the base and at the arc's start point and tangent: it
        leaves the base level and rises to the arc below its own chord (branch -1)."""
        return pb.piece(a, Support(0.0, 0.0, 0.0), pb.on_circle((0.5 * L - a) / rc), -1)

    def moment_mismatch(a: float) -> float:
        return (free(a).drive_moment + EI / rc) * L / EI

    previous = None
    bracket = None
    for a in np.linspace(0.5 * L, 0.0, ARC_SCAN + 1)[1:-1]:  # from the top (no arc) towards the base
        try:
            value = moment_mismatch(float(a))
        except (ParameterError, ConvergenceError):  # no such piece (its ends farther apart than a)
            continue
        if previous is not None and (value > 0) != (previous[1] > 0):
            bracket = (float(a), previous[0])
            break
        previous = (float(a), value)
    if bracket is None:
        raise ConvergenceError("arc contact: the free elastica's end moment never meets -EI / R_c", float("nan"))
    a = float(brentq(moment_mismatch, *bracket, xtol=ARC_XTOL_L * L, rtol=4 * np.finfo(float).eps))
    bend = free(a)
    alpha = (0.5 * L - a) / rc
    Q = bend.drive_force  # what the arc part exerts on the free piece at s = a
    tension = float(Q @ np.array([math.cos(alpha), math.sin(alpha)]))
    point = float(Q @ np.array([-math.sin(alpha), math.cos(alpha)]))
    arc = L - 2.0 * a
    gap = pb.gap(bend)
    energy = 2.0 * bend.strain_energy + 0.5 * EI / rc**2 * arc
    violated = pb.admissible(point, gap, tension / rc)
    return pb.result("arc", a, arc, tension, point, float(Q[0]), energy, [bend], gap, violated)


def _points_residual(pb: _Problem, u) -> tuple[np.ndarray, tuple[BendLine, BendLine]]:
    b, beta, top = u
    at = pb.on_circle(beta)
    first = pb.piece(b, Support(0.0, 0.0, 0.0), at, -1)
    second = pb.piece(0.5 * pb.L - b, at, Support(pb.center[0], top, 0.0), +1)
    tangent = np.array([math.cos(beta), math.sin(beta)])
    scale = pb.EI / pb.L**2
    r = np.array(
        [
            (first.drive_moment - float(second.at(0.0).M)) / (scale * pb.L),
            float((first.drive_force - second.drive_force) @ tangent) / scale,
            float(second.drive_force[1]) / scale,
        ]
    )
    return r, (first, second)


def _points_grip(pb: _Problem) -> CentredCircleGrip:
    from scipy.optimize import root

    from .gripper import bend_lines

    upper, _ = bend_lines(pb.config, tol=pb.tol)  # the load condition: preload 0, zero force
    s = np.linspace(0.0, 0.5 * pb.L, GAP_SAMPLES)
    st = upper.at(s)
    c0 = 0.5 * pb.config.span
    k = int(np.argmin(np.hypot(st.x + 0.5 * pb.t * np.sin(st.theta) - c0, st.y - 0.5 * pb.t * np.cos(st.theta))))
    u = np.array([s[k], float(st.theta[k]), float(upper.at(0.5 * pb.L).y)])
    for preload in np.linspace(0.0, pb.preload, CONTINUATION_STEPS + 1)[1:]:
        step = _Problem(pb.config, pb.radius, float(preload), pb.tol)
        try:
            sol = root(lambda v: _points_residual(step, v)[0], u, method="hybr", options={"xtol": NEWTON_XTOL})
        except (ParameterError, ConvergenceError) as err:
            raise ConvergenceError(
                f"points contact: the pieces could not be solved at preload {preload:.6g} ({err})", float("nan")
            ) from None
        if not sol.success or np.max(np.abs(sol.fun)) > 1e-8:
            raise ConvergenceError(
                f"points contact: Newton stopped at preload {preload:.6g} ({sol.message})",
                float(np.max(np.abs(sol.fun))),
            )
        u = sol.x
    _, (first, second) = _points_residual(pb, u)
    b, beta = float(u[0]), float(u[1])
    point = float((first.drive_force - second.drive_force) @ np.array([-math.sin(beta), math.cos(beta)]))
    gap = min(pb.gap(first), pb.gap(second))
    energy = first.strain_energy + second.strain_energy
    violated = pb.admissible(point, gap)
    return pb.result(
        "points", b, 0.0, 0.0, point, float(first.drive_force[0]), 2.0 * energy, [first, second], gap, violated
    )


def centred_circle_grip(
    config: GripperConfig, radius: float, preload: float, tol: float = DEFAULT_TOL, contact: str = "auto"
) -> CentredCircleGrip:
    """The exact grip of the circle of ``radius`` centred at ((L - d)/2, 0) by ``config`` driven to
    the stroke d + ``preload`` (a return stroke is negative); ``contact``: "points", "arc" or
    "auto" (the admissible one): see the module's docstring."""
    radius, rc = _check(config, radius)
    preload = require_finite("preload", preload)
    if contact not in CONTACT_KINDS:
        raise ParameterError("contact", contact, f"one of {CONTACT_KINDS}")
    f = config.finger
    L = f.length
    stroke = config.stroke + preload
    if not 0.0 < stroke < L:
        raise ParameterError("preload", preload, f"a stroke d + preload in (0, {L:g})")
    span = L - stroke
    if rc >= 0.5 * L or rc >= 0.5 * span:
        raise ParameterError("radius", radius, f"< {0.5 * min(L, span) - 0.5 * f.thickness:g} (the span's half)")
    pb = _Problem(config, radius, preload, tol)
    kinds = ("points", "arc") if contact == "auto" else (contact,)
    failures = []
    for kind in kinds:
        try:
            return _points_grip(pb) if kind == "points" else _arc_grip(pb)
        except ConvergenceError as err:
            failures.append(err.message)
    raise ConvergenceError(
        f"no admissible grip of the circle (R = {radius:g}, preload {preload:g}): " + "; ".join(failures), float("nan")
    )


def _surfaces(pb: _Problem, pieces, start: float, arc: float) -> tuple[Surface, Surface]:
    """Both fingers' contact surfaces sampled from the exact centreline: the pieces of [0, L/2] (and
    the arc), mirrored about the span's middle, offset by t/2 towards the axis; the lower finger
    the upper one's mirror image about the axis."""
    L, rc, center = pb.L, pb.rc, pb.center
    s = np.linspace(0.0, L, SURFACE_SAMPLES)
    half = np.minimum(s, L - s)  # the mirror image's arc length on the first half
    x, y, theta = np.empty_like(s), np.empty_like(s), np.empty_like(s)
    offset = 0.0
    covered = np.zeros(len(s), dtype=bool)
    for bend in pieces:
        length = bend.finger.length
        on = (half >= offset) & (half <= offset + length) & ~covered
        st = bend.at(half[on] - offset)
        x[on], y[on], theta[on] = st.x, st.y, st.theta
        covered |= on
        offset += length
    on_arc = ~covered
    alpha = (0.5 * L - half[on_arc]) / rc
    x[on_arc], y[on_arc], theta[on_arc] = center[0] - rc * np.sin(alpha), rc * np.cos(alpha), alpha
    right = s > 0.5 * L
    x[right], theta[right] = 2.0 * center[0] - x[right], -theta[right]
    points = np.column_stack([x + 0.5 * pb.t * np.sin(theta), y - 0.5 * pb.t * np.cos(theta)])
    length = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    upper = Surface(points, s, length, "upper")
    lower = Surface(points * np.array([1.0, -1.0]), s, length, "lower")
    return upper, lower
