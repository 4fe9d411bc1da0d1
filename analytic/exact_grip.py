"""A grip solved exactly, not discretised: the centred circle of a symmetric gripper (issue 12's
first construction, the reference its general exact grip is checked against).

The gripper: Model 2 (clamped-clamped) with both clamps at angle 0 on the axis (y0 = 0, phi0 = 0),
symmetric arrangement, uniform fingers; the object: a circle of radius R centred on the axis at the
middle of the span. By symmetry about the span's middle and about the axis one half of the upper
finger is solved: a free elastica from the base clamp to the start of the contact arc, s = a, and
on [a, L/2] the centreline on the circle of radius R_c = R + t/2 (the surface offset t/2 touches
the object). On the arc theta' = -1/R_c, so M = -EI / R_c is constant, M' = 0 and the internal
force is tangent with a constant magnitude T; the contact pressure is p = T / R_c. At s = a the
centreline, its tangent and its moment are continuous (no concentrated moment in a rod), and the
free piece's constant force Q jumps by a point force normal to the surface.

The free piece is the spectral rod solution (``solve_finger``, accuracy ``tol``) between the base
clamp and a clamp at the arc's start point and tangent; the one unknown, a, is the root of
M_free(a) + EI / R_c (Brent's method to 1e-14 L). The answer is admissible when the pressure and
the point forces are non-negative and the free pieces clear the object; otherwise ConvergenceError
says which condition fails.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .contact import SURFACE_SAMPLES, ContactMeasure, Ellipse, HasContact, Surface, measure_contact
from .errors import ConvergenceError, ParameterError, require_finite
from .finger import Finger, Support
from .frozen import freeze_arrays
from .gripper import Arrangement, GripperConfig, Model
from .rod import DEFAULT_TOL, BendLine, solve_finger

ARC_SCAN = 64
"""Arc starts tried between the base and the span's middle to bracket the root of the moment
condition before Brent's method refines it."""
ARC_XTOL_L = 1e-14
"""Brent's tolerance on the arc start, in L."""
GAP_SAMPLES = 2001
"""Points of each free piece checked for a positive gap to the object."""


@dataclass(frozen=True)
class CentredCircleGrip(HasContact):
    """The exact grip of a centred circle (length and force units of the config; per finger unless
    said). arc_start: s where the contact arc begins (it ends at L - arc_start). arc_length: the
    centreline's length in contact, L - 2 arc_start. tension: T, the internal force along the arc
    (> 0: tension). pressure: T / R_c, the contact force per centreline length. point_force: the
    force at each end of the arc (normal to the surface, >= 0). normal_force_total: of both
    fingers, 2 (pressure arc_length + 2 point_force). drive_force: x force of the drive carriage on
    both fingers. strain_energy: both fingers. contact: the ``ContactMeasure`` of docs/model.md's
    geometric definition on the exact surfaces (``contact_length`` & co. read it; within delta_c, so
    longer than the arc). free_piece: the upper finger's bend line on [0, arc_start]. min_gap:
    least distance from the free pieces' surface to the object (>= 0). center: the circle's."""

    config: GripperConfig
    radius: float
    preload: float
    stroke: float
    arc_start: float
    arc_length: float
    tension: float
    pressure: float
    point_force: float
    normal_force_total: float
    drive_force: float
    strain_energy: float
    contact: ContactMeasure
    free_piece: BendLine
    min_gap: float
    center: np.ndarray

    def __post_init__(self):
        freeze_arrays(self)


def _check(config: GripperConfig, radius: float) -> tuple[float, float]:
    if not isinstance(config, GripperConfig):
        raise ParameterError("config", config, "a GripperConfig")
    if config.model is not Model.CLAMPED_CLAMPED or (config.phi0 or 0.0) != 0.0 or config.y0 != 0.0:
        raise ParameterError(
            "config", f"{config.model}, y0 = {config.y0:g}, phi0 = {config.phi0}", "clamped-clamped, y0 = 0, phi0 = 0"
        )
    if config.arrangement is not Arrangement.SYMMETRIC or config.finger.reinforcements or config.branch != 1:
        raise ParameterError("config", "this arrangement or finger", "symmetric, uniform fingers, branch +1")
    radius = require_finite("radius", radius)
    if radius <= 0.0:
        raise ParameterError("radius", radius, "> 0")
    return radius, radius + 0.5 * config.finger.thickness


def largest_centred_radius(config: GripperConfig, tol: float = DEFAULT_TOL) -> float:
    """The radius of the largest circle centred at ((L - d)/2, 0) that the load condition's finger
    surfaces (centreline offset by t/2 towards the axis) leave room for: the least distance from
    that centre to the upper surface (length; minimised on the exact bend line to 1e-14 L)."""
    from .gripper import bend_lines

    _check(config, 1.0)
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


def centred_circle_grip(
    config: GripperConfig, radius: float, preload: float, tol: float = DEFAULT_TOL
) -> CentredCircleGrip:
    """The exact grip of the circle of ``radius`` centred at ((L - d)/2, 0) by ``config`` driven to
    the stroke d + ``preload`` (a return stroke is negative): see the module's docstring."""
    radius, rc = _check(config, radius)
    preload = require_finite("preload", preload)
    f = config.finger
    L, EI = f.length, f.EI
    stroke = config.stroke + preload
    if not 0.0 < stroke < L:
        raise ParameterError("preload", preload, f"a stroke d + preload in (0, {L:g})")
    span = L - stroke
    center = np.array([0.5 * span, 0.0])
    if rc >= 0.5 * L or rc >= 0.5 * span:
        raise ParameterError("radius", radius, f"< {0.5 * min(L, span) - 0.5 * f.thickness:g} (the span's half)")

    def free(a: float) -> BendLine:
        """The free piece [0, a], clamped at the base and at the arc's start point and tangent: it
        leaves the base level and rises to the arc below its own chord (branch -1)."""
        alpha = (0.5 * L - a) / rc
        end = Support(center[0] - rc * math.sin(alpha), rc * math.cos(alpha), alpha)
        return solve_finger(Finger(a, EI, thickness=f.thickness), Support(0.0, 0.0, 0.0), end, -1, tol=tol)

    def moment_mismatch(a: float) -> float:
        return (free(a).drive_moment + EI / rc) * L / EI

    a_values = np.linspace(0.5 * L, 0.0, ARC_SCAN + 1)[1:-1]  # from the top (no arc) towards the base
    previous = None
    bracket = None
    for a in a_values:
        try:
            value = moment_mismatch(float(a))
        except ParameterError:  # the arc's start farther from the base than a: no such piece
            continue
        except ConvergenceError:
            continue
        if previous is not None and (value > 0) != (previous[1] > 0):
            bracket = (float(a), previous[0])
            break
        previous = (float(a), value)
    if bracket is None:
        raise ConvergenceError(
            "no contact arc: the free elastica's moment never meets -EI / R_c at an arc start "
            f"(R = {radius:g}, preload {preload:g}): the finger touches the circle at points, "
            "which this construction does not cover",
            float("nan") if previous is None else abs(previous[1]),
        )
    a = float(brentq(moment_mismatch, *bracket, xtol=ARC_XTOL_L * L, rtol=4 * np.finfo(float).eps))
    bend = free(a)
    alpha = (0.5 * L - a) / rc
    tangent = np.array([math.cos(alpha), math.sin(alpha)])
    outward = np.array([-math.sin(alpha), math.cos(alpha)])
    Q = bend.drive_force  # what the arc part exerts on the free piece at s = a
    tension = float(Q @ tangent)
    point = float(Q @ outward)
    arc = L - 2.0 * a
    pressure = tension / rc
    pts = bend.at(np.linspace(0.0, a, GAP_SAMPLES))
    surface = np.column_stack([pts.x, pts.y]) - 0.5 * f.thickness * np.column_stack(
        [-np.sin(pts.theta), np.cos(pts.theta)]
    )
    gap = float(np.min(np.hypot(*(surface - center).T)) - radius)
    violated = [
        name
        for name, bad in (
            (f"tensile contact pressure {pressure:.3g}", pressure < 0.0),
            (f"a pulling point force {point:.3g} at the arc's ends", point < 0.0),
            (f"the free piece penetrating the object by {-gap:.3g}", gap < -ARC_XTOL_L * L - tol * L),
        )
        if bad
    ]
    if violated:
        raise ConvergenceError(
            f"the contact arc from s = {a:.6g} is not admissible: " + "; ".join(violated),
            float(-min(pressure, point, gap)),
        )
    energy_arc = 0.5 * EI / rc**2 * arc
    return CentredCircleGrip(
        config=config,
        radius=radius,
        preload=preload,
        stroke=stroke,
        arc_start=a,
        arc_length=arc,
        tension=tension,
        pressure=pressure,
        point_force=point,
        normal_force_total=2.0 * (pressure * arc + 2.0 * point),
        # the x component of the internal force is the same at s and L - s (mirror symmetry), so the
        # drive's x force on each finger is the free piece's
        drive_force=2.0 * float(Q[0]),
        strain_energy=2.0 * (2.0 * bend.strain_energy + energy_arc),
        contact=measure_contact(
            Ellipse((float(center[0]), 0.0), (radius, radius)),
            *_surfaces(bend, a, rc, center, L, f.thickness),
            length_scale=L,
        ),
        free_piece=bend,
        min_gap=max(gap, 0.0),
        center=center,
    )


def _surfaces(bend: BendLine, a: float, rc: float, center: np.ndarray, L: float, t: float) -> tuple[Surface, Surface]:
    """Both fingers' contact surfaces sampled from the exact centreline: the free piece, the arc
    and the free piece's mirror image about the span's middle, offset by t/2 towards the axis; the
    lower finger the upper one's mirror image about the axis."""
    s = np.linspace(0.0, L, SURFACE_SAMPLES)
    x, y, theta = np.empty_like(s), np.empty_like(s), np.empty_like(s)
    left, right = s <= a, s >= L - a
    arc = ~(left | right)
    st = bend.at(s[left])
    x[left], y[left], theta[left] = st.x, st.y, st.theta
    alpha = (0.5 * L - s[arc]) / rc
    x[arc], y[arc], theta[arc] = center[0] - rc * np.sin(alpha), rc * np.cos(alpha), alpha
    st = bend.at(L - s[right])
    x[right], y[right], theta[right] = 2.0 * center[0] - st.x, st.y, -st.theta
    points = np.column_stack([x + 0.5 * t * np.sin(theta), y - 0.5 * t * np.cos(theta)])
    length = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    upper = Surface(points, s, length, "upper")
    lower = Surface(points * np.array([1.0, -1.0]), s, length, "lower")
    return upper, lower
