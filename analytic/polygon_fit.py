"""Rectangles held by reinforced fingers (thesis sections 5.2-5.3).

Primary lines L1 (upper finger) and L3 (lower finger) are least-squares lines ``y = m x + b``
(eq. 29-31) through the contact surface over a reinforced segment (``approach="segments"``) or over
a longer range around it (``approach="range"``, the thesis's second approach). Their slopes are
checked against the reinforced segment's within ``slope_tol`` (0.1%). The rectangle's long sides lie
on the two lines, along their common direction (their mean; the axis for the symmetric grip, where
the lines are mirror images); the secondary lines L2, L4 are orthogonal through the ends.
First approach: each end moves outward from the middle of the facing segments as far as both of its
corners stay in the gripping zone and at least ``corner_clearance`` from the fingers away from their
segments (the thesis's "increase until a corner is about to touch"; a corner on the flush segment is
where the side lies). Second approach: each end moves inward from the end of the range until both
corners are in the zone and that far from any part of the fingers ("reduce while a corner is out").
The ends are scanned, then pinned by bisection, alternately until both hold (they interact through
the sides). A long side is moved inwards where its finger's surface bulges across it, so that the
rectangle never penetrates. Where no rectangle meets these rules (tilted segments in a symmetric
grip), a ParameterError says so.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .contact import (
    ContactMeasure,
    FittedContact,
    Polygon,
    check_zone,
    finger_surfaces,
    inside_polygon,
    measure_contact,
    tolerances,
)
from .errors import ParameterError, require_finite
from .rod import BendLine

GRIPS = ("transposed", "symmetric", "parallel")
SCAN = 200
"""Positions scanned along each end's path before the bisection that pins the end down."""
APPROACHES = ("segments", "range")


@dataclass(frozen=True)
class RectangleFit(FittedContact):
    """A fitted rectangle and its contact with the fingers.

    corners: (4, 2), counter-clockwise from the upper side's first end. center, width (along the
    primary lines), height (across), angle (rad, of the primary direction). contact: the
    ``ContactMeasure`` (contact_length (total), contact_lengths (upper, lower), contact_intervals,
    min_clearance, delta_c and delta_p read it); arrays are read-only. corner_clearances (each
    corner's least distance to a finger surface), slopes (L1, L3, upper segment, lower segment) and
    slopes_within_tol, history (the end searches).
    """

    corners: np.ndarray
    center: tuple[float, float]
    width: float
    height: float
    angle: float
    contact: ContactMeasure
    corner_clearances: np.ndarray
    slopes: dict
    slopes_within_tol: bool
    grip: str
    approach: str
    history: list = field(default_factory=list, repr=False)

    @property
    def boundary(self) -> np.ndarray:
        return self.corners

    @property
    def geometry(self) -> Polygon:
        return Polygon(self.corners)

    shape = "rectangle"

    def to_dict(self) -> dict:
        return {
            "shape": "rectangle",
            "grip": self.grip,
            "approach": self.approach,
            "corners": self.corners.tolist(),
            "center": list(self.center),
            "width": self.width,
            "height": self.height,
            "angle": self.angle,
            "contact_length": self.contact_length,
            "contact_lengths": list(self.contact_lengths),
            "contact_intervals": [list(map(list, iv)) for iv in self.contact_intervals],
            "min_clearance": self.min_clearance,
            "corner_clearances": self.corner_clearances.tolist(),
            "slopes": self.slopes,
            "slopes_within_tol": self.slopes_within_tol,
        }


def _segment_for(bend: BendLine, index):
    """The reinforced segment of ``bend`` used for the primary line: ``index`` or, by default, the one
    whose middle lies farthest from the x axis (the middle of the lens)."""
    segs = bend.finger.reinforcements
    if not segs:
        return None
    if index is not None:
        if not 0 <= index < len(segs):
            raise ParameterError("segments", index, f"an index below {len(segs)}")
        return segs[index]
    mids = [abs(bend.at(0.5 * (r.start + r.end) * bend.length).y) for r in segs]
    return segs[int(np.argmax(mids))]


def _line_fit(points):
    """Eq. 29-31: least-squares y = m x + b."""
    X = np.column_stack([points[:, 0], np.ones(len(points))])
    (m, b), *_ = np.linalg.lstsq(X, points[:, 1], rcond=None)
    return float(m), float(b)


def fit_rectangle(
    upper: BendLine,
    lower: BendLine,
    grip: str = "transposed",
    approach: str = "segments",
    segments=(None, None),
    range_extension: float = 0.5,
    corner_clearance: float | None = None,
    slope_tol: float = 1e-3,
    delta_c: float | None = None,
    delta_p: float | None = None,
) -> RectangleFit:
    """The rectangle held between the reinforced segments of two fingers (thesis 5.3).

    grip: "transposed" (fig. 5.1), "symmetric" (fig. 5.2) or "parallel" (fig. 5.3). approach:
    "segments" (primary lines from the reinforced segments, then grow) or "range" (from the segment
    extended by ``range_extension`` of its length at each end, then shrink). segments: reinforced
    segment index per finger (default: the middle of the lens). corner_clearance: least distance of a
    corner to a finger (default 2 delta_c). slope_tol: relative slope tolerance against the
    reinforced segment (0.1%).
    """
    if grip not in GRIPS:
        raise ParameterError("grip", grip, f"one of {GRIPS}")
    if approach not in APPROACHES:
        raise ParameterError("approach", approach, f"one of {APPROACHES}")
    if not (isinstance(upper, BendLine) and isinstance(lower, BendLine)):
        raise ParameterError("upper/lower", type(upper).__name__, "BendLines (the reinforced segments are needed)")
    up, lo = finger_surfaces(upper, lower)
    _, delta_c, delta_p = tolerances(upper, (up, lo), delta_c, delta_p)
    clearance = 2.0 * delta_c if corner_clearance is None else require_finite("corner_clearance", corner_clearance)
    if clearance < 0:
        raise ParameterError("corner_clearance", clearance, ">= 0")
    ext = require_finite("range_extension", range_extension)
    if ext < 0:
        raise ParameterError("range_extension", ext, ">= 0")
    zone = check_zone(up, lo)

    fits = []
    for name, bend, surf, idx in (("upper", upper, up, segments[0]), ("lower", lower, lo, segments[1])):
        seg = _segment_for(bend, idx)
        if seg is None:
            raise ParameterError(
                f"{name}.finger.reinforcements",
                (),
                "at least one reinforced segment for a rectangle fit (thesis 5.3 uses the reinforced segments)",
            )
        a, b = seg.start * bend.length, seg.end * bend.length
        if approach == "range":
            grow = ext * (b - a)
            a, b = max(0.0, a - grow), min(bend.length, b + grow)
        pts = surf.points[(surf.s >= a) & (surf.s <= b)]
        flush = (surf.s >= seg.start * bend.length) & (surf.s <= seg.end * bend.length)
        m, c = _line_fit(pts)
        p0, p1 = bend.at(seg.start * bend.length), bend.at(seg.end * bend.length)
        m_es = (p1.y - p0.y) / (p1.x - p0.x)
        # Corners must keep clear of the fingers; with sides flush on the segments (first approach)
        # the segment itself is where the side lies, so only the rest of the finger counts.
        fits.append(
            {
                "m": m,
                "b": c,
                "m_es": float(m_es),
                "points": pts,
                "surface": surf,
                "rest": surf.points[~flush] if approach == "segments" else surf.points,
            }
        )
    slopes = {
        "L1": fits[0]["m"],
        "L3": fits[1]["m"],
        "upper_segment": fits[0]["m_es"],
        "lower_segment": fits[1]["m_es"],
    }
    within = all(abs(f["m"] - f["m_es"]) <= slope_tol * max(abs(f["m_es"]), 1.0) for f in fits)

    if grip == "symmetric":
        angle = 0.0
    else:
        angle = 0.5 * (np.arctan(fits[0]["m"]) + np.arctan(fits[1]["m"]))
    u = np.array([np.cos(angle), np.sin(angle)])
    n = np.array([-u[1], u[0]])
    h_up = float(np.mean(fits[0]["points"] @ n))
    h_lo = float(np.mean(fits[1]["points"] @ n))
    if h_up <= h_lo:
        raise ParameterError("upper/lower", "primary lines", "the upper finger's line above the lower one's")
    t_up, t_lo = fits[0]["points"] @ u, fits[1]["points"] @ u
    start = (max(t_up.min(), t_lo.min()), min(t_up.max(), t_lo.max()))
    if not start[0] < start[1]:
        raise ParameterError("segments", segments, "reinforced segments that face each other across the zone")

    def sides(t0, t1):
        """Side offsets moved inward where a surface crosses them between t0 and t1."""
        hu, hl = h_up, h_lo
        for surf, sign in ((up, 1.0), (lo, -1.0)):
            t = surf.points @ u
            inside = (t >= t0) & (t <= t1)
            if inside.any():
                h = surf.points[inside] @ n
                if sign > 0:
                    hu = min(hu, float(h.min()))
                else:
                    hl = max(hl, float(h.max()))
        return hu, hl

    def corners(t0, t1):
        hu, hl = sides(t0, t1)
        return np.array([t0 * u + hu * n, t0 * u + hl * n, t1 * u + hl * n, t1 * u + hu * n]), hu, hl

    def end_ok(t0, t1, which):
        c, hu, hl = corners(t0, t1)
        if hu - hl <= 0:
            return False
        pair = c[:2] if which == 0 else c[2:]
        # The corners lie on the fingers' surfaces where the sides are flush: test them for being in
        # the zone a hair (10 delta_p) inside the rectangle.
        mid = 0.5 * (hu + hl)
        probe = pair - np.sign((pair @ n) - mid)[:, None] * (10.0 * delta_p) * n
        if not np.all(inside_polygon(probe, zone)):
            return False
        return _corner_gap(pair).min() >= clearance

    def _corner_gap(pts):
        """Least distance of each point to the fingers away from their reinforced segments (a corner
        on the flush segment itself is where the side lies, not a corner pressing into a finger)."""
        rest = np.vstack([f["rest"] for f in fits])
        return np.min(np.hypot(pts[:, None, 0] - rest[None, :, 0], pts[:, None, 1] - rest[None, :, 1]), axis=1)

    history: list[dict] = []
    t0, t1 = start
    span = float(np.ptp(np.vstack([up.points, lo.points]) @ u))
    # The ends interact through the sides (a longer rectangle may have to sit lower where a finger
    # curves in), so the two end searches alternate until both ends hold.
    for which in (0, 1, 0, 1, 0, 1):
        if len(history) >= 2 and end_ok(t0, t1, 0) and end_ok(t0, t1, 1):
            break
        sign = -1.0 if which == 0 else 1.0
        end = t0 if which == 0 else t1

        def ok(t):
            return end_ok(t, t1, 0) if which == 0 else end_ok(t0, t, 1)

        if approach == "segments":
            # Outward from the middle of the facing segments, as far as both corners of this end stay
            # in the zone and clear of the fingers ("increase until a corner is about to touch").
            ts = 0.5 * (start[0] + start[1]) + sign * np.linspace(0.0, span, SCAN)
        else:
            # Inward from the end of the range until both corners are in the zone and clear ("reduce
            # the length while a corner is out of the gripper bend lines").
            ts = end - sign * np.linspace(0.0, 0.5 * (start[1] - start[0]), SCAN)
        valid = np.array([ok(x) for x in ts])
        if not valid.any():
            raise ParameterError(
                "upper/lower",
                "no rectangle",
                f"a gripping zone that holds a rectangle between the primary lines with corner clearance {clearance:g}",
            )
        k = int(np.argmax(valid))
        if approach == "segments":
            while k + 1 < len(ts) and valid[k + 1]:
                k += 1
            good, bad = ts[k], (ts[k + 1] if k + 1 < len(ts) else None)
        else:
            good, bad = ts[k], (ts[k - 1] if k > 0 else None)
        if bad is not None:
            for _ in range(50):
                mid = 0.5 * (good + bad)
                if ok(mid):
                    good = mid
                else:
                    bad = mid
        if which == 0:
            t0 = float(good)
        else:
            t1 = float(good)
        history.append(
            {
                "end": "first" if which == 0 else "second",
                "approach": approach,
                "t": float(good),
                "moved": float(sign * (good - end)),
            }
        )
    if not end_ok(t0, t1, 0) or not end_ok(t0, t1, 1):
        raise ParameterError(
            "upper/lower",
            "no rectangle",
            f"a gripping zone that holds a rectangle between the segments with corner clearance {clearance:g}",
        )
    c, hu, hl = corners(t0, t1)
    m = measure_contact(Polygon(c), up, lo, delta_c, delta_p)
    if m.penetrates:
        raise ParameterError(
            "upper/lower",
            f"min clearance {m.min_clearance:.3g}",
            f"a rectangle without penetration beyond delta_p = {delta_p:g}",
        )
    corner_gap = _corner_gap(c)
    center = c.mean(axis=0)
    return RectangleFit(
        c,
        (float(center[0]), float(center[1])),
        float(t1 - t0),
        float(hu - hl),
        float(angle),
        m,
        corner_gap,
        slopes,
        bool(within),
        grip,
        approach,
        history,
    )


@dataclass(frozen=True)
class TriangleFit(FittedContact):
    """A fitted triangle: vertices (3, 2) (V0 where the lines L1 and L2 meet, V1 on L1, V2 on L2;
    read-only), centroid (eq. 32), contact: the ``ContactMeasure`` (contact_length, contact_lengths
    (upper, lower), contact_intervals, min_clearance, delta_c, delta_p read it), slopes (L1, L2 and
    the segments'), segments (the reinforced segment index used on each finger), history (every
    pair of segments tried)."""

    vertices: np.ndarray
    centroid: tuple[float, float]
    contact: ContactMeasure
    slopes: dict
    segments: tuple[int, int]
    history: list = field(default_factory=list, repr=False)

    shape = "triangle"

    @property
    def boundary(self) -> np.ndarray:
        return self.vertices

    @property
    def geometry(self) -> Polygon:
        return Polygon(self.vertices)

    def to_dict(self) -> dict:
        return {
            "shape": "triangle",
            "vertices": self.vertices.tolist(),
            "centroid": list(self.centroid),
            "contact_length": self.contact_length,
            "contact_lengths": list(self.contact_lengths),
            "contact_intervals": [list(map(list, iv)) for iv in self.contact_intervals],
            "min_clearance": self.min_clearance,
            "slopes": self.slopes,
            "segments": list(self.segments),
        }


def _intersect(p, d, q, e):
    """Intersection of the lines p + t d and q + s e, or None when parallel."""
    den = d[0] * e[1] - d[1] * e[0]
    if abs(den) < 1e-12:
        return None
    t = ((q[0] - p[0]) * e[1] - (q[1] - p[1]) * e[0]) / den
    return p + t * d


def _far_vertex(v0, line, clearance, zone, tries: int = 200):
    """The far vertex of a side on ``line`` from ``v0``: the projection of the segment's farthest
    surface point onto the line, a clearance short of it, moved towards ``v0`` until it lies in the
    zone (a curved segment's end can lie inside its own line); None when no point does."""
    t = (line["points"] - v0) @ line["dir"]
    k = int(np.argmax(np.abs(t)))
    length = abs(t[k]) - clearance
    sign = 1.0 if t[k] > 0 else -1.0
    for f in np.linspace(1.0, 0.0, tries, endpoint=False):
        v = v0 + sign * f * length * line["dir"]
        if inside_polygon(v[None, :], zone)[0]:
            return v
    return None


def fit_triangle(
    upper: BendLine,
    lower: BendLine,
    segments=(None, None),
    corner_clearance: float | None = None,
    delta_c: float | None = None,
    delta_p: float | None = None,
) -> TriangleFit:
    """The triangle of thesis 5.4 (fig. 5.8-5.9): side L1 along a reinforced segment of the upper
    finger, side L2 along a straight (reinforced) segment of the lower finger, both least-squares lines
    (eq. 29) moved onto the zone side of their segments' points; V0 where they meet, V1 and V2 on
    those lines a corner clearance short of the segments' far ends (nearer V0 where a curved
    segment's end would leave the zone).
    Every pair of segments is tried (or the given ones); the triangle in the zone that crosses no
    finger and has the most contact is returned."""
    if not (isinstance(upper, BendLine) and isinstance(lower, BendLine)):
        raise ParameterError("upper/lower", type(upper).__name__, "BendLines (the reinforced segments are needed)")
    up, lo = finger_surfaces(upper, lower)
    _, delta_c, delta_p = tolerances(upper, (up, lo), delta_c, delta_p)
    clearance = 2.0 * delta_c if corner_clearance is None else require_finite("corner_clearance", corner_clearance)
    if clearance < 0:
        raise ParameterError("corner_clearance", clearance, ">= 0")
    zone = check_zone(up, lo)
    lines = []
    for name, bend, surf, other, idx in (("upper", upper, up, lo, segments[0]), ("lower", lower, lo, up, segments[1])):
        segs = bend.finger.reinforcements
        if not segs:
            raise ParameterError(
                f"{name}.finger.reinforcements",
                (),
                "at least one reinforced segment for a triangle fit (thesis 5.4: L1, L2 lie on straight segments)",
            )
        chosen = range(len(segs)) if idx is None else [idx]
        found = []
        for i in chosen:
            if not 0 <= i < len(segs):
                raise ParameterError("segments", idx, f"an index below {len(segs)}")
            r = segs[i]
            pts = surf.points[(surf.s >= r.start * bend.length) & (surf.s <= r.end * bend.length)]
            d = pts[-1] - pts[0]
            d = d / np.hypot(*d)
            m, _ = _line_fit(pts)
            # The side is the segment's supporting line on the zone side: the least-squares line
            # moved towards the zone until no point of a (slightly curved) segment lies beyond it.
            centre = pts.mean(axis=0)
            normal = np.array([-d[1], d[0]])
            if np.dot(other.points.mean(axis=0) - centre, normal) < 0:
                normal = -normal
            centre = centre + max(0.0, float(np.max((pts - centre) @ normal))) * normal
            found.append({"index": i, "points": pts, "dir": d, "m": m, "centre": centre})
        lines.append(found)
    history, best = [], None
    for a in lines[0]:
        for b in lines[1]:
            v0 = _intersect(a["centre"], a["dir"], b["centre"], b["dir"])
            entry: dict[str, object] = {"segments": [a["index"], b["index"]]}
            if v0 is None:
                history.append({**entry, "rejected": "parallel lines"})
                continue
            if not inside_polygon(v0[None, :], zone)[0]:
                history.append({**entry, "rejected": "the lines meet outside the gripping zone"})
                continue
            verts = [_far_vertex(v0, ln, clearance, zone) for ln in (a, b)]
            if verts[0] is None or verts[1] is None:
                history.append({**entry, "rejected": "no side along the segment fits inside the gripping zone"})
                continue
            tri = np.array([v0, verts[0], verts[1]])
            m = measure_contact(Polygon(tri), up, lo, delta_c, delta_p)
            entry.update(contact_length=m.contact_length, min_clearance=m.min_clearance)
            if m.penetrates:
                history.append({**entry, "rejected": "crosses a finger"})
                continue
            history.append(entry)
            if best is None or m.contact_length > best[1].contact_length:
                best = (tri, m, a, b)
    if best is None:
        tried = "; ".join(f"segments {h['segments']}: {h['rejected']}" for h in history)
        raise ParameterError(
            "upper/lower",
            "no triangle",
            "reinforced segments whose lines meet inside the zone "
            f"and bound a triangle that crosses no finger (tried {tried})",
        )
    tri, m, a, b = best
    G = tri.mean(axis=0)
    slopes = {"L1": a["m"], "L2": b["m"]}
    return TriangleFit(
        tri,
        (float(G[0]), float(G[1])),
        m,
        slopes,
        (a["index"], b["index"]),
        history,
    )
