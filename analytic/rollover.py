"""The non-rollover condition of a triangular object (thesis 5.4, eq. 32-34).

The fingers press on the triangle's sides; friction on its base (the side on the straight finger)
can supply a moment about the centroid ``G`` (eq. 32) with lever arm one third of the height, the
term ``f_r * 0.33 sin(theta) L1`` of eq. 33. The triangle does not roll over while the friction the
moment balance needs is at most ``mu`` times the normal force on the base. Forces are given as
discrete distributions (application points and force vectors, e.g. the samples of a contact load
``q(s) ds``); their centres of pressure follow eq. 34.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ParameterError, require_finite


@dataclass(frozen=True)
class ContactLoad:
    """A force distribution on the object: ``points`` (K, 2) (length) where forces ``forces`` (K, 2)
    (force, acting on the object) apply."""

    points: np.ndarray
    forces: np.ndarray

    def __post_init__(self):
        p, f = np.atleast_2d(np.asarray(self.points, float)), np.atleast_2d(np.asarray(self.forces, float))
        if p.shape != f.shape or p.shape[1] != 2 or len(p) == 0:
            raise ParameterError("ContactLoad", (p.shape, f.shape), "points and forces of equal shape (K, 2), K >= 1")
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(f))):
            raise ParameterError("ContactLoad", "non-finite values", "finite points and forces")
        object.__setattr__(self, "points", p)
        object.__setattr__(self, "forces", f)

    @property
    def resultant(self) -> np.ndarray:
        return self.forces.sum(axis=0)

    @property
    def center_of_pressure(self) -> np.ndarray:
        """Eq. 34: the points weighted by the force magnitudes."""
        w = np.hypot(*self.forces.T)
        if not w.sum() > 0:
            return self.points.mean(axis=0)
        return (self.points * w[:, None]).sum(axis=0) / w.sum()


@dataclass(frozen=True)
class RolloverCheck:
    """centroid G (eq. 32); moment_about_G of the finger forces (counter-clockwise > 0, force *
    length); lever (G's distance from the base, h / 3); friction_needed (force along the base that
    balances that moment); friction_available (mu times the normal force on the base); margin
    (available - |needed|, force; >= 0: no rollover); moment_balance (eq. 33's left side with the
    friction at most its available value: 0 when the triangle holds); centres_of_pressure (eq. 34)."""

    centroid: np.ndarray
    moment_about_G: float
    lever: float
    friction_needed: float
    friction_available: float
    margin: float
    moment_balance: float
    centres_of_pressure: list
    holds: bool


def _cross(a, b) -> float:
    return a[0] * b[1] - a[1] * b[0]


def triangle_centroid(vertices) -> np.ndarray:
    """Eq. 32: G = mean of the three vertices."""
    v = np.asarray(vertices, dtype=float)
    if v.shape != (3, 2):
        raise ParameterError("vertices", v.shape, "three (x, y) vertices")
    return v.mean(axis=0)


def non_rollover(vertices, loads, base_load: int, mu: float) -> RolloverCheck:
    """Check eq. 33 for a triangle with ``vertices`` (3, 2), whose base is the side from vertex 0 to
    vertex 1, under finger ``loads`` (ContactLoads acting on the object); ``loads[base_load]`` is the
    load on the base, whose normal component carries the friction ``mu`` (Coulomb)."""
    v = np.asarray(vertices, dtype=float)
    G = triangle_centroid(v)
    mu = require_finite("mu", mu)
    if mu < 0:
        raise ParameterError("mu", mu, ">= 0")
    loads = list(loads)
    if not loads or not all(isinstance(q, ContactLoad) for q in loads):
        raise ParameterError("loads", loads, "a non-empty list of ContactLoad")
    if not 0 <= base_load < len(loads):
        raise ParameterError("base_load", base_load, f"an index below {len(loads)}")
    base = v[1] - v[0]
    length = float(np.hypot(*base))
    if not length > 0:
        raise ParameterError("vertices", v.tolist(), "a base of positive length")
    b_hat = base / length
    area2 = float(_cross(base, v[2] - v[0]))
    if abs(area2) <= 1e-15 * length**2:
        raise ParameterError("vertices", v.tolist(), "a triangle of positive area")
    moment = 0.0
    for q in loads:
        r = q.points - G
        moment += float(np.sum(r[:, 0] * q.forces[:, 1] - r[:, 1] * q.forces[:, 0]))
    # Friction f * b_hat acting on the base line: its moment about G is f * ((p - G) x b_hat).
    arm = float(_cross(v[0] - G, b_hat))
    lever = abs(arm)
    needed = -moment / arm
    normal = np.array([-b_hat[1], b_hat[0]])
    inward = normal if np.dot(G - v[0], normal) > 0 else -normal
    n_base = float(np.dot(loads[base_load].resultant, inward))
    available = mu * max(n_base, 0.0)
    applied = float(np.clip(needed, -available, available))
    balance = moment + applied * arm
    return RolloverCheck(
        G,
        moment,
        lever,
        needed,
        available,
        available - abs(needed),
        balance,
        [q.center_of_pressure for q in loads],
        available - abs(needed) >= 0.0,
    )


def _distance_to_side(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    u = np.clip(((points - a) @ ab) / float(ab @ ab), 0.0, 1.0)
    return np.hypot(*(points - (a + u[:, None] * ab)).T)


def triangle_rollover(vertices, loads, base_load: int, mu: float) -> RolloverCheck:
    """Eq. 33 for a held triangle whose base is the side that the load ``loads[base_load]`` presses
    on (the side nearest its points, weighted by force): ``non_rollover`` with the vertices ordered
    so that the base comes first."""
    v = np.asarray(vertices, dtype=float)
    if v.shape != (3, 2):
        raise ParameterError("vertices", v.shape, "three (x, y) vertices")
    loads = list(loads)
    if not 0 <= base_load < len(loads) or not isinstance(loads[base_load], ContactLoad):
        raise ParameterError("base_load", base_load, f"the index of a ContactLoad below {len(loads)}")
    q = loads[base_load]
    w = np.hypot(*q.forces.T)
    w = w if w.sum() > 0 else np.ones(len(w))
    cost = [float(np.sum(w * _distance_to_side(q.points, v[i], v[(i + 1) % 3]))) for i in range(3)]
    i = int(np.argmin(cost))
    return non_rollover(v[[i, (i + 1) % 3, (i + 2) % 3]], loads, base_load, mu)


def grip_rollover(grip, mu: float, base_finger: int = 1) -> RolloverCheck:
    """Eq. 33 on the contact forces of an analytic grip (``analytic.solve_grip`` of a triangle; use
    ``hold_pose=True``: a free, frictionless triangle turns until its moment vanishes). The base is
    the side on finger ``base_finger`` (1: the lower finger, the thesis's straight one)."""
    shape = getattr(grip, "held_shape", None)
    vertices = np.asarray(getattr(shape, "vertices", np.zeros((0, 2))), dtype=float)
    if vertices.shape != (3, 2):
        raise ParameterError("grip", type(shape).__name__, "the grip of a triangle (a Polygon of 3 vertices)")
    if base_finger not in (0, 1):
        raise ParameterError("base_finger", base_finger, "0 (upper) or 1 (lower)")
    loads = []
    for f in grip.fingers:
        on = f.normal_force > 0.0
        if np.any(on):
            loads.append(ContactLoad(f.surface[on], -f.contact_force[on]))
        else:
            loads.append(ContactLoad(f.surface[:1], np.zeros((1, 2))))
    return triangle_rollover(vertices, loads, base_finger, mu)
