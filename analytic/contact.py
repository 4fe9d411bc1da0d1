"""Contact geometry between a rigid object and the two finger surfaces (docs/model.md).

A finger surface point is in contact when its distance to the object boundary is at most the
contact tolerance ``delta_c``; the contact length is the arc length of the surface in contact,
interpolated linearly between samples. The object may not cross a surface by more than
``delta_p``. Distances are true (orthogonal) point-to-curve distances, signed: positive outside
the object, negative inside (penetration).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .compiled import ellipse_distance
from .errors import ParameterError
from .frozen import ReadOnlyArrays, freeze_arrays
from .gripper import check_fingers_apart, close_zone, contact_surface
from .rod import BendLine

DELTA_C = 1e-3
"""Default contact tolerance, in units of the finger length L."""
DELTA_P = 1e-6
"""Default penetration tolerance, in units of the finger length L."""
SURFACE_SAMPLES = 1601
"""Samples per finger surface taken from a BendLine (chord sagitta below DELTA_P for curvature < 10/L)."""
MIN_SURFACE_POINTS = 5
ELLIPSE_SIDES = 256
"""Sides of an ellipse's outline polygon (``Ellipse.outline_local``; the simulation's convex mesh
prism): the inscribed polygon sags by a (1 - cos(pi / 256)) = 7.5e-5 a between its vertices
(1.5 um for a 20 mm semi-axis)."""


@dataclass(frozen=True)
class Surface:
    """A finger's contact surface as an ordered polyline.

    points: (N, 2) (length). s: the parameter the contact intervals are reported in (the finger's arc
    length for a BendLine, the polyline arc length for a plain array). arc: cumulative polyline arc
    length (length), used to measure contact length.
    """

    points: np.ndarray
    s: np.ndarray
    arc: np.ndarray
    name: str = ""

    @classmethod
    def from_points(cls, points, name="") -> "Surface":
        p = np.asarray(points, dtype=float)
        if p.ndim != 2 or p.shape[1] != 2:
            raise ParameterError(name or "surface", p.shape, "an (N, 2) array of points")
        if len(p) < MIN_SURFACE_POINTS:
            raise ParameterError(name or "surface", len(p), f"at least {MIN_SURFACE_POINTS} points")
        if not np.all(np.isfinite(p)):
            raise ParameterError(name or "surface", "non-finite values", "finite coordinates")
        seg = np.hypot(*np.diff(p, axis=0).T)
        if np.any(seg <= 0.0):
            raise ParameterError(name or "surface", "repeated points", "distinct consecutive points")
        arc = np.concatenate([[0.0], np.cumsum(seg)])
        # Ordered along the finger: no step may jump across a large part of the curve's extent.
        diagonal = float(np.hypot(*np.ptp(p, axis=0)))
        if len(p) > 8 and np.max(seg) > 0.25 * diagonal:
            raise ParameterError(
                name or "surface",
                "unordered points",
                "points ordered along the finger (a step longer than 1/4 of its extent)",
            )
        return cls(p, arc.copy(), arc, name)

    @classmethod
    def from_bendline(cls, bend: BendLine, other: BendLine, samples: int = SURFACE_SAMPLES, name="") -> "Surface":
        """The centreline offset by t/2 towards ``other``, sampled at ``samples`` arc lengths."""
        s = np.linspace(0.0, bend.length, samples)
        pts = contact_surface(bend, other, s)
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
        return cls(pts, s, arc, name)

    @classmethod
    def from_centerline(cls, points, s, other_points, thickness: float, refine: int = 8, name="") -> "Surface":
        """A polyline centreline (vertices ``points`` (N, 2) at arc lengths ``s``, length) offset by
        ``thickness / 2`` towards ``other_points`` (the other finger's centreline), along the normal
        averaged from the two edges at each vertex; each edge is split into ``refine`` straight pieces
        so that contact is resolved between vertices."""
        p = np.asarray(points, dtype=float)
        s = np.asarray(s, dtype=float)
        if p.ndim != 2 or p.shape[1] != 2 or len(p) < 2 or s.shape != (len(p),):
            raise ParameterError(name or "centerline", p.shape, "(N, 2) points with N >= 2 arc lengths")
        if not np.all(np.diff(s) > 0):
            raise ParameterError(name or "centerline", "arc lengths", "strictly increasing")
        if refine < 1:
            raise ParameterError("refine", refine, ">= 1")
        edge = np.diff(p, axis=0)
        edge /= np.maximum(np.hypot(*edge.T), 1e-300)[:, None]
        tangent = np.vstack([edge[:1], edge[:-1] + edge[1:], edge[-1:]])
        tangent /= np.maximum(np.hypot(*tangent.T), 1e-300)[:, None]
        normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
        towards = np.mean(np.sum(normal * (np.asarray(other_points, dtype=float).mean(axis=0) - p), axis=1))
        offset = p + (1.0 if towards >= 0.0 else -1.0) * 0.5 * float(thickness) * normal
        frac = np.arange(refine) / refine
        s_fine = np.concatenate([(s[:-1, None] + frac * np.diff(s)[:, None]).ravel(), s[-1:]])
        pts = np.column_stack([np.interp(s_fine, s, offset[:, 0]), np.interp(s_fine, s, offset[:, 1])])
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
        return cls(pts, s_fine, arc, name)


def finger_surfaces(upper, lower, samples: int = SURFACE_SAMPLES) -> tuple[Surface, Surface]:
    """Both contact surfaces from BendLines (offset by t/2 towards each other, trimmed where they
    cross: strips of thickness t that share a support overlap near it) or (N, 2) arrays."""
    if isinstance(upper, BendLine) != isinstance(lower, BendLine):
        raise ParameterError("lower", type(lower).__name__, "the same kind as upper (BendLine or array)")
    if isinstance(upper, BendLine):
        check_fingers_apart(upper, lower)
        return trim_at_crossings(
            Surface.from_bendline(upper, lower, samples, "upper"), Surface.from_bendline(lower, upper, samples, "lower")
        )
    up, lo = Surface.from_points(upper, "upper"), Surface.from_points(lower, "lower")
    if np.mean(up.points[:, 1]) <= np.mean(lo.points[:, 1]):
        raise ParameterError(
            "upper/lower",
            "the upper surface below the lower one",
            "the upper surface first, the lower one second (swapped arguments?)",
        )
    return up, lo


def _crossings(p, q) -> list[tuple[float, float, np.ndarray]]:
    """Proper intersections of polylines p and q as (parameter on p, parameter on q, point), a
    parameter being segment index + fraction. Only segments near the other polyline are tested."""
    from scipy.spatial import cKDTree

    seg_p = np.max(np.hypot(*np.diff(p, axis=0).T))
    seg_q = np.max(np.hypot(*np.diff(q, axis=0).T))
    reach = seg_p + seg_q
    near_p = np.flatnonzero(cKDTree(q).query(p, distance_upper_bound=reach)[0] < np.inf)
    near_q = np.flatnonzero(cKDTree(p).query(q, distance_upper_bound=reach)[0] < np.inf)
    ip = np.unique(np.clip(np.concatenate([near_p - 1, near_p]), 0, len(p) - 2))
    iq = np.unique(np.clip(np.concatenate([near_q - 1, near_q]), 0, len(q) - 2))
    if len(ip) == 0 or len(iq) == 0:
        return []
    a, b = p[ip][:, None, :], p[ip + 1][:, None, :]
    c, d = q[iq][None, :, :], q[iq + 1][None, :, :]
    r, s = b - a, d - c
    denom = r[..., 0] * s[..., 1] - r[..., 1] * s[..., 0]
    ac = c - a
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (ac[..., 0] * s[..., 1] - ac[..., 1] * s[..., 0]) / denom
        v = (ac[..., 0] * r[..., 1] - ac[..., 1] * r[..., 0]) / denom
    hit = (denom != 0) & (u > 0) & (u < 1) & (v > 0) & (v < 1)
    out = []
    for i, j in zip(*np.nonzero(hit)):
        out.append((ip[i] + u[i, j], iq[j] + v[i, j], p[ip[i]] + u[i, j] * r[i, 0]))
    return sorted(out, key=lambda x: x[0])


def _sub_surface(surface: Surface, t0: float, t1: float) -> Surface:
    """The part of a surface between polyline parameters t0 < t1 (segment index + fraction)."""
    p, s = surface.points, surface.s
    idx = np.arange(len(p), dtype=float)

    def at(t):
        return (np.array([np.interp(t, idx, p[:, 0]), np.interp(t, idx, p[:, 1])]), float(np.interp(t, idx, s)))

    inner = np.flatnonzero((idx > t0) & (idx < t1))
    (pa, sa), (pb, sb) = at(t0), at(t1)
    pts = np.vstack([pa, p[inner], pb])
    ss = np.concatenate([[sa], s[inner], [sb]])
    keep = np.concatenate([[True], np.hypot(*np.diff(pts, axis=0).T) > 0])
    pts, ss = pts[keep], ss[keep]
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    return Surface(pts, ss, arc, surface.name)


def trim_at_crossings(upper: Surface, lower: Surface) -> tuple[Surface, Surface]:
    """Where the two surfaces cross (strips of thickness t overlap near a shared support), keep the
    longest stretch of the upper surface between crossings (or its ends) and the part of the lower
    surface between the same crossings: the gripping zone closes where the surfaces meet."""
    hits = _crossings(upper.points, lower.points)
    if not hits:
        return upper, lower
    n_p, n_q = len(upper.points) - 1, len(lower.points) - 1

    def q_end_near(point):
        return 0.0 if np.hypot(*(lower.points[0] - point)) <= np.hypot(*(lower.points[-1] - point)) else float(n_q)

    bounds = (
        [(0.0, q_end_near(upper.points[0]))]
        + [(h[0], h[1]) for h in hits]
        + [(float(n_p), q_end_near(upper.points[-1]))]
    )
    arc = np.interp([b[0] for b in bounds], np.arange(n_p + 1), upper.arc)
    k = int(np.argmax(np.diff(arc)))
    (p0, q0), (p1, q1) = bounds[k], bounds[k + 1]
    return _sub_surface(upper, p0, p1), _sub_surface(lower, min(q0, q1), max(q0, q1))


def zone_polygon(upper: Surface, lower: Surface) -> np.ndarray:
    """Closed polygon between the two surfaces (the gripping zone), first vertex repeated at the end."""
    return close_zone(upper.points, lower.points)


def zone_closure(upper: Surface, lower: Surface, samples: int = 48) -> np.ndarray:
    """Points on the two segments that close the gripping zone between the surfaces' ends (the base
    opening and the drive end): an object in the zone may not cross them either."""
    zone = zone_polygon(upper, lower)
    n = len(upper.points)
    t = np.linspace(0.0, 1.0, samples)[:, None]
    return np.vstack([zone[n - 1] + t * (zone[n] - zone[n - 1]), zone[-2] + t * (zone[-1] - zone[-2])])


def inside_polygon(points, polygon) -> np.ndarray:
    """Even-odd rule: which of ``points`` (M, 2) lie inside the closed ``polygon`` (K, 2)."""
    p = np.atleast_2d(points)
    a, b = polygon[:-1], polygon[1:]
    px, py = p[:, 0:1], p[:, 1:2]
    crosses = (a[:, 1] > py) != (b[:, 1] > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_at = a[:, 0] + (py - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return np.sum(crosses & (px < x_at), axis=1) % 2 == 1


def signed_area(vertices) -> float:
    """Area of the polygon (K, 2) by the shoelace formula (length^2), positive when its vertices run
    counter-clockwise; a repeated first vertex at the end changes nothing."""
    v = np.asarray(vertices, dtype=float)
    x, y = v[:, 0], v[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def check_zone(upper: Surface, lower: Surface) -> np.ndarray:
    """The gripping zone polygon, or a ParameterError when the surfaces cross or enclose no area."""
    poly = zone_polygon(upper, lower)
    area = signed_area(poly)
    if abs(area) < 1e-9 * max(upper.arc[-1], lower.arc[-1]) ** 2:
        raise ParameterError("upper/lower", f"zone area {area:.3g}", "surfaces that enclose a gripping zone")
    if _polylines_cross(upper.points, lower.points):
        raise ParameterError("upper/lower", "crossing surfaces", "finger surfaces that do not cross")
    return poly


def _polylines_cross(p, q) -> bool:
    """Whether two polylines properly intersect (coarse pre-filter by bounding boxes, exact test)."""
    step = max(1, len(p) // 200)
    p, q = p[::step], q[:: max(1, len(q) // 200)]
    a, b = p[:-1, None, :], p[1:, None, :]
    c, d = q[None, :-1, :], q[None, 1:, :]

    def orient(u, v, w):
        return (v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1]) - (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0])

    o1, o2 = orient(a, b, c), orient(a, b, d)
    o3, o4 = orient(c, d, a), orient(c, d, b)
    i, j = np.nonzero((o1 * o2 < 0) & (o3 * o4 < 0))
    if len(i) == 0:
        return False
    # Fingers that share a support point (y0 = 0) touch there; that is not a crossing.
    scale = max(np.ptp(p, axis=0).max(), np.ptp(q, axis=0).max())
    ends_p, ends_q = (p[i], p[i + 1]), (q[j], q[j + 1])
    gap = np.min([np.hypot(*(u - w).T) for u in ends_p for w in ends_q], axis=0)
    return bool(np.any(gap > 1e-9 * scale))


@dataclass(frozen=True)
class Ellipse:
    """Ellipse with centre (x, y), semi-axes (a, b) along its own axes, axis ``a`` at ``angle`` (rad)."""

    center: tuple[float, float]
    semi_axes: tuple[float, float]
    angle: float = 0.0

    def __post_init__(self):
        c = np.asarray(self.center, dtype=float) if np.ndim(self.center) == 1 else np.zeros(0)
        if c.shape != (2,) or not np.all(np.isfinite(c)):
            raise ParameterError("center", self.center, "two finite coordinates (x, y)")
        axes = np.asarray(self.semi_axes, dtype=float) if np.ndim(self.semi_axes) == 1 else np.zeros(0)
        if axes.shape != (2,) or not (axes[0] > 0 and axes[1] > 0 and np.all(np.isfinite(axes))):
            raise ParameterError("semi_axes", self.semi_axes, "two positive finite lengths")
        if not np.isfinite(self.angle):
            raise ParameterError("angle", self.angle, "a finite angle (rad)")

    def local(self, points):
        c, s = np.cos(self.angle), np.sin(self.angle)
        d = np.atleast_2d(points) - np.asarray(self.center)
        return d @ np.array([[c, -s], [s, c]])

    def boundary(self, n: int = 720) -> np.ndarray:
        t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
        a, b = self.semi_axes
        c, s = np.cos(self.angle), np.sin(self.angle)
        u, v = a * np.cos(t), b * np.sin(t)
        return np.column_stack([self.center[0] + c * u - s * v, self.center[1] + s * u + c * v])

    def signed_distance(self, points) -> np.ndarray:
        """True orthogonal distance to the boundary, positive outside, negative inside."""
        uv = self.local(points)
        if self.kind == "circle":
            return np.hypot(uv[:, 0], uv[:, 1]) - float(self.semi_axes[0])
        return ellipse_signed_distance(uv[:, 0], uv[:, 1], *self.semi_axes)

    def depth_inside(self, points) -> np.ndarray:
        """``signed_distance`` where a point lies inside (negative), +inf where it does not: what a
        search for penetration needs, without the outside points' orthogonal distances (an
        ellipse's are iterative)."""
        if self.kind == "circle":  # (its distance is closed-form)
            d = self.signed_distance(points)
            return np.where(d < 0.0, d, np.inf)
        uv = self.local(points)
        a, b = self.semi_axes
        out = np.full(len(uv), np.inf)
        inside = (uv[:, 0] / a) ** 2 + (uv[:, 1] / b) ** 2 < 1.0
        if np.any(inside):
            out[inside] = self.signed_distance(np.atleast_2d(points)[inside])
        return out

    @property
    def kind(self) -> str:
        """ "circle" (equal semi-axes to 1e-12) or "ellipse"."""
        a, b = self.semi_axes
        return "circle" if abs(a - b) <= 1e-12 * max(a, b) else "ellipse"

    @property
    def centroid(self) -> np.ndarray:
        """The centre (2,) (length)."""
        return np.asarray(self.center, dtype=float)

    def outline_local(self, sides: int = ELLIPSE_SIDES) -> np.ndarray:
        """The inscribed polygon of ``sides`` vertices (K, 2), relative to the centre (length)."""
        a, b = self.semi_axes
        t = np.linspace(0.0, 2 * np.pi, sides, endpoint=False)
        c, s = np.cos(self.angle), np.sin(self.angle)
        u, v = a * np.cos(t), b * np.sin(t)
        return np.column_stack([c * u - s * v, s * u + c * v])

    def moved(self, dx: float, dy: float, rotation: float) -> "Ellipse":
        """The ellipse moved by (dx, dy) (length) and turned by ``rotation`` (rad, counter-clockwise)
        about its centre."""
        cx, cy = self.center
        return Ellipse((cx + dx, cy + dy), self.semi_axes, self.angle + rotation)

    def extent_x(self) -> float:
        """Width along x of ``outline_local()`` (length)."""
        return float(np.ptp(self.outline_local()[:, 0]))


def ellipse_signed_distance(u, v, a, b, iterations: int = 56) -> np.ndarray:
    """Signed distance from points (u, v) in the ellipse frame to x^2/a^2 + y^2/b^2 = 1 (a, b scalars
    or arrays broadcasting with u, v), positive outside.

    Eberly's robust method: in the first quadrant with a >= b, the closest point is
    (a^2 u / (t + a^2), b^2 v / (t + b^2)) with t the root of a monotone function, found by bisection
    on a bracket that always contains it.
    """
    if np.ndim(a) == 0 and np.ndim(b) == 0:
        uu, vv = np.broadcast_arrays(np.asarray(u, dtype=float), np.asarray(v, dtype=float))
        d = ellipse_distance(np.ravel(uu).copy(), np.ravel(vv).copy(), float(a), float(b), iterations)
        return d.reshape(uu.shape)
    u, v = np.abs(np.asarray(u, dtype=float)), np.abs(np.asarray(v, dtype=float))
    a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    swap = a < b
    u, v = np.where(swap, v, u), np.where(swap, u, v)
    a, b = np.where(swap, b, a), np.where(swap, a, b)
    z0, z1 = u / a, v / b
    g = z0 * z0 + z1 * z1 - 1.0
    r0 = (a / b) ** 2
    n0 = r0 * z0
    s0 = z1 - 1.0
    s1 = np.where(g < 0.0, 0.0, np.hypot(n0, z1) - 1.0)
    lo, hi = np.minimum(s0, s1), np.maximum(s0, s1)
    with np.errstate(divide="ignore", invalid="ignore"):  # 0/0 only on the major axis inside: replaced below
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            ratio0 = n0 / (mid + r0)
            ratio1 = z1 / (mid + 1.0)
            f = ratio0 * ratio0 + ratio1 * ratio1 - 1.0
            lo = np.where(f > 0.0, mid, lo)
            hi = np.where(f > 0.0, hi, mid)
        sbar = 0.5 * (lo + hi)
        x0 = r0 * u / (sbar + r0)
        x1 = v / (sbar + 1.0)
    # On the major axis inside the ellipse (v = 0), the closest point may be off the axis.
    focal = a * a - b * b
    on_axis = (v == 0.0) & (u * a < focal)
    with np.errstate(divide="ignore", invalid="ignore"):
        x0_axis = a * a * u / focal
    x0 = np.where(on_axis, x0_axis, x0)
    x1 = np.where(on_axis, b * np.sqrt(np.clip(1.0 - (x0 / a) ** 2, 0.0, None)), x1)
    dist = np.hypot(x0 - u, x1 - v)
    return np.where(g < 0.0, -dist, dist)


def ellipse_signed_distance_near(u, v, a, b, iterations: int = 5) -> np.ndarray:
    """Signed distance for points close to the ellipse (within a fraction of its smaller radius of
    curvature): Newton's method on the parametric angle of the closest point, from the scaled angle.
    Quadratically convergent there; ``ellipse_signed_distance`` is the robust version for any point."""
    u, v = np.asarray(u, dtype=float), np.asarray(v, dtype=float)
    a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    phi = np.arctan2(a * v, b * u)
    e = a * a - b * b
    for _ in range(iterations):
        c, s = np.cos(phi), np.sin(phi)
        f = e * s * c - u * a * s + v * b * c
        df = e * (c * c - s * s) - u * a * c - v * b * s
        phi = phi - f / np.where(np.abs(df) > 1e-300, df, 1e-300)
    dist = np.hypot(a * np.cos(phi) - u, b * np.sin(phi) - v)
    inside = (u / a) ** 2 + (v / b) ** 2 < 1.0
    return np.where(inside, -dist, dist)


@dataclass(frozen=True)
class Polygon:
    """A convex or simple polygon object with vertices (K, 2) in counter-clockwise or clockwise order."""

    vertices: np.ndarray

    def __post_init__(self):
        try:
            v = np.asarray(self.vertices, dtype=float)
        except (TypeError, ValueError):
            v = np.zeros(0)
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3 or not np.all(np.isfinite(v)):
            raise ParameterError("vertices", self.vertices, "(K, 2) finite vertices, K >= 3")

    def boundary(self, n: int = 0) -> np.ndarray:
        return np.asarray(self.vertices, dtype=float)

    def signed_distance(self, points) -> np.ndarray:
        closed = np.vstack([self.vertices, self.vertices[:1]])
        return polyline_signed_distance(points, closed)

    def depth_inside(self, points) -> np.ndarray:
        """``signed_distance`` where a point lies inside (negative), +inf where it does not
        (``Ellipse.depth_inside``'s counterpart)."""
        d = self.signed_distance(points)
        return np.where(d < 0.0, d, np.inf)

    @property
    def centroid(self) -> np.ndarray:
        """Area centroid (2,) (length)."""
        v = np.asarray(self.vertices, dtype=float)
        x, y = v[:, 0], v[:, 1]
        xn, yn = np.roll(x, -1), np.roll(y, -1)
        c = x * yn - xn * y
        return np.array([np.sum((x + xn) * c), np.sum((y + yn) * c)]) / (3.0 * np.sum(c))

    @property
    def kind(self) -> str:
        """ "triangle", "rectangle" (four right angles to 1e-9) or "polygon"."""
        v = np.asarray(self.vertices, dtype=float)
        if len(v) == 3:
            return "triangle"
        if len(v) == 4:
            e = np.roll(v, -1, axis=0) - v
            if np.all(np.abs(np.sum(e * np.roll(e, -1, axis=0), axis=1)) <= 1e-9 * np.sum(e * e, axis=1)):
                return "rectangle"
        return "polygon"

    def outline_local(self, sides: int | None = None) -> np.ndarray:
        """The vertices (K, 2) relative to the centroid (length); ``sides`` is ignored (the
        signature of ``Ellipse.outline_local``)."""
        return np.asarray(self.vertices, dtype=float) - self.centroid

    def moved(self, dx: float, dy: float, rotation: float) -> "Polygon":
        """The polygon moved by (dx, dy) (length) and turned by ``rotation`` (rad, counter-clockwise)
        about its centroid."""
        c, s = np.cos(rotation), np.sin(rotation)
        rot = np.array([[c, -s], [s, c]])
        return Polygon(self.outline_local() @ rot.T + self.centroid + np.array([dx, dy]))

    def extent_x(self) -> float:
        """Width along x (length)."""
        return float(np.ptp(self.outline_local()[:, 0]))

    def is_convex(self) -> bool:
        """Whether the vertices form a strictly convex polygon (K >= 3, finite, turning one way)."""
        v = np.asarray(self.vertices, dtype=float)
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3 or not np.all(np.isfinite(v)):
            return False
        e0 = np.roll(v, -1, axis=0) - v
        e1 = np.roll(v, -2, axis=0) - np.roll(v, -1, axis=0)
        cross = e0[:, 0] * e1[:, 1] - e0[:, 1] * e1[:, 0]
        return bool(np.all(cross > 0) or np.all(cross < 0))


def polyline_signed_distance(points, closed) -> np.ndarray:
    """Distance from points (M, 2) to the closed polyline (K, 2) (first = last vertex); negative inside."""
    p = np.atleast_2d(points)[:, None, :]
    a, b = closed[None, :-1, :], closed[None, 1:, :]
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, axis=2) / np.maximum(np.sum(ab * ab, axis=2), 1e-300), 0.0, 1.0)
    d = np.min(np.hypot(*(p - (a + t[..., None] * ab)).transpose(2, 0, 1)), axis=1)
    inside = inside_polygon(np.atleast_2d(points), closed)
    return np.where(inside, -d, d)


@dataclass(frozen=True)
class ContactMeasure(ReadOnlyArrays):
    """Contact between an object and both finger surfaces.

    contact_length: total (length). contact_lengths: (upper, lower). contact_intervals: per finger a
    list of (s_start, s_end) in the surface's parameter. min_clearance: least signed distance of any
    surface point to the object (negative: penetration). clearances: per finger, the signed distance
    of every sample (read-only, for plots). penetrates: min_clearance < -delta_p.
    """

    contact_length: float
    contact_lengths: tuple[float, float]
    contact_intervals: tuple[list, list]
    min_clearance: float
    clearances: tuple[np.ndarray, np.ndarray]
    penetrates: bool
    delta_c: float
    delta_p: float

    def __post_init__(self):
        freeze_arrays(self)


class HasContact:
    """A result that holds the ``ContactMeasure`` of its object as ``contact`` (None: no object)
    and reads its contact numbers from it, instead of keeping copies."""

    contact: ContactMeasure | None

    @property
    def contact_length(self) -> float:
        """Total contact length of both fingers (length; 0 without an object)."""
        return 0.0 if self.contact is None else self.contact.contact_length

    @property
    def contact_lengths(self) -> tuple[float, float]:
        """Contact length of the (upper, lower) finger (length)."""
        return (0.0, 0.0) if self.contact is None else self.contact.contact_lengths

    @property
    def contact_intervals(self) -> tuple[list, list]:
        """Per finger, the (s_start, s_end) pairs in contact (surface parameter, length)."""
        return ([], []) if self.contact is None else self.contact.contact_intervals

    @property
    def min_clearance(self) -> float:
        """Least signed distance of a surface point to the object (length; inf without an object)."""
        return float("inf") if self.contact is None else self.contact.min_clearance


class FittedContact(HasContact, ReadOnlyArrays):
    """A fit's contact: its ``ContactMeasure`` and the tolerances it was measured with; the fit's
    arrays are read-only."""

    contact: ContactMeasure

    def __post_init__(self):
        freeze_arrays(self)

    @property
    def delta_c(self) -> float:
        """Contact tolerance (length)."""
        return self.contact.delta_c

    @property
    def delta_p(self) -> float:
        """Penetration tolerance (length)."""
        return self.contact.delta_p


def contact_on_surface(surface: Surface, d: np.ndarray, delta_c: float):
    """Contact length and intervals of one surface whose samples are at signed distances ``d``."""
    g = delta_c - np.abs(d)
    g0, g1 = g[:-1], g[1:]
    seg = np.diff(surface.arc)
    frac = np.where(
        (g0 >= 0) & (g1 >= 0),
        1.0,
        np.where((g0 < 0) & (g1 < 0), 0.0, np.maximum(g0, g1) / np.maximum(np.abs(g0 - g1), 1e-300)),
    )
    length = float(np.sum(frac * seg))
    intervals = []
    inside = g >= 0
    if inside.any():
        edges = np.flatnonzero(np.diff(inside.astype(int)))
        starts: list[int] = [0] if inside[0] else []
        ends: list[int] = []
        for e in edges:
            (starts if not inside[e] else ends).append(int(e))
        if inside[-1]:
            ends.append(len(g) - 1)

        def cross(i):
            return surface.s[i] + (surface.s[i + 1] - surface.s[i]) * g[i] / (g[i] - g[i + 1])

        for st, en in zip(starts, ends):
            s_start = surface.s[0] if st == 0 and inside[0] else cross(st)
            s_end = surface.s[-1] if en == len(g) - 1 and inside[-1] else cross(en)
            intervals.append((float(s_start), float(s_end)))
    return length, intervals


def tolerances(upper, surfaces, delta_c=None, delta_p=None, length_scale=None):
    """(length scale, delta_c, delta_p): the finger length of a BendLine (else ``length_scale`` or
    the longer surface polyline) and the tolerances, defaulting to DELTA_C and DELTA_P times it."""
    if length_scale is None:
        length_scale = upper.length if isinstance(upper, BendLine) else max(s.arc[-1] for s in surfaces)
    delta_c = DELTA_C * length_scale if delta_c is None else float(delta_c)
    delta_p = DELTA_P * length_scale if delta_p is None else float(delta_p)
    if not delta_c > 0:
        raise ParameterError("delta_c", delta_c, "> 0")
    if not delta_p >= 0:
        raise ParameterError("delta_p", delta_p, ">= 0")
    return length_scale, delta_c, delta_p


def measure_contact(
    shape, upper, lower, delta_c: float | None = None, delta_p: float | None = None, length_scale: float | None = None
) -> ContactMeasure:
    """Contact of ``shape`` (an Ellipse, a Polygon, or a closed (M, 2) boundary array) with both
    finger surfaces (BendLines, offset by t/2, or plain (N, 2) arrays used as given).

    ``delta_c``, ``delta_p`` default to DELTA_C and DELTA_P times the finger length (see
    ``tolerances``)."""
    up, lo = (upper, lower) if isinstance(upper, Surface) else finger_surfaces(upper, lower)
    _, delta_c, delta_p = tolerances(upper, (up, lo), delta_c, delta_p, length_scale)
    if isinstance(shape, np.ndarray) or isinstance(shape, (list, tuple)):
        b = np.asarray(shape, dtype=float)
        if b.ndim != 2 or b.shape[1] != 2 or len(b) < 3:
            raise ParameterError("shape", np.shape(b), "an (M, 2) closed boundary with M >= 3")
        closed = b if np.allclose(b[0], b[-1]) else np.vstack([b, b[:1]])
        dist = lambda pts: polyline_signed_distance(pts, closed)  # noqa: E731
    else:
        dist = shape.signed_distance
    du, dl = dist(up.points), dist(lo.points)
    lu, iu = contact_on_surface(up, du, delta_c)
    ll, il = contact_on_surface(lo, dl, delta_c)
    m = float(min(du.min(), dl.min()))
    return ContactMeasure(lu + ll, (lu, ll), (iu, il), m, (du, dl), m < -delta_p, delta_c, delta_p)
