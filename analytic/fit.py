"""Ideal objects: the ellipse or circle that the bent fingers hold with the most contact.

``fit_ellipse(upper, lower, method="max-contact")``: among ellipses inside the gripping zone that do
not cross either finger surface, the one with the largest contact length (docs/model.md: surface points
within ``delta_c`` of the boundary). For a given centre, axis ratio and angle the largest
non-crossing ellipse touches the nearest surface point, and growing an ellipse about its centre only
brings every outside point closer, so the search runs over (centre, ratio, angle) with the size set
by that touching condition: a coarse grid, then Nelder-Mead, then a geometric (orthogonal-distance)
least-squares polish on the contact points, kept unless it loses more than CONTACT_TIE of the
contact length. Symmetric arrangements are searched with the centre on the x axis and the axes along
x and y, seeded also by algebraic fits to windows of the bend line. The object must stay inside the
gripping zone, which the base opening and the drive end close.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares, minimize

from .contact import (
    ContactMeasure,
    Ellipse,
    FittedContact,
    Surface,
    check_zone,
    ellipse_signed_distance,
    ellipse_signed_distance_near,
    finger_surfaces,
    inside_polygon,
    measure_contact,
    tolerances,
    zone_closure,
)
from .errors import ParameterError, require_finite
from .rod import BendLine

METHODS = ("max-contact", "thesis")
SHAPES = ("ellipse", "circle")
RATIO_RANGE = (0.1, 10.0)
"""Axis ratios b/a the search covers."""


@dataclass(frozen=True)
class EllipseFit(FittedContact):
    """A fitted ellipse (circle: equal semi-axes) and its contact with the fingers.

    center (x, y), semi_axes (a, b) (a along ``angle``), angle (rad), contact: the
    ``ContactMeasure`` of the fit (contact_length (total), contact_lengths (upper, lower),
    contact_intervals (per finger, (s_start, s_end) pairs), min_clearance (least signed distance of
    a surface point, >= -delta_p), delta_c and delta_p read it), boundary ((M, 2) points, read-only),
    history (the search's improvements: dicts of stage, evaluations, parameters, contact length).
    """

    center: tuple[float, float]
    semi_axes: tuple[float, float]
    angle: float
    contact: ContactMeasure
    boundary: np.ndarray
    method: str
    shape: str
    symmetric: bool
    history: list = field(default_factory=list, repr=False)

    @property
    def ellipse(self) -> Ellipse:
        return Ellipse(self.center, self.semi_axes, self.angle)

    @property
    def geometry(self) -> Ellipse:
        """The fitted object as a shape that ``measure_contact`` takes."""
        return self.ellipse

    def to_dict(self) -> dict:
        return {
            "shape": self.shape,
            "method": self.method,
            "center": list(self.center),
            "semi_axes": list(self.semi_axes),
            "angle": self.angle,
            "contact_length": self.contact_length,
            "contact_lengths": list(self.contact_lengths),
            "contact_intervals": [list(map(list, iv)) for iv in self.contact_intervals],
            "min_clearance": self.min_clearance,
            "symmetric": self.symmetric,
            "delta_c": self.delta_c,
            "delta_p": self.delta_p,
        }


GRID = (24, 10, 15)
"""Coarse search grid: centre x, centre y (general case only), log axis ratio."""
STARTS = 2
"""Nelder-Mead runs from the best grid points."""
MAX_FEV = 70
"""Evaluations per Nelder-Mead run (four times as many in the general case)."""
SEARCH_STRIDE = 4
"""The search evaluates every 4th surface sample (401 of the default 1601); the result is measured
on all of them."""


class _Problem:
    """Surfaces, zone and the batched touching-ellipse evaluation shared by every stage of the search.

    In a symmetric problem only the upper surface and the upper half of the zone are used: the
    lower contact is its mirror image."""

    def __init__(self, up: Surface, lo: Surface, zone: np.ndarray, delta_c: float, symmetric: bool):
        self.zone, self.delta_c, self.symmetric = zone, delta_c, symmetric
        closure = zone_closure(up, lo)
        surfaces = [up] if symmetric else [up, lo]
        self.surfaces = [s.points[::SEARCH_STRIDE] for s in surfaces]
        self.segments = [np.hypot(*np.diff(pts, axis=0).T) for pts in self.surfaces]
        self.grid_surfaces = [pts[::2] for pts in self.surfaces]
        self.grid_segments = [np.hypot(*np.diff(pts, axis=0).T) for pts in self.grid_surfaces]
        obstacles = np.vstack(self.surfaces + [closure])
        if symmetric:
            obstacles = obstacles[obstacles[:, 1] >= -1e-12]
        self.obstacles = obstacles
        self.coarse_zone = np.vstack([zone[:-1:SEARCH_STRIDE], zone[-1:]])
        if symmetric:  # centres on the x axis: inside the zone on one interval of x
            xs = np.linspace(zone[:, 0].min(), zone[:, 0].max(), 401)
            inside = xs[inside_polygon(np.column_stack([xs, np.zeros_like(xs)]), self.coarse_zone)]
            self.axis_interval = (inside.min(), inside.max()) if len(inside) else (np.inf, -np.inf)
        self.all_obstacles = np.vstack([up.points, lo.points, closure])
        self.evaluations = 0

    def touching(self, center, ratio, angle):
        """Semi-axes of the largest ellipse crossing none of the full-resolution surface samples."""
        u, v = _Problem._rotate(self.all_obstacles, np.atleast_2d(center), np.atleast_1d(angle))
        a = float(np.sqrt(np.min(u * u + (v / ratio) ** 2)))
        return a, a * ratio

    @staticmethod
    def _rotate(points, centers, angles):
        c, s = np.cos(angles)[:, None], np.sin(angles)[:, None]
        dx = points[None, :, 0] - centers[:, 0:1]
        dy = points[None, :, 1] - centers[:, 1:2]
        return dx * c + dy * s, -dx * s + dy * c

    def _local(self, points, centers, angles):
        dx = points[None, :, 0] - centers[:, 0:1]
        dy = points[None, :, 1] - centers[:, 1:2]
        if self.symmetric:
            return dx, dy
        c, s = np.cos(angles)[:, None], np.sin(angles)[:, None]
        return dx * c + dy * s, -dx * s + dy * c

    def batch(self, centers, ratios, angles, coarse=False):
        """Contact length (both fingers) and semi-axes of the touching ellipses of K candidates
        (``coarse``: on every other search sample, for ranking a grid)."""
        centers = np.atleast_2d(np.asarray(centers, dtype=float))
        ratios = np.broadcast_to(np.asarray(ratios, dtype=float), (len(centers),))
        angles = np.broadcast_to(np.asarray(angles, dtype=float), (len(centers),))
        self.evaluations += len(centers)
        u, v = self._local(self.obstacles, centers, angles)
        a = np.sqrt(np.min(u * u + (v / ratios[:, None]) ** 2, axis=1))
        b = a * ratios
        if self.symmetric:
            ok = (centers[:, 0] > self.axis_interval[0]) & (centers[:, 0] < self.axis_interval[1]) & (a > 0)
        else:
            ok = inside_polygon(centers, self.coarse_zone) & (a > 0)
        total = np.zeros(len(centers))
        surfaces = zip(self.grid_surfaces, self.grid_segments) if coarse else zip(self.surfaces, self.segments)
        for pts, seg in surfaces:
            u, v = self._local(pts, centers, angles)
            A, B = np.maximum(a, 1e-300)[:, None], np.maximum(b, 1e-300)[:, None]
            F = (u / A) ** 2 + (v / B) ** 2 - 1.0
            d = F / np.maximum(2.0 * np.sqrt((u / A**2) ** 2 + (v / B**2) ** 2), 1e-300)
            near = np.abs(d) < 2.0 * self.delta_c
            if near.any():
                rows = np.nonzero(near)[0]
                d[near] = ellipse_signed_distance_near(u[near], v[near], A[rows, 0], B[rows, 0], iterations=3)
            g = self.delta_c - np.abs(d)
            g0, g1 = g[:, :-1], g[:, 1:]
            frac = np.where(
                (g0 >= 0) & (g1 >= 0),
                1.0,
                np.where((g0 < 0) & (g1 < 0), 0.0, np.maximum(g0, g1) / np.maximum(np.abs(g0 - g1), 1e-300)),
            )
            total += frac @ seg
        if self.symmetric:
            total *= 2.0
        return np.where(ok, total, -1.0), a, b


def _is_mirror(up: Surface, lo: Surface, scale: float) -> bool:
    if up.points.shape != lo.points.shape:
        return False
    mirrored = up.points * np.array([1.0, -1.0])
    # either direction: the image of a surface given the other way round is the same surface
    return bool(min(np.max(np.abs(mirrored - lo.points)), np.max(np.abs(mirrored[::-1] - lo.points))) < 1e-9 * scale)


def fit_ellipse(
    upper,
    lower,
    method: str = "max-contact",
    shape: str = "ellipse",
    symmetric: bool | None = None,
    delta_c: float | None = None,
    delta_p: float | None = None,
    settings=None,
) -> EllipseFit:
    """The ellipse (``shape="circle"``: circle) in the gripping zone with the largest contact length.

    upper, lower: BendLines (surfaces offset by t/2 towards each other) or (N, 2) surface points
    ordered along each finger. symmetric: constrain the centre to the x axis and the axes to x and y
    (default: when the lower surface is the mirror image of the upper one). delta_c, delta_p: contact
    and penetration tolerances (default 1e-3 L and 1e-6 L). method="thesis": the thesis's chapter-4
    algorithm (analytic.thesis_fit, ``settings`` a ThesisSettings), axis-parallel by construction. The
    result never penetrates.
    """
    if method not in METHODS:
        raise ParameterError("method", method, f"one of {METHODS}")
    if shape not in SHAPES:
        raise ParameterError("shape", shape, f"one of {SHAPES}")
    if method == "thesis":
        if shape != "ellipse":
            raise ParameterError("shape", shape, "'ellipse' for the thesis method (chapter 4 fits ellipses)")
        from .thesis_fit import thesis_ellipse

        ell, m, history, info = thesis_ellipse(upper, lower, settings, delta_c=delta_c, delta_p=delta_p)
        history = history + [{"stage": "result", **info}]
        return EllipseFit(ell.center, ell.semi_axes, ell.angle, m, ell.boundary(), method, shape, True, history)
    up, lo = finger_surfaces(upper, lower)
    scale, delta_c, delta_p = tolerances(upper, (up, lo), delta_c, delta_p)
    zone = check_zone(up, lo)
    if symmetric is None:
        symmetric = _is_mirror(up, lo, scale)
    prob = _Problem(up, lo, zone, delta_c, symmetric)
    history = []
    circle = shape == "circle"

    def unpack(P):
        """Search parameters (K, n) -> centres (K, 2), ratios (K,), angles (K,)."""
        P = np.atleast_2d(P)
        K = len(P)
        if symmetric:
            centers = np.column_stack([P[:, 0], np.zeros(K)])
            return centers, (np.ones(K) if circle else np.exp(P[:, 1])), np.zeros(K)
        centers = P[:, :2]
        if circle:
            return centers, np.ones(K), np.zeros(K)
        return centers, np.exp(P[:, 2]), P[:, 3]

    def objective(p):
        return -float(prob.batch(*unpack(p))[0][0])

    x_lo, x_hi = zone[:, 0].min(), zone[:, 0].max()
    y_lo, y_hi = zone[:, 1].min(), zone[:, 1].max()
    q_lo, q_hi = np.log(RATIO_RANGE[0]), np.log(RATIO_RANGE[1])
    xs = np.linspace(x_lo, x_hi, GRID[0] + 2)[1:-1]
    ys = np.linspace(y_lo, y_hi, GRID[1] + 2)[1:-1]
    qs = np.linspace(q_lo, q_hi, GRID[2])
    angles = np.linspace(-np.pi / 2, np.pi / 2, 8, endpoint=False)
    axes = ([xs] if circle else [xs, qs]) if symmetric else ([xs, ys] if circle else [xs[::2], ys, qs[::2], angles])
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(axes))
    if symmetric:
        grid = np.vstack([grid, _window_candidates(prob.surfaces[0], circle)])

    def coarse_scores(chunk):
        centers, ratios, angles_ = unpack(chunk)
        return prob.batch(centers, ratios, angles_, coarse=True)[0]

    scores = np.concatenate([coarse_scores(chunk) for chunk in np.array_split(grid, max(1, len(grid) // 400))])
    steps = np.array(
        [xs[1] - xs[0]]
        + ([] if symmetric else [ys[1] - ys[0]])
        + ([] if circle else [qs[1] - qs[0]] + ([] if symmetric else [angles[1] - angles[0]]))
    )
    # Starts: the best candidates that lie at least two grid steps from each other (nearby starts
    # would refine the same peak).
    order: list[int] = []
    for i in np.argsort(-scores):
        if all(np.max(np.abs(grid[i] - grid[j]) / steps) >= 2.0 for j in order):
            order.append(i)
        if len(order) == STARTS:
            break
    history.append({"stage": "grid", "evaluations": prob.evaluations, "contact_length": float(scores[order[0]])})
    best_p, best_v = None, np.inf
    for i in order:
        p0 = grid[i]
        simplex = np.vstack([p0] + [p0 + np.eye(len(p0))[k] * steps[k] for k in range(len(p0))])
        res = minimize(
            objective,
            p0,
            method="Nelder-Mead",
            options={
                "initial_simplex": simplex,
                "xatol": 1e-6 * scale,
                "fatol": 1e-7 * scale,
                "maxfev": MAX_FEV if symmetric else 4 * MAX_FEV,
            },
        )
        if res.fun < best_v:
            best_p, best_v = res.x, res.fun
    history.append({"stage": "nelder-mead", "evaluations": prob.evaluations, "contact_length": float(-best_v)})
    if best_p is None or not -best_v > 0:
        raise ParameterError(
            "upper/lower", "no ellipse touches the fingers", "a gripping zone that holds an ellipse with contact"
        )
    centers, ratios, angs = unpack(best_p)
    _, a_, b_ = prob.batch(centers, ratios, angs)
    best = (centers[0], float(a_[0]), float(b_[0]), float(angs[0]), -best_v)

    candidates = [("nelder-mead", best)]
    polished = _polish(prob, best, symmetric, circle)
    if polished is not None:
        candidates.append(("geometric polish", polished))
    # Judge the candidates on the full-resolution surfaces, each at its full-resolution touching size.
    final = None
    for stage, (center, a, b, angle, _) in candidates:
        a, b = prob.touching(center, b / a, angle)
        ell = Ellipse((float(center[0]), float(center[1])), (float(a), float(b)), float(angle))
        m = measure_contact(ell, up, lo, delta_c, delta_p)
        history.append(
            {
                "stage": stage,
                "evaluations": prob.evaluations,
                "contact_length": m.contact_length,
                "center": list(ell.center),
                "semi_axes": list(ell.semi_axes),
                "angle": ell.angle,
            }
        )
        if (
            final is None
            or m.contact_length > final[1].contact_length + 1e-12 * scale
            or (stage == "geometric polish" and m.contact_length >= (1.0 - CONTACT_TIE) * final[1].contact_length)
        ):
            final = (ell, m)
    assert final is not None  # candidates always holds the grid's best start
    ell, m = final
    if not symmetric:  # report the major axis as a, its angle in (-pi/2, pi/2]
        (a, b), ang = ell.semi_axes, ell.angle
        if a < b:
            a, b, ang = b, a, ang + np.pi / 2
        ang = float(np.pi / 2 - np.mod(np.pi / 2 - ang, np.pi))
        ell = Ellipse(ell.center, (a, b), ang)
    if m.penetrates:
        raise ParameterError(
            "upper/lower",
            f"min clearance {m.min_clearance:.3g}",
            f"a fit without penetration beyond delta_p = {delta_p:g}",
        )
    assert m.delta_c == delta_c and m.delta_p == delta_p  # measured with the fit's own tolerances
    return EllipseFit(ell.center, ell.semi_axes, ell.angle, m, ell.boundary(), method, shape, bool(symmetric), history)


CONTACT_TIE = 0.005
"""Relative contact-length band within which the geometric (orthogonal least-squares) fit to the
contact points is preferred to the search's raw optimum: inside the delta_c band, ellipses that
differ by about delta_c tie on the arc they match and differ only by where they graze the surface
beyond it; the best-fitting one is the meaningful ideal object."""

WINDOWS = (0.08, 0.15, 0.25, 0.4)
"""Window lengths (fractions of the upper surface) of the algebraic seeds of a symmetric search."""


def _window_candidates(points, circle: bool) -> np.ndarray:
    """Seeds for a symmetric search: the axis-parallel conic x^2 + A x + B y^2 + C = 0 (centre on the
    x axis; B = 1 for a circle) fitted by linear least squares to every window of the upper surface,
    all windows at once through prefix sums. Returns rows (x_c,) or (x_c, log(b/a))."""
    x, y = points[:, 0], points[:, 1]
    y2 = y * y
    if circle:
        cols, rhs = [x, np.ones_like(x)], -(x * x + y2)
    else:
        cols, rhs = [x, y2, np.ones_like(x)], -x * x
    m = len(cols)
    prod = np.stack([cols[i] * cols[j] for i in range(m) for j in range(m)], axis=1)
    prod_rhs = np.stack([cols[i] * rhs for i in range(m)], axis=1)
    P = np.vstack([np.zeros((1, m * m)), np.cumsum(prod, axis=0)])
    R = np.vstack([np.zeros((1, m)), np.cumsum(prod_rhs, axis=0)])
    n = len(x)
    out = []
    for frac in WINDOWS:
        w = max(6, int(frac * n))
        starts = np.arange(0, n - w + 1, max(1, w // 6))
        A = (P[starts + w] - P[starts]).reshape(-1, m, m)
        b = R[starts + w] - R[starts]
        ok = np.abs(np.linalg.det(A)) > 1e-300
        sol = np.linalg.solve(A[ok], b[ok][..., None])[..., 0]
        xc = -0.5 * sol[:, 0]
        if circle:
            out.append(xc[:, None])
            continue
        B, Cc = sol[:, 1], sol[:, 2]
        a2 = xc * xc - Cc
        good = (B > 0) & (a2 > 0)
        out.append(np.column_stack([xc[good], -0.5 * np.log(B[good])]))
    cand = np.vstack(out) if out else np.zeros((0, 1 if circle else 2))
    if not circle:
        cand = cand[(cand[:, 1] > np.log(RATIO_RANGE[0])) & (cand[:, 1] < np.log(RATIO_RANGE[1]))]
    return cand


def _polish(prob: _Problem, best, symmetric: bool, circle: bool):
    """Orthogonal-distance least squares on the points in contact, then the touching size again."""
    center, a, b, angle, _ = best
    pts = np.vstack(prob.surfaces)
    cs, sn = np.cos(angle), np.sin(angle)
    dd = pts - center
    d = ellipse_signed_distance(dd[:, 0] * cs + dd[:, 1] * sn, -dd[:, 0] * sn + dd[:, 1] * cs, a, b)
    pts = pts[np.abs(d) <= prob.delta_c]

    def unpack(p):
        if symmetric:
            return np.array([p[0], 0.0]), p[1], (p[1] if circle else p[2]), 0.0
        if circle:
            return np.array([p[0], p[1]]), p[2], p[2], 0.0
        return np.array([p[0], p[1]]), p[2], p[3], p[4]

    if symmetric:
        p0 = [center[0], a] if circle else [center[0], a, b]
    else:
        p0 = [center[0], center[1], a] if circle else [center[0], center[1], a, b, angle]
    if len(pts) < len(p0) + 3:
        return None

    def residual(p):
        c, aa, bb, ang = unpack(p)
        if aa <= 0 or bb <= 0:
            return np.full(len(pts), 1.0)
        cs, sn = np.cos(ang), np.sin(ang)
        dd = pts - c
        return ellipse_signed_distance_near(dd[:, 0] * cs + dd[:, 1] * sn, -dd[:, 0] * sn + dd[:, 1] * cs, aa, bb)

    # Robust loss: points of the surface that only pass within delta_c of the ellipse (where it leaves
    # the arc) must not pull the fit off the arc it matches.
    res = least_squares(
        residual,
        np.array(p0, dtype=float),
        loss="soft_l1",
        f_scale=0.05 * prob.delta_c,
        xtol=1e-14,
        ftol=1e-14,
        gtol=1e-14,
        max_nfev=200,
    )
    c, aa, bb, ang = unpack(res.x)
    if not (aa > 0 and bb > 0):
        return None
    value, a_new, b_new = prob.batch(c[None, :], bb / aa, ang)
    if not value[0] > 0:
        return None
    return c, float(a_new[0]), float(b_new[0]), float(ang), float(value[0])


def axis_circle(upper: BendLine, lower: BendLine, x: float) -> Ellipse:
    """The circle centred on the gripper axis at (x, 0) (length) that touches the nearer finger
    contact surface of the bend lines (not the ideal circle: near the drive end of the lens it is
    small enough to leave through the base opening). ParameterError when (x, 0) is not inside the
    gripping zone."""
    from scipy.optimize import minimize_scalar

    from .contact import inside_polygon
    from .gripper import contact_surface, gripping_zone

    x = require_finite("x", x)
    if not inside_polygon(np.array([[x, 0.0]]), gripping_zone(upper, lower))[0]:
        span = (float(np.min(upper.points[:, 0])), float(np.max(upper.points[:, 0])))
        raise ParameterError("x", x, f"a point of the gripping zone on the axis (the fingers span x in {span})")
    radius = np.inf
    for bend, other in ((upper, lower), (lower, upper)):
        pts = contact_surface(bend, other)
        k = int(np.argmin(np.hypot(pts[:, 0] - x, pts[:, 1])))
        lo, hi = bend.s[max(k - 1, 0)], bend.s[min(k + 1, len(bend.s) - 1)]

        def distance(s, bend=bend, other=other):
            p = contact_surface(bend, other, np.array([s]))[0]
            return float(np.hypot(p[0] - x, p[1]))

        best = minimize_scalar(distance, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12 * bend.s[-1]})
        radius = min(radius, float(best.fun))
    return Ellipse((x, 0.0), (radius, radius), 0.0)
