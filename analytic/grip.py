"""The grip condition (docs/model.md): both fingers driven to the grip stroke ``d + preload`` against a
rigid object that is free in the plane; unilateral, frictionless contact; the object's pose is an
unknown and ends in equilibrium under the finger forces.

Method: each finger is discretised into ``elements`` straight elements of length h = L/N with
angles theta_i (the discrete elastica: bending energy EI_k (theta_k - theta_{k-1})^2 / (2 h) at
every node, a half cell at a clamp, EI_k the harmonic mean over the node's cell), the drive point
is an equality constraint per finger, and the fingers' surfaces (centreline offset by t/2 towards
the other finger) must stay outside the object along every element: the least over the element's
surface (its centreline the arc through its nodes that turns between their node angles) of the
ellipse's (u/a)^2 + (v/b)^2 - 1 in its frame, or of a convex polygon's outside function (the
largest of its side-plane clearances), is >= 0. A contact, on an ellipse, a polygon's side or its
corner, then sits anywhere along an element, its force shared by the element's two nodes, and its
place converges with the elements instead of keeping to the nearest node. The total strain energy
is minimised over both fingers' angles and the object's pose with SLSQP; contact forces, drive
forces and the object's balance come from the KKT multipliers, recovered by non-negative least
squares on the active set. The method is second order in h.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize, nnls

from .contact import ContactMeasure, Ellipse, HasContact, Polygon, measure_contact, signed_area
from .errors import ConvergenceError, ParameterError, require_finite
from .finger import Finger
from .frozen import ReadOnlyArrays, freeze_arrays
from .gripper import GripperConfig, bend_lines
from .rod import BendLine

GRIP_METHODS = ("discrete", "exact")
"""``solve_grip(method=...)``."""


@dataclass(frozen=True)
class GripSettings:
    """elements: straight elements per finger. max_iter: SLSQP iterations. ftol: SLSQP's objective
    tolerance relative to the strain energy. active_gap: a node is in contact when its constraint
    value is below this (dimensionless, ~ 2 gap / radius). kkt_tol: largest KKT residual accepted,
    relative to the largest energy gradient."""

    elements: int = 160
    max_iter: int = 500
    ftol: float = 1e-14
    active_gap: float = 1e-7
    kkt_tol: float = 1e-4

    def __post_init__(self):
        if not isinstance(self.elements, int) or not 8 <= self.elements <= 2000:
            raise ParameterError("elements", self.elements, "an integer in 8..2000")
        if not isinstance(self.max_iter, int) or self.max_iter < 1:
            raise ParameterError("max_iter", self.max_iter, "an integer >= 1")
        for name in ("ftol", "active_gap", "kkt_tol"):
            v = require_finite(name, getattr(self, name))
            if v <= 0:
                raise ParameterError(name, v, "> 0")


@dataclass(frozen=True)
class FingerGrip(ReadOnlyArrays):
    """One finger in the grip: ``s`` node arc lengths (length), ``points`` (N+1, 2) centreline,
    ``theta`` tangent angle at the nodes, ``surface`` (N+1, 2) contact surface points,
    ``contact_force`` (N+1, 2) force of the object on the finger at each node (force),
    ``drive_force`` the force vector the drive support exerts on the finger; ``surface_load`` (N+1, 2)
    the further (friction) forces of the object on the nodes (``solve_grip(surface_loads=..., method="discrete")``).
    Arrays are read-only."""

    s: np.ndarray
    points: np.ndarray
    theta: np.ndarray
    surface: np.ndarray
    contact_force: np.ndarray
    drive_force: np.ndarray
    strain_energy: float
    surface_load: np.ndarray | None = None

    def __post_init__(self):
        freeze_arrays(self)

    @property
    def normal_force(self) -> np.ndarray:
        """Magnitude of the contact force at each node (force); frictionless, so all normal."""
        return np.hypot(*self.contact_force.T)


@dataclass(frozen=True)
class GripPrediction(HasContact):
    """The analytic grip, with the result names of ``sim.simulate_grip``.

    centerlines, arc_lengths (upper, lower); contact: the ``ContactMeasure`` of the held object
    (the geometric definition, delta_c), read by contact_length, contact_lengths and
    contact_intervals; normal_force_total (sum over both fingers); holding_force_z =
    mu * normal_force_total; object_pose (x, y, angle) of the object's centre; drive_force: x force of
    the drive carriage on the fingers (as the simulation reports it); fingers: the per-node data;
    loaded: whether the object carries any force; kkt_residual: relative stationarity residual;
    method: "discrete" (``ExactGrip`` says "exact")."""

    config: GripperConfig
    shape: Ellipse | Polygon
    preload: float
    stroke: float
    fingers: tuple[FingerGrip, FingerGrip]
    object_pose: tuple[float, float, float]
    normal_force_total: float
    holding_force_z: float
    drive_force: float
    contact: ContactMeasure
    loaded: bool
    kkt_residual: float
    iterations: int
    held_shape: Ellipse | Polygon | None = field(default=None, repr=False)
    method: str = "discrete"

    @property
    def centerlines(self) -> tuple[np.ndarray, np.ndarray]:
        return self.fingers[0].points, self.fingers[1].points

    @property
    def strain_energy(self) -> float:
        """Strain energy of both fingers (force * length)."""
        return self.fingers[0].strain_energy + self.fingers[1].strain_energy

    def object_resultant(self) -> tuple[np.ndarray, float]:
        """Resultant force (2,) and moment about the object's centre of the finger forces on the
        object, contact pressure and surface loads (force, force * length): zero in equilibrium
        unless the pose is held."""
        c = np.array(self.object_pose[:2])
        force, moment = np.zeros(2), 0.0
        for f in self.fingers:
            on_object = -f.contact_force - (0.0 if f.surface_load is None else f.surface_load)
            force += on_object.sum(axis=0)
            arm = f.surface - c
            moment += float(np.sum(arm[:, 0] * on_object[:, 1] - arm[:, 1] * on_object[:, 0]))
        return force, moment

    @property
    def arc_lengths(self) -> tuple[np.ndarray, np.ndarray]:
        return self.fingers[0].s, self.fingers[1].s


class _Finger:
    """The discrete finger between two supports, placed like a BendLine of the load condition."""

    def __init__(self, bend: BendLine, elements: int, side: float):
        f: Finger = bend.finger
        self.finger = f
        self.N = elements
        self.L = f.length
        self.h = self.L / elements
        self.base = np.array([bend.base.x, bend.base.y])
        self.drive = np.array([bend.drive.x, bend.drive.y])
        self.base_angle = bend.base.angle
        self.drive_angle = bend.drive.angle
        self.side = side
        self.s = np.arange(elements + 1) * self.h
        mids = (np.arange(elements) + 0.5) * self.h
        self.theta0 = _unwrap_like(np.asarray(bend.at(mids).theta, dtype=float), self.drive_angle)
        # bending stiffness per node k = 0..N over its cell (half cells at the ends)
        lo = np.clip(self.s - 0.5 * self.h, 0.0, self.L)
        hi = np.clip(self.s + 0.5 * self.h, 0.0, self.L)
        self.ei = np.array([f.cell_stiffness(a, b) for a, b in zip(lo, hi)])
        self.half = 0.5 * self.h
        W = np.zeros((elements + 1, elements))  # d node_angles / d theta (constant)
        W[0, 0] = 0.5 if self.base_angle is not None else 1.0
        W[elements, elements - 1] = 0.5 if self.drive_angle is not None else 1.0
        W[np.arange(1, elements), np.arange(elements - 1)] = 0.5
        W[np.arange(1, elements), np.arange(1, elements)] = 0.5
        self.node_angle_jacobian = W

    def positions(self, th):
        e = np.column_stack([np.cos(th), np.sin(th)])
        return self.base + np.vstack([np.zeros(2), np.cumsum(self.h * e, axis=0)])

    def node_angles(self, th):
        a0 = th[0] if self.base_angle is None else self.base_angle
        a1 = th[-1] if self.drive_angle is None else self.drive_angle
        return np.concatenate(
            [
                [0.5 * (a0 + th[0]) if self.base_angle is not None else th[0]],
                0.5 * (th[:-1] + th[1:]),
                [0.5 * (th[-1] + a1)],
            ]
        )

    def energy_and_grad(self, th):
        d = np.diff(th)
        k = self.ei[1:-1] / self.h
        U = 0.5 * np.sum(k * d * d)
        g = np.zeros_like(th)
        g[1:] += k * d
        g[:-1] -= k * d
        if self.base_angle is not None:
            kb = self.ei[0] / self.half
            db = th[0] - self.base_angle
            U += 0.5 * kb * db * db
            g[0] += kb * db
        if self.drive_angle is not None:
            kd = self.ei[-1] / self.half
            dd = self.drive_angle - th[-1]
            U += 0.5 * kd * dd * dd
            g[-1] -= kd * dd
        return U, g

    def end_residual(self, th):
        return self.positions(th)[-1] - self.drive

    def end_jacobian(self, th):
        return self.h * np.vstack([-np.sin(th), np.cos(th)])

    def surface(self, th):
        """Surface points (N+1, 2) and their Jacobian (N+1, 2, N) with respect to theta."""
        N, h = self.N, self.h
        r = self.positions(th)
        phi = self.node_angles(th)
        off = self.side * 0.5 * self.finger.thickness
        nrm = np.column_stack([-np.sin(phi), np.cos(phi)])
        p = r + off * nrm
        J = np.zeros((N + 1, 2, N))
        dr = h * np.vstack([-np.sin(th), np.cos(th)])  # (2, N): d r_k / d theta_i for i < k
        tri = np.tril(np.ones((N + 1, N)), -1)
        J += tri[:, None, :] * dr[None, :, :]
        dn = np.column_stack([-np.cos(phi), -np.sin(phi)]) * off  # d(off * nrm)/dphi
        # phi_k depends on theta_{k-1}, theta_k (halves), the ends on theta_0 / theta_{N-1}
        for k in range(N + 1):
            if k == 0:
                w = [(0, 0.5 if self.base_angle is not None else 1.0)]
            elif k == N:
                w = [(N - 1, 0.5 if self.drive_angle is not None else 1.0)]
            else:
                w = [(k - 1, 0.5), (k, 0.5)]
            for i, c in w:
                J[k, :, i] += c * dn[k]
        return p, J


ELEMENT_CONTACT_NEWTON = 4
"""Newton steps of the contact point's fraction along an element (``_element_rows``), from the
chord's closed-form minimiser (the bow is second order in the element's length)."""


def _element_curves(fg: "_Finger", th):
    """Each element's surface as the contact rows see it: the arc through its nodes that turns from
    one node angle to the next (to second order the chord bowed by q (1 - q) bow, bow = h dphi / 2,
    at fraction q along it), offset by t/2 along the element's normal towards the object, so that
    a bend line touching an ideal object at its nodes touches it between them too: p(q) = start +
    q chord - q (1 - q) bow n. Returns start (N, 2), chord (N, 2), bow (N,), the element unit
    vectors e, n (N, 2) and the offset."""
    off = fg.side * 0.5 * fg.finger.thickness
    e = np.column_stack([np.cos(th), np.sin(th)])
    nrm = np.column_stack([-np.sin(th), np.cos(th)])
    bow = 0.5 * fg.h * np.diff(fg.node_angles(th))
    return fg.positions(th)[:-1] + off * nrm, fg.h * e, bow, e, nrm, off


def _element_gradient(fg: "_Finger", th, curves, gp, q):
    """d g / d theta (N, N) of element rows whose value g_i depends on the surface point p_i(q_i)
    through its gradient gp (N, 2), the minimiser q held (envelope theorem); ``curves``: the
    elements' ``_element_curves``."""
    N, h = fg.N, fg.h
    _, _, bow, e, nrm, off = curves
    lift = q * (1.0 - q) * bow
    dr = h * np.column_stack([-np.sin(th), np.cos(th)])  # d r_i / d theta_j for j < i
    gth = np.tril(gp @ dr.T, -1)
    own = (q * h)[:, None] * nrm - (off - lift)[:, None] * e  # d p / d theta_i of element i's own angle
    gth[np.arange(N), np.arange(N)] += np.sum(gp * own, axis=1)
    along_n = -0.5 * h * q * (1.0 - q) * np.sum(gp * nrm, axis=1)  # d g / d(node angle difference)
    return gth + along_n[:, None] * np.diff(fg.node_angle_jacobian, axis=0)


def _element_rows(fg: "_Finger", th, pose, shape: Ellipse):
    """The ellipse's constraint on each element of finger ``fg``: g = the least of (u/a)^2 + (v/b)^2
    - 1 (the ellipse's frame) along the element's surface (``_element_curves``), so that the object
    meets an element anywhere along it, not only at its nodes: closed-form on the chord, then
    ELEMENT_CONTACT_NEWTON Newton steps on the bowed curve. Returns g (N,), its gradients with
    respect to theta (N, N) and the pose (N, 3) (the minimiser held: envelope theorem), the
    gradient with respect to the contact point (N, 2) and the fractions q (N,)."""
    a, b = shape.semi_axes
    ang = shape.angle + pose[2]
    ca, sa = math.cos(ang), math.sin(ang)
    c = np.asarray(shape.center) + pose[:2]

    def local(v):  # world vectors (N, 2) in the ellipse's frame
        return np.column_stack([ca * v[:, 0] + sa * v[:, 1], -sa * v[:, 0] + ca * v[:, 1]])

    curves = _element_curves(fg, th)
    start, chord, bow, _, nrm, _ = curves
    w0, d, m = local(start - c), local(chord), local(bow[:, None] * nrm)
    D = np.array([1.0 / a**2, 1.0 / b**2])
    q = np.clip(-np.sum(w0 * d * D, axis=1) / np.sum(d * d * D, axis=1), 0.0, 1.0)
    for _ in range(ELEMENT_CONTACT_NEWTON):
        w = w0 + q[:, None] * d - (q * (1.0 - q))[:, None] * m
        w1 = d - (1.0 - 2.0 * q)[:, None] * m
        f1 = np.sum(D * w * w1, axis=1)
        f2 = np.sum(D * (w1 * w1 + 2.0 * w * m), axis=1)
        q = np.clip(q - np.where(f2 > 0.0, f1 / np.where(f2 > 0.0, f2, 1.0), 0.0), 0.0, 1.0)
    w = w0 + q[:, None] * d - (q * (1.0 - q))[:, None] * m
    g = np.sum(w * w * D, axis=1) - 1.0
    gu, gv = 2.0 * w[:, 0] / a**2, 2.0 * w[:, 1] / b**2
    gp = np.column_stack([gu * ca - gv * sa, gu * sa + gv * ca])
    gpose = np.column_stack([-gp[:, 0], -gp[:, 1], gu * w[:, 1] - gv * w[:, 0]])
    return g, _element_gradient(fg, th, curves, gp, q), gpose, gp, q


def _unwrap_like(theta, reference):
    ref = 0.0 if reference is None else reference
    return theta + 2 * np.pi * np.round((ref - theta[-1]) / (2 * np.pi))


class _EllipseObject:
    """An ellipse at a pose (dx, dy, dphi): one constraint per element (``_element_rows``: smooth,
    convex, met anywhere along an element)."""

    def __init__(self, shape: Ellipse, length: float):
        self.shape, self.length = shape, length
        self.center0 = np.asarray(shape.center, dtype=float)

    def contact_rows(self, fg, th, pose):
        """Constraint values, their theta and pose gradients, and per row the force's direction
        (gradient with respect to the contact point) and the nodes it is shared by (i, i + 1 at
        fractions 1 - q, q)."""
        g, gth, gpose, gp, q = _element_rows(fg, th, pose, self.shape)
        return g, gth, gpose, gp, np.arange(fg.N), q

    def held(self, pose):
        s = self.shape
        return Ellipse((s.center[0] + pose[0], s.center[1] + pose[1]), s.semi_axes, s.angle + pose[2])

    def center(self, pose):
        return self.center0 + pose[:2]


def _polygon_element_rows(fg: "_Finger", th, pose, body: "_PolygonObject"):
    """The convex polygon's constraint on each element of finger ``fg``: g = the least, along the
    element's surface (``_element_curves``), of the polygon's outside function max_i n_i . (p - v_i)
    over its sides i (>= 0 outside; divided by the finger length), so that a side or a corner meets
    an element anywhere along it. Along an element each side's clearance is a quadratic in the
    fraction q, so the least of their upper envelope lies at an end, at a side's own minimum or where
    two sides' clearances cross (a corner inside the element's reach): all candidates are tried.
    Where the least is such a crossing, the row's gradient is the two sides' normals weighted so
    that it is normal to the element there (the corner's force is). Returns what ``_element_rows``
    returns."""
    R, dR = body._rot(pose[2])
    n_world = body.normals @ R.T
    v_world = body.local @ R.T + body.center0 + pose[:2]
    curves = _element_curves(fg, th)
    start, chord, bow, _, nrm, _ = curves
    N, m = len(th), len(n_world)
    # clearance of side i along element e: a + b q + c q^2 (the bow is -q (1 - q) bow n)
    a = start @ n_world.T - np.sum(v_world * n_world, axis=1)[None, :]
    c = bow[:, None] * (nrm @ n_world.T)
    b = chord @ n_world.T - c
    own = np.where(c > 0.0, -b / np.where(c > 0.0, 2.0 * c, 1.0), 0.0)
    i, j = np.triu_indices(m, 1)
    da, db, dc = a[:, i] - a[:, j], b[:, i] - b[:, j], c[:, i] - c[:, j]
    cross = np.where(np.abs(db) > 0.0, -da / np.where(np.abs(db) > 0.0, db, 1.0), 0.0)
    for _ in range(2):  # the quadratic's root next to the linear one (the bow is second order)
        slope = db + 2.0 * dc * cross
        cross = cross - np.where(
            slope != 0.0, (da + (db + dc * cross) * cross) / np.where(slope != 0.0, slope, 1.0), 0.0
        )
    Q = np.clip(np.hstack([np.zeros((N, 1)), np.ones((N, 1)), own, np.nan_to_num(cross)]), 0.0, 1.0)
    G = a[:, None, :] + Q[:, :, None] * (b[:, None, :] + Q[:, :, None] * c[:, None, :])
    best = np.argmin(G.max(axis=2), axis=1)
    rows = np.arange(N)
    q, Gq = Q[rows, best], G[rows, best]
    order = np.argsort(-Gq, axis=1)
    s1, s2 = order[:, 0], order[:, 1]  # (a Polygon has three sides or more)
    g1, g2 = Gq[rows, s1], Gq[rows, s2]
    d1, d2 = b[rows, s1] + 2.0 * c[rows, s1] * q, b[rows, s2] + 2.0 * c[rows, s2] * q
    corner = (g1 - g2 <= 1e-12 * body.length) & (d1 * d2 < 0.0)
    w1 = np.where(corner, d2 / np.where(corner, d2 - d1, 1.0), 1.0)
    w2 = 1.0 - w1
    p = start + q[:, None] * chord - (q * (1.0 - q) * bow)[:, None] * nrm
    turn = np.einsum("mj,nj->nm", body.normals @ dR.T, p - body.center0 - pose[:2])  # d clearance / d angle
    gp = (w1[:, None] * n_world[s1] + w2[:, None] * n_world[s2]) / body.length
    gang = (w1 * turn[rows, s1] + w2 * turn[rows, s2]) / body.length
    gpose = np.column_stack([-gp[:, 0], -gp[:, 1], gang])
    return g1 / body.length, _element_gradient(fg, th, curves, gp, q), gpose, gp, q


class _PolygonObject:
    """A convex polygon at a pose (dx, dy, dphi about its centroid): one constraint per element
    (``_polygon_element_rows``: its sides and corners met anywhere along an element)."""

    def __init__(self, shape: Polygon, length: float):
        v = np.asarray(shape.vertices, dtype=float)
        self.length = length
        self.center0 = shape.centroid
        self.local = v - self.center0
        e = np.roll(v, -1, axis=0) - v
        self.normals = np.sign(signed_area(v)) * np.column_stack([e[:, 1], -e[:, 0]]) / np.hypot(*e.T)[:, None]

    def _rot(self, phi):
        c, s = math.cos(phi), math.sin(phi)
        return np.array([[c, -s], [s, c]]), np.array([[-s, -c], [c, -s]])

    def vertices(self, pose):
        R, _ = self._rot(pose[2])
        return self.local @ R.T + self.center0 + pose[:2]

    def contact_rows(self, fg, th, pose):
        """``_EllipseObject.contact_rows`` for the polygon."""
        g, gth, gpose, gp, q = _polygon_element_rows(fg, th, pose, self)
        return g, gth, gpose, gp, np.arange(fg.N), q

    def held(self, pose):
        return Polygon(self.vertices(pose))

    def center(self, pose):
        return self.center0 + pose[:2]


def check_grip_input(config, shape, preload, mu) -> tuple[float, float, GripperConfig]:
    """The grip's input checked (ParameterError naming what is out of bounds): the preload, mu and
    the gripper at the grip stroke d + preload."""
    if not isinstance(config, GripperConfig):
        raise ParameterError("config", config, "a GripperConfig")
    if isinstance(shape, Polygon):
        if not shape.is_convex():
            raise ParameterError("shape", "a non-convex polygon", "a convex Polygon")
    elif not isinstance(shape, Ellipse):
        raise ParameterError(
            "shape", type(shape).__name__, "an analytic Ellipse (circle: equal semi-axes) or a convex Polygon"
        )
    preload = require_finite("preload", preload)
    mu = require_finite("mu", mu)
    if mu < 0:
        raise ParameterError("mu", mu, ">= 0")
    try:
        grip_config = config.with_stroke(config.stroke + preload)
    except ParameterError as err:
        raise ParameterError(
            "preload", preload, f"a grip stroke d + preload that the gripper can reach ({err})"
        ) from None
    return preload, mu, grip_config


def solve_grip(
    config: GripperConfig,
    shape: Ellipse | Polygon,
    preload: float,
    mu: float = 0.5,
    settings: GripSettings = GripSettings(),
    hold_angle: bool = False,
    object_shift_x: float | None = None,
    guess: GripPrediction | None = None,
    start_rotation: float = 0.0,
    hold_pose: bool = False,
    surface_loads: tuple[np.ndarray, np.ndarray] | None = None,
    method: str = "exact",
):
    """The grip of the ellipse (or circle) or convex polygon ``shape``, placed at its pose, by ``config``
    driven to ``config.stroke + preload`` (length units of the config; preload signed). ``mu``:
    Coulomb friction for F_z = mu N_total (the in-plane grip itself is frictionless). hold_angle:
    keep the object's angle (an object whose rotation is prevented; a circle's never matters).
    object_shift_x: prescribe the object's x displacement from its placed pose (length; the pull-out
    path) instead of leaving it free. guess: a grip of the same gripper and object (same elements)
    to start from. start_rotation: the object's angle the search starts from (rad; a small tilt lets
    an object leave a symmetric pose that is an unstable equilibrium). hold_pose: keep the object at
    its placed pose (x, y and angle; with object_shift_x, x follows that): the object held by
    friction or a fixture, the finger forces then leave a resultant that the holder supplies
    (``object_resultant``). surface_loads: dead forces (N+1, 2) per finger that the object applies to
    the finger's surface nodes besides the contact pressure (friction; force), with the opposite
    forces on the object (its moment taken about the centre at the start pose).

    method: "exact" (the default: ``exact_grip.solve_exact_grip``, contact arcs and points as
    unknowns of the rod's boundary-value problem, an ``ExactGrip`` with the same result names; it
    takes mu, hold_angle and hold_pose, and none of the discrete solver's options) or "discrete"
    (this energy minimisation over straight elements, a ``GripPrediction``: the cross-check, and
    the pull-out path's solver; settings, object_shift_x, guess, start_rotation and surface_loads
    are its options)."""
    if method not in GRIP_METHODS:
        raise ParameterError("method", method, f"one of {GRIP_METHODS}")
    if method == "exact":
        from .exact_grip import solve_exact_grip

        discrete_only = {
            "settings": settings != GripSettings(),
            "object_shift_x": object_shift_x is not None,
            "guess": guess is not None,
            "start_rotation": start_rotation != 0.0,
            "surface_loads": surface_loads is not None,
        }
        for name, given in discrete_only.items():
            if given:
                raise ParameterError(
                    name, "given", 'left out with method="exact", the default (an option of method="discrete")'
                )
        return solve_exact_grip(config, shape, preload, mu, hold_pose=hold_pose, hold_angle=hold_angle)
    preload, mu, grip_config = check_grip_input(config, shape, preload, mu)
    stroke = grip_config.stroke
    upper, lower = bend_lines(grip_config)
    L = config.finger.length
    N = settings.elements
    fingers = [_Finger(upper, N, -1.0), _Finger(lower, N, +1.0)]
    # the surface faces the other finger: the upper finger's offset is towards -y for the usual lens
    for fg, bend, other in ((fingers[0], upper, lower), (fingers[1], lower, upper)):
        mid = bend.at(0.5 * L)
        normal = np.array([-math.sin(float(mid.theta)), math.cos(float(mid.theta))])
        towards = np.dot(normal, other.points.mean(axis=0) - np.array([float(mid.x), float(mid.y)]))
        fg.side = 1.0 if towards >= 0 else -1.0

    loads = [np.zeros((N + 1, 2)), np.zeros((N + 1, 2))]
    if surface_loads is not None:
        loads = [np.asarray(q, dtype=float) for q in surface_loads]
        if len(loads) != 2 or any(q.shape != (N + 1, 2) or not np.all(np.isfinite(q)) for q in loads):
            raise ParameterError("surface_loads", [np.shape(q) for q in loads], f"two finite ({N + 1}, 2) arrays")
    body = _EllipseObject(shape, L) if isinstance(shape, Ellipse) else _PolygonObject(shape, L)
    circle = isinstance(shape, Ellipse) and abs(shape.semi_axes[0] - shape.semi_axes[1]) <= 1e-12 * max(shape.semi_axes)
    base_pose = np.zeros(3)
    free = [] if hold_pose else [0, 1, 2]
    if (circle or hold_angle) and 2 in free:
        free.remove(2)
    if object_shift_x is not None:
        base_pose[0] = require_finite("object_shift_x", object_shift_x)
        if 0 in free:
            free.remove(0)
    free_dofs = np.array(free, dtype=np.int64)
    nq = len(free_dofs)
    n = 2 * N + nq
    scale_u = config.finger.EI / L
    reg = 1e-12 * scale_u / L**2
    pose_scale = np.array([L, L, 1.0])[free_dofs]

    def unpack(x):
        pose = base_pose.copy()
        pose[free_dofs] = x[2 * N :] * pose_scale
        return x[:N], x[N : 2 * N], pose

    # Dead surface loads: potential -f . p(theta) on the fingers, +f . u on the object (its
    # translation u and, about the centre, the moment of the reactions times the rotation).
    loaded_surface = surface_loads is not None and any(np.any(q) for q in loads)
    load_pose = np.zeros(3)
    if loaded_surface:
        if guess is not None and len(guess.fingers[0].s) == N + 1:
            ref = [f.surface for f in guess.fingers]
        else:
            ref = [fg.surface(fg.theta0)[0] for fg in fingers]
        centre0 = body.center(base_pose)
        load_pose[:2] = sum(q.sum(axis=0) for q in loads)
        load_pose[2] = sum(
            float(np.sum((p[:, 0] - centre0[0]) * q[:, 1] - (p[:, 1] - centre0[1]) * q[:, 0]))
            for p, q in zip(ref, loads)
        )
    load_pose_free = load_pose[free_dofs] * pose_scale

    def objective(x):
        t0, t1, pose = unpack(x)
        U0, g0 = fingers[0].energy_and_grad(t0)
        U1, g1 = fingers[1].energy_and_grad(t1)
        q = x[2 * N :] * pose_scale
        U = U0 + U1 + reg * np.sum(q * q)
        grad_pose = 2 * reg * q * pose_scale
        if loaded_surface:
            for k, th in enumerate((t0, t1)):
                p, J = fingers[k].surface(th)
                U -= float(np.sum(loads[k] * p))
                gk = -np.einsum("ij,ijn->n", loads[k], J)
                if k == 0:
                    g0 = g0 + gk
                else:
                    g1 = g1 + gk
            U += float(np.dot(load_pose_free, x[2 * N :]))
            grad_pose = grad_pose + load_pose_free
        return U / scale_u, np.concatenate([g0, g1, grad_pose]) / scale_u

    def eq(x):
        t0, t1, _ = unpack(x)
        return np.concatenate([fingers[0].end_residual(t0), fingers[1].end_residual(t1)]) / L

    def eq_jac(x):
        t0, t1, _ = unpack(x)
        J = np.zeros((4, n))
        J[0:2, :N] = fingers[0].end_jacobian(t0)
        J[2:4, N : 2 * N] = fingers[1].end_jacobian(t1)
        return J / L

    last_rows: list = [None, None]  # (x, rows(x)): SLSQP asks for the values and the Jacobian at each iterate

    def rows(x):
        """Constraint values and Jacobian rows: both fingers' contact rows (one per element)."""
        if last_rows[0] is not None and np.array_equal(last_rows[0], x):
            return last_rows[1]
        t0, t1, pose = unpack(x)
        values, blocks = [], []
        for k, fg in enumerate(fingers):
            g, gth, gpose, _, _, _ = body.contact_rows(fg, (t0, t1)[k], pose)
            block = np.zeros((len(g), n))
            block[:, k * N : (k + 1) * N] = gth
            block[:, 2 * N :] = gpose[:, free_dofs] * pose_scale
            values.append(g)
            blocks.append(block)
        last_rows[:] = [np.array(x, copy=True), (np.concatenate(values), np.vstack(blocks))]
        return last_rows[1]

    def contact(x):
        return rows(x)[0]

    def contact_jac(x):
        return rows(x)[1]

    if guess is not None:
        if len(guess.fingers[0].s) != N + 1:
            raise ParameterError("guess", len(guess.fingers[0].s) - 1, f"a grip with {N} elements per finger")
        thetas = [_element_angles(fg) for fg in guess.fingers]
        start_pose = np.array(
            [guess.object_pose[0] - body.center0[0], guess.object_pose[1] - body.center0[1], guess.object_pose[2]]
        )
        x0 = np.concatenate([thetas[0], thetas[1], start_pose[free_dofs] / pose_scale])
    else:
        start_pose = np.array([0.0, 0.0, require_finite("start_rotation", start_rotation)])
        start_pose[0] = base_pose[0]
        x0 = np.concatenate([fingers[0].theta0, fingers[1].theta0, start_pose[free_dofs] / pose_scale])
    res = minimize(
        objective,
        x0,
        jac=True,
        method="SLSQP",
        constraints=[{"type": "eq", "fun": eq, "jac": eq_jac}, {"type": "ineq", "fun": contact, "jac": contact_jac}],
        options={"maxiter": settings.max_iter, "ftol": settings.ftol},
    )
    x = res.x
    if not np.all(np.isfinite(x)):
        raise ConvergenceError("grip solve produced non-finite angles", float("inf"))
    g = contact(x)
    if np.min(g) < -1e3 * settings.active_gap:
        raise ConvergenceError(f"grip solve ended with the object inside a finger ({res.message})", float(-np.min(g)))
    # KKT multipliers on the active set: grad U = J_eq^T mu + J_act^T lambda, lambda >= 0
    _, grad = objective(x)
    Je, Jc = eq_jac(x), contact_jac(x)
    active = np.flatnonzero(g < settings.active_gap)
    A = np.hstack([Je.T, -Je.T, Jc[active].T])
    coef, resid = nnls(A, grad, maxiter=50 * A.shape[1])
    kkt = float(resid / max(np.linalg.norm(grad), 1e-300))
    mu_eq = (coef[:4] - coef[4:8]) * scale_u / L
    lam = np.zeros(len(g))
    lam[active] = coef[8:] * scale_u
    if not res.success and kkt > settings.kkt_tol:
        raise ConvergenceError(f"grip solve did not converge: {res.message}", kkt)
    t0, t1, pose = unpack(x)
    out = []
    for k, (fg, th) in enumerate(zip(fingers, (t0, t1))):
        p, _ = fg.surface(th)
        _, _, _, gp, at, q = body.contact_rows(fg, th, pose)
        f_rows = lam[k * N : (k + 1) * N, None] * gp
        force = np.zeros((N + 1, 2))
        np.add.at(force, at, (1.0 - q)[:, None] * f_rows)
        np.add.at(force, np.minimum(at + 1, N), q[:, None] * f_rows)
        U, _ = fg.energy_and_grad(th)
        out.append(
            FingerGrip(
                fg.s,
                fg.positions(th),
                fg.node_angles(th),
                p,
                force,
                mu_eq[2 * k : 2 * k + 2].copy(),
                float(U),
                loads[k].copy(),
            )
        )
    held = body.held(pose)
    centre = body.center(pose)
    cm = measure_contact(held, _surface_from(out[0]), _surface_from(out[1]), length_scale=L)
    n_total = float(sum(o.normal_force.sum() for o in out))
    carriage = 0.0
    for fg, o in zip(fingers, out):
        on_carriage_drive = abs(fg.drive[0] - (L - stroke)) < 1e-12 * L
        carriage += (
            float(o.drive_force[0])
            if on_carriage_drive
            else float(
                -o.drive_force[0]
                - o.contact_force[:, 0].sum()
                - (0.0 if o.surface_load is None else o.surface_load[:, 0].sum())
            )
        )
    return GripPrediction(
        config,
        shape,
        preload,
        stroke,
        (out[0], out[1]),
        (float(centre[0]), float(centre[1]), float(pose[2])),
        n_total,
        mu * n_total,
        carriage,
        cm,
        n_total > 0.0,
        kkt,
        int(res.nit),
        held_shape=held,
    )


def _element_angles(f: FingerGrip) -> np.ndarray:
    """Element angles of a solved finger from its node positions."""
    d = np.diff(f.points, axis=0)
    return np.unwrap(np.arctan2(d[:, 1], d[:, 0]))


SURFACE_SAMPLES_PER_ELEMENT = 8
"""Points per element of the surface that ``measure_contact`` reads on a discrete grip."""


def _surface_from(o: FingerGrip):
    """The finger's surface as the contact constraint sees it, sampled SURFACE_SAMPLES_PER_ELEMENT
    times per element: each element's centreline the arc through its nodes between their node
    angles (``_element_rows``), offset by t/2 along the normal turning with it (through the node
    surface points), so that a contact shorter than a few elements is measured on the curve and
    not on the chords between nodes."""
    from .contact import Surface

    r, phi = o.points, o.theta
    d = np.diff(r, axis=0)
    h = np.hypot(*d.T)
    n_el = np.column_stack([-d[:, 1], d[:, 0]]) / h[:, None]
    off = float(np.dot(o.surface[0] - r[0], [-math.sin(phi[0]), math.cos(phi[0])]))
    q = np.arange(SURFACE_SAMPLES_PER_ELEMENT) / SURFACE_SAMPLES_PER_ELEMENT
    dphi = np.diff(phi)
    bow = 0.5 * h * dphi
    Q = q[None, :]
    centre = (
        r[:-1, None, :] + Q[..., None] * d[:, None, :] - (Q * (1.0 - Q) * bow[:, None])[..., None] * n_el[:, None, :]
    )
    turn = phi[:-1, None] + Q * dphi[:, None]
    points = centre + off * np.stack([-np.sin(turn), np.cos(turn)], axis=-1)
    points = np.vstack([points.reshape(-1, 2), o.surface[-1:]])
    s = np.concatenate([(o.s[:-1, None] + Q * np.diff(o.s)[:, None]).ravel(), o.s[-1:]])
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    return Surface(points, s, arc)
