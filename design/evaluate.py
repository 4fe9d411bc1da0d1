"""One candidate gripper for object 2: the design (a point of the design space), where object 2 is
placed against its load-condition fingers, the exact grip of it at the grip stroke, and what the
grip reaches against the requirements (``evaluate``). SI units throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import brentq

from ..analytic.contact import (
    Ellipse,
    Polygon,
    finger_surfaces,
    inside_polygon,
    measure_contact,
    zone_closure,
    zone_polygon,
)
from ..analytic.errors import BranchError, ConvergenceError, ParameterError
from ..analytic.finger import Finger, Reinforcement
from ..analytic.grip import solve_grip
from ..analytic.gripper import GripperConfig, Model, bend_lines
from .problem import DesignProblem, TargetObject

PLACEMENT_SAMPLES = 64
"""Object positions along the gripper axis scanned for where object 2 fits between the fingers."""
SCAN_STRIDE = 4
"""Every this many surface samples in the scan (its best and touching positions are refined on all)."""
HELD_FORCE = 1e-6
"""Object 2 counts as held where N_total exceeds this many EI / L^2 (round-off leaves a free
object that slips out with N_total of 1e-15 N)."""
PLACEMENT_ROWS = 15
"""Rows of object positions across the lens of a transposed gripper (its object sits off the axis)."""
RAY_DIRECTIONS = 16
"""Directions in which object 2 is moved from where it has the most room until it touches (transposed)."""


@dataclass(frozen=True)
class Design:
    """A gripper for object 2: model 1 (clamped-pinned) or 2 (clamped-clamped), arrangement,
    y0_L, phi0_deg (Model 2), stroke_L and preload_L (fractions of the finger length L), the
    strip's thickness, width and length (m) and the reinforced segments ((start_L, end_L, factor),
    by start)."""

    model: int
    arrangement: str
    y0_L: float
    phi0_deg: float
    stroke_L: float
    preload_L: float
    thickness: float
    width: float
    length: float
    segments: tuple[tuple[float, float, float], ...] = ()

    def finger(self, problem: DesignProblem) -> Finger:
        s = problem.strip
        return Finger.from_strip(
            self.length,
            self.width,
            self.thickness,
            s.youngs_modulus,
            tuple(Reinforcement(*seg) for seg in self.segments),
            density=s.density,
        )

    def config(self, problem: DesignProblem) -> GripperConfig:
        """The gripper at its stroke (SI)."""
        L = self.length
        return GripperConfig(
            model=self.model_name,
            y0=self.y0_L * L,
            stroke=self.stroke_L * L,
            finger=self.finger(problem),
            phi0=math.radians(self.phi0_deg) if self.model == 2 else None,
            arrangement=self.arrangement,
        )

    @property
    def model_name(self) -> str:
        """ "clamped-pinned" (Model 1) or "clamped-clamped" (Model 2)."""
        return (Model.CLAMPED_PINNED if self.model == 1 else Model.CLAMPED_CLAMPED).value

    @property
    def preload(self) -> float:
        """The grip's drive move from the stroke (m; < 0: a return stroke)."""
        return self.preload_L * self.length

    def to_dict(self) -> dict:
        return {
            "model": self.model,
            "arrangement": self.arrangement,
            "y0_L": self.y0_L,
            "phi0_deg": self.phi0_deg if self.model == 2 else None,
            "stroke_L": self.stroke_L,
            "preload_L": self.preload_L,
            "thickness_m": self.thickness,
            "width_m": self.width,
            "length_m": self.length,
            "segments": [list(s) for s in self.segments],
        }


@dataclass(frozen=True)
class Evaluation:
    """What a design reaches for object 2 (SI): ``feasible`` (every requirement met); ``fitness``
    (what the search minimises: minus the contact length over object 2's size where feasible,
    else 1 plus the sum of the violations); the contact length of the exact grip (both fingers,
    docs/model.md's geometric definition, m) and per finger, N_total (N), the holding force
    F_z = mu N_total (N), the gripped fingers' peak bending stress (Pa) and the stress allowed,
    the object's turn from its placed pose (rad) and whether its equilibrium is stable, object 2
    as placed (``placed``) and its contact with the unloaded fingers there (``placed_contact``,
    m); ``violations`` (requirement: relative amount > 0), ``binding`` (the largest) and a
    ``message`` for a design that could not be evaluated. ``grip``: the exact grip (not kept
    across processes' results when ``keep_grip`` was False)."""

    design: Design
    feasible: bool
    fitness: float
    contact_length: float = 0.0
    contact_lengths: tuple[float, float] = (0.0, 0.0)
    normal_force_total: float = 0.0
    holding_force_z: float = 0.0
    peak_stress: float = 0.0
    stress_allowed: float = 0.0
    turn: float = 0.0
    stable: bool = False
    placed: Ellipse | Polygon | None = None
    placed_contact: float = 0.0
    violations: dict = field(default_factory=dict)
    message: str = ""
    grip: Any = field(default=None, repr=False, compare=False)

    @property
    def binding(self) -> str | None:
        """The requirement violated most (None: none)."""
        return max(self.violations, key=lambda k: self.violations[k]) if self.violations else None

    def to_dict(self) -> dict:
        placed = None
        if isinstance(self.placed, Ellipse):
            placed = {
                "center_m": list(self.placed.center),
                "semi_axes_m": list(self.placed.semi_axes),
                "angle_rad": float(self.placed.angle),
            }
        elif isinstance(self.placed, Polygon):
            placed = {"vertices_m": np.asarray(self.placed.vertices).tolist()}
        return {
            "design": self.design.to_dict(),
            "feasible": self.feasible,
            "fitness": self.fitness,
            "contact_length_m": self.contact_length,
            "contact_lengths_m": list(self.contact_lengths),
            "normal_force_total_N": self.normal_force_total,
            "holding_force_z_N": self.holding_force_z,
            "peak_stress_Pa": self.peak_stress,
            "stress_allowed_Pa": self.stress_allowed,
            "turn_rad": self.turn,
            "stable": self.stable,
            "placed": placed,
            "placed_contact_m": self.placed_contact,
            "violations": dict(self.violations),
            "binding": self.binding,
            "message": self.message,
        }


def _failed(design: Design, problem: DesignProblem, what: str, amount: float, message: str) -> Evaluation:
    return Evaluation(
        design,
        False,
        1.0 + amount,
        violations={what: amount},
        message=message,
        stress_allowed=problem.strip.yield_strength / problem.requirements.safety_factor,
    )


def _angles(target: TargetObject) -> tuple[float, ...]:
    """The orientations object 2 is tried in: none matters for a circle; an ellipse or rectangle
    along or across the axis; a triangle with each quarter turn."""
    return {"circle": (0.0,), "ellipse": (0.0, 0.5 * math.pi), "rectangle": (0.0, 0.5 * math.pi)}.get(
        target.shape, (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi)
    )


def place_object(config: GripperConfig, target: TargetObject, delta_c: float):
    """Where object 2 goes between the unloaded fingers of ``config`` (at its stroke), in each of
    its orientations: where it has the most room (the largest clearance to both finger surfaces:
    scanned, then refined; its centre on the gripper axis for the symmetric arrangement, anywhere in
    the lens for the transposed one, whose lens is only point-symmetric) and, where it has room to
    spare, where it just touches the fingers moved from there along the axis (symmetric) or in
    RAY_DIRECTIONS directions (transposed); each inside the gripping zone and overlapping the
    fingers by at most docs/model.md's penetration tolerance; the one with the most contact (docs/model.md's
    measure within ``delta_c``, m). Returns (shape or None, its contact length, the least overlap
    found where it fits nowhere (m; 0 where it fits))."""
    from scipy.optimize import minimize, minimize_scalar

    from ..analytic.contact import DELTA_P

    L = config.finger.length
    upper, lower = bend_lines(config)
    su, sl = finger_surfaces(upper, lower)
    zone = zone_polygon(su, sl)
    ends = zone_closure(su, sl)
    pts = np.vstack([su.points, sl.points])
    coarse = pts[::SCAN_STRIDE]
    x_lo, x_hi = float(np.min(zone[:, 0])), float(np.max(zone[:, 0]))
    y_lo, y_hi = float(np.min(zone[:, 1])), float(np.max(zone[:, 1]))
    tol = 1e-9 * L
    allowed = DELTA_P * L
    on_axis = config.arrangement.value == "symmetric"
    radius = 0.5 * target.dimensions[0] if target.shape == "circle" else None
    polygon = target.shape in ("rectangle", "triangle")

    def clearances(centers, angle, points):
        """The least signed distance of ``points`` from object 2 centred at each of ``centers`` (P, 2)."""
        c = np.atleast_2d(centers)
        if radius is not None:  # a circle's in closed form
            return np.min(np.hypot(points[None, :, 0] - c[:, :1], points[None, :, 1] - c[:, 1:]), axis=1) - radius
        if polygon:
            return _convex_clearances(np.asarray(target.placed((0.0, 0.0), angle).vertices), points, c)
        return np.array([float(np.min(target.placed(p, angle).signed_distance(points))) for p in c])

    def clearance(center, angle):
        return float(clearances(np.asarray(center, dtype=float), angle, pts)[0])

    xs = np.linspace(x_lo, x_hi, PLACEMENT_SAMPLES + 2)[1:-1]
    ys = np.zeros(1) if on_axis else np.linspace(y_lo, y_hi, PLACEMENT_ROWS + 2)[1:-1]
    grid = np.array([(x, y) for y in ys for x in xs])
    grid = grid[inside_polygon(grid, zone)] if not on_axis else grid
    directions = (
        [(-1.0, 0.0), (1.0, 0.0)]
        if on_axis
        else [(math.cos(a), math.sin(a)) for a in np.linspace(0.0, 2 * math.pi, RAY_DIRECTIONS, endpoint=False)]
    )
    step = target.size / 8.0
    reach = math.hypot(x_hi - x_lo, y_hi - y_lo)
    best, least_overlap = None, math.inf
    for angle in _angles(target):
        if not len(grid):
            break
        gaps = clearances(grid, angle, coarse)
        i = int(np.argmax(gaps))
        if on_axis:
            dx = xs[1] - xs[0]
            top = minimize_scalar(
                lambda x: -clearance((x, 0.0), angle),
                bounds=(grid[i, 0] - dx, grid[i, 0] + dx),
                method="bounded",
                options={"xatol": tol},
            )
            c_best, room = np.array([float(top.x), 0.0]), -float(top.fun)
        else:
            top = minimize(
                lambda c: -clearance(c, angle),
                grid[i],
                method="Nelder-Mead",
                options={"xatol": tol, "fatol": 1e-3 * allowed, "maxfev": 400},
            )
            c_best, room = np.asarray(top.x, dtype=float), -float(top.fun)
        if room < -allowed:
            least_overlap = min(least_overlap, -room)
            continue
        candidates = [c_best]
        if room > 0.0:  # room to spare: where it touches, moved from there
            for u in np.asarray(directions):
                t0, t1 = 0.0, step
                while t1 < reach and clearance(c_best + t1 * u, angle) >= 0.0:
                    t0, t1 = t1, t1 + step
                if t1 < reach:
                    t = brentq(lambda t: clearance(c_best + t * u, angle), t0, t1, xtol=tol)
                    candidates.append(c_best + t * u)
        for c in candidates:
            shape = target.placed((float(c[0]), float(c[1])), angle)
            # inside the gripping zone: its centre, and it does not cross the segments that close
            # the zone at the base opening and the drive end (it clears the fingers already)
            if not inside_polygon(shape.centroid[None, :], zone)[0] or np.min(shape.signed_distance(ends)) < -allowed:
                continue
            cm = measure_contact(shape, su, sl, delta_c=delta_c, length_scale=L)
            if best is None or cm.contact_length > best[1]:
                best = (shape, cm.contact_length)
    if best is None:
        return None, 0.0, (least_overlap if math.isfinite(least_overlap) else target.size)
    return best[0], best[1], 0.0


def _convex_clearances(vertices, points, centers) -> np.ndarray:
    """For the convex polygon ``vertices`` (K, 2) moved to each of ``centers`` (P, 2): the least
    signed distance of ``points`` (M, 2) from it (positive outside), as ``Polygon.signed_distance``
    gives it for a convex polygon, for all the positions at once."""
    v = np.asarray(vertices, dtype=float)
    if _signed_area(v) < 0:
        v = v[::-1]
    e = np.roll(v, -1, axis=0) - v  # (K, 2) counter-clockwise edges
    length = np.hypot(e[:, 0], e[:, 1])
    n = np.stack([e[:, 1], -e[:, 0]], axis=1) / length[:, None]  # outward normals
    centers = np.atleast_2d(centers)
    out = np.empty(len(centers))
    for j, c in enumerate(centers):
        d = points - c  # (M, 2) relative to the polygon at the origin
        rel = d[:, None, :] - v[None, :, :]  # (M, K, 2)
        side = np.einsum("mkc,kc->mk", rel, n)
        t = np.clip(np.einsum("mkc,kc->mk", rel, e) / length**2, 0.0, 1.0)
        seg = np.hypot(rel[..., 0] - t * e[:, 0], rel[..., 1] - t * e[:, 1])
        inside = np.all(side <= 0.0, axis=1)
        dist = np.where(inside, np.max(side, axis=1), np.min(seg, axis=1))
        out[j] = float(np.min(dist))
    return out


def _signed_area(v) -> float:
    return 0.5 * float(np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]))


def peak_stress(grip, finger: Finger, youngs_modulus: float) -> float:
    """The largest surface bending stress E t |kappa| / 2 of the strip in the gripped fingers (Pa),
    kappa = M / EI(s) (a reinforced segment bends the strip less)."""
    out = 0.0
    for f in grip.fingers:
        kappa = np.asarray(f.M) / finger.stiffness_at(np.clip(f.s, 0.0, finger.length))
        out = max(out, float(np.max(0.5 * youngs_modulus * finger.thickness * np.abs(kappa))))
    return out


def evaluate(problem: DesignProblem, design: Design, keep_grip: bool = False) -> Evaluation:
    """What ``design`` reaches for the problem's object 2: placed where it touches the unloaded
    fingers with the most contact, gripped (the exact grip, the object free) at the grip stroke,
    and checked against every requirement. Never raises for a design the space allows: a design
    whose fingers or grip cannot be solved is an infeasible evaluation saying why."""
    req = problem.requirements
    allowed = problem.strip.yield_strength / req.safety_factor
    overlap, end = 0.0, 0.0
    for a, b, _ in design.segments:  # (by start)
        overlap += max(0.0, end - a) + max(0.0, b - 1.0)
        end = max(end, b)
    if overlap > 0.0:
        return _failed(
            design, problem, "segments", 2.0 + overlap, f"the reinforced segments overlap by {overlap:.3g} L"
        )
    try:
        config = design.config(problem)
        config.with_stroke(config.stroke + design.preload)
    except ParameterError as err:
        return _failed(design, problem, "geometry", 2.0, f"{err.parameter}: {err.bound}")
    L = config.finger.length
    size = problem.target.size
    try:
        shape, placed_contact, overlap = place_object(config, problem.target, req.delta_c_L * L)
    except (ConvergenceError, BranchError, ParameterError) as err:
        return _failed(design, problem, "load condition", 2.0, f"the unloaded fingers: {err}")
    if shape is None:
        return _failed(
            design,
            problem,
            "fits the lens",
            min(1.0, overlap / size),
            f"object 2 fits nowhere between the fingers (least overlap {1e3 * overlap:.3g} mm)",
        )
    try:
        g = solve_grip(config, shape, design.preload, req.friction, hold_pose=False, method="exact")
    except (ConvergenceError, BranchError, ParameterError) as err:
        return _failed(design, problem, "grip", 1.0, f"the exact grip: {err}")
    N = float(g.normal_force_total)
    fz = req.friction * N
    sigma = peak_stress(g, config.finger, problem.strip.youngs_modulus)
    turn = float(g.object_pose[2])
    stable = bool(g.admissibility.stable)
    violations = {}
    if not N > HELD_FORCE * config.finger.EI / L**2:
        violations["held"] = 1.0
    if sigma > allowed:
        violations["stress"] = sigma / allowed - 1.0
    if req.holding_force_z is not None and fz < req.holding_force_z:
        violations["holding_force_z"] = 1.0 - fz / req.holding_force_z if req.holding_force_z > 0 else 0.0
    if abs(turn) > math.radians(req.max_turn_deg):
        violations["turn"] = abs(turn) / math.radians(req.max_turn_deg) - 1.0
    if not stable:
        violations["stable"] = 1.0
    contact = float(sum(g.contact_lengths))
    feasible = not violations
    return Evaluation(
        design,
        feasible,
        -contact / size if feasible else 1.0 + sum(violations.values()),
        contact,
        (float(g.contact_lengths[0]), float(g.contact_lengths[1])),
        N,
        fz,
        sigma,
        allowed,
        turn,
        stable,
        shape,
        placed_contact,
        violations,
        "",
        g if keep_grip else None,
    )
