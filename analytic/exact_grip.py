"""The exact grip: contact arcs and point contacts as unknowns of the fingers' boundary-value
problem (issue 12), not a discretised energy minimisation.

Each finger is a chain from its base support to its drive support: free pieces, on which the
internal force Q is constant and the rod equations of ``rod.py`` hold (theta' = M / EI(s),
M' = Qx sin(theta) - Qy cos(theta), x' = cos(theta), y' = sin(theta)), joined by contact items
along the object's outline offset by t/2 (the curve the centreline follows when the surface touches):

- a point contact (``"point"``): the centreline on the offset curve and tangent to it at one s; a
  force F >= 0 along the object's outward normal makes Q jump by -F n.
- a contact arc (``"arc"``): on [s_a, s_b] the centreline follows the offset curve, so theta' is its
  curvature kappa, M = EI kappa, the shear V = Q . n_left = -EI kappa', the tension T = Q . t obeys
  T' = kappa V (T = T_a - EI (kappa^2 - kappa_a^2) / 2) and the pressure is
  p = -side (T kappa + V') >= 0 (a circle: V = 0, p = T / R_c). Its ends carry point forces F_a,
  F_b. On a flat side (kappa = 0) M = 0 along the arc: the rod lies straight on it and only the ends
  press. A curved arc cannot cross a stiffness edge (M = EI kappa would jump: a concentrated
  moment that a frictionless contact cannot give).
- a corner contact (``"corner"``): the finger's surface on a polygon's vertex; the force is normal
  to the finger's surface.

Unknowns per finger: the base's (M(0), Qx, Qy) (clamped; a pinned base: theta(0) instead of M(0)),
then per item (s, sigma, F) for a point, (s_a, sigma_a, sigma_b, F_b) for an arc, (s, F) for a corner
(sigma: the outline's parameter). Conditions: each item's position and tangent (an arc also its
entry moment M = EI kappa), and the drive's position and angle. With the object free, its pose
(x, y and, unless it is a circle, its angle) joins them with the object's balance. One Newton
system (finite-difference Jacobian, backtracking) over both fingers and the pose; the free pieces
are solved spectrally (Chebyshev collocation on parts over which the rod turns by a few radians,
1.4e-14 from a refined reference; their first integral M^2 / 2 EI + Q . t kept to the same).

An active-set loop starts from the load condition's bend lines at the grip stroke (one point where
each finger would penetrate the object) and, after every solve, mends the first condition that
fails: a pulling point force drops the point; an arc with a pulling end force or negative pressure
becomes a point; a point contact where the rod would curve into the object (side * M / EI + k < 0)
becomes an arc; a point on a polygon side beyond its end becomes a corner contact; a free piece
penetrating adds a contact at the deepest place, or at the polygon's vertices that lie past the
finger's surface there (a stiff segment lying over a side's ends touches its corners). It returns
only an admissible answer (gaps >= 0 densely, pressures and point forces >= 0, object balance or
the holder's force) and raises ConvergenceError naming the last contact set and what it violated
otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .chebyshev import antiderivative_matrix, lobatto
from .compiled import (
    ARC,
    CORNER,
    POINT,
    finger_chain,
    free_tangent,
    integrate_free,
    integrate_parts,
    sample_free,
    sample_parts,
    system_residual_jacobian,
)
from .contact import ContactMeasure, Ellipse, HasContact, Polygon, Surface, measure_contact, signed_area
from .errors import ConvergenceError, ParameterError
from .frozen import ReadOnlyArrays, freeze_arrays
from .gripper import GripperConfig, bend_lines
from .rod import BendLine

SPECTRAL_NODES = 20
"""Chebyshev-Lobatto nodes per part of a free piece."""
SPECTRAL_REACH = 12.0
"""Most turning of the rod (rad, estimated from a part's end moment and force) per part of a free
piece: at 20 nodes the parts agree with a 40-node, 0.375-rad reference to 1.4e-14 (tests)."""
SPECTRAL_TOL = 1e-9
"""A part's Newton iteration ends after a step in theta below this (relative): it converges
quadratically, so what is left is of the order of its square."""
SPECTRAL_NEWTON_MAX = 30
"""Newton iterations of one part before its column is reported NaN."""
SPECTRAL_PARTS_MAX = 64
"""A free piece that would turn by more than SPECTRAL_REACH times this (a wild iterate of the grip,
no finger) comes back NaN."""
NEWTON_TOL = 1e-12
"""Newton stops when the largest residual (positions in L, angles, moments in EI / L, forces in
EI / L^2) is below this."""
NEWTON_FLOOR = 1e-9
"""Below this largest residual (times the largest unknown where that exceeds 1: round-off grows
with the forces), a Newton step that no longer halves the residual has reached the integration's
round-off floor and ends the iteration (the answer then carries that residual)."""
NEWTON_FLOOR_MAX = 1e-6
"""The round-off floor's bound whatever the unknowns (a wild iterate's huge ones must not make a
large residual look like round-off)."""
NEWTON_MAX = 30
"""Newton iterations per contact set."""
NEWTON_STALL = 6
"""Newton gives up on a contact set whose residual's 2-norm has not fallen below half its least
value before the last this many iterations (a set with no solution near the start oscillates
there until NEWTON_MAX; the continuation then halves its step, or the active set changes)."""
NEWTON_GROWTH = 4.0
"""A full Newton step is taken while it leaves the residual's 2-norm below this factor times the last."""
MONOTONE_GROWTH = 100.0
"""A step that raises the residual's 2-norm by more than NEWTON_GROWTH (but less than this) is
still taken where it passes the natural monotonicity test (``_System._monotone``)."""
FD_STEP = 1e-7
"""Relative finite-difference step of the Jacobian."""
ACTIVE_SET_MAX = 24
"""Contact sets tried before the solver gives up."""
GAP_TOL = 1e-9
"""Penetration (in L) below which a free piece counts as clear of the object."""
FORCE_TOL = 1e-9
"""Point forces and arc pressures (in EI / L^2) above -FORCE_TOL count as non-negative."""
CURVATURE_TOL = 1e-9
"""A point contact is admissible while side * M / EI + k_c > -CURVATURE_TOL (in 1 / L)."""
GAP_SAMPLES_PER_L = 4000
"""Samples per finger length of the free pieces' surfaces for the gap check and the contact measure."""
LEAST_GAP_REFINE = 65
"""Samples between the neighbours of the least gap's coarse sample, where it is refined."""
COARSE_GAP_SAMPLES_PER_L = 1000
"""The same on the continuation's strokes before the answer (the grip stroke's, or a free object's
release from its spring there): their contact sets only lead the way (a penetration too shallow to
show at this density is found by the answer's check, whose contact measure takes
GAP_SAMPLES_PER_L too)."""
RELEASE_SPRINGS = (100.0, 10.0, 1.0, 0.1, 0.0)
"""A free object is led along the stroke on a spring of 10 x the first of these to its placed pose
(EI / L^3 per L, EI / L^2 per rad), then released through these at the grip stroke: the path stays
well posed where a frictionless object touched at one point per finger would slide."""
CONTINUATION_STROKES = (0.25, 0.5, 0.75, 1.0)
"""The continuation from where the object is first touched to the grip stroke first tries the
whole way at once, with halved steps where that fails (the steps after keep the halved length);
where that fails too, these strokes (fractions of the way; each solve starts from the last)."""
CONTINUATION_HALVINGS = 4
"""Times a continuation's stroke is halved towards the last one solved when its contact sets fail,
before the continuation gives up."""
DESCENT_SPRING = 4.0
"""The spring that lets an unstable free object settle into a stable state is this many times as
stiff as its unstable mode."""
DESCENT_STEP = 0.05
"""Step of the held poses along the unstable mode (L, or rad for a turn)."""
DESCENTS = 4
"""Unstable equilibria passed on the way before the search for a stable state gives up."""
DESCENT_STEPS = 30
"""Anchor steps before the search for a stable state gives up (the unstable equilibrium is then
returned, with ``admissibility.stable`` False)."""
NATURAL_DEGREE = 96
"""Degree of the Chebyshev series that carries a natural moment along a finger."""
NATURAL_STEPS = 2
"""Continuation steps from one natural moment of the fingers to the next (``NaturalMomentGrips``)."""
SLIDE_HALVINGS = 10
"""Times a pull-out step of the exact grip is cut in half where its contact sets fail (down to
1/1024 of the step). A strip pulled tight between two corners amplifies a change at a free piece's
start by about e^(l sqrt(T/EI)), so Newton's reach from the last substep shrinks as the tension
grows: the element-D rectangle's pull (500-900 EI/L^2) needs substeps of a few um past 7 mm, and
with 6 halvings (15 um) its path stopped there, at half the force that counts as a jam."""
FRICTION_PARTS = 8
"""Equal steps in mu in which an exact pull-out switches its friction on at the first step."""
JUMP_RATE = 20.0
"""A continuation substep whose object pose moves this many times faster than any before it has
left the path (``_continued``)."""
JUMP_FLOOR = 1e-3
"""Pose changes (L, rad) below this never count as a jump."""
SIDE_SEED_ANGLE = math.radians(20.0)
"""A penetration seeds a point contact on a polygon side only where the rod runs within this angle
of the side; otherwise a corner contact at the side's nearer end."""
MERGE_GAP = 1e-4
"""Two neighbouring point contacts that both curve into the object merge into one arc when the free
rod between them stays this close to the object (in L); otherwise each becomes its own arc."""
ARC_SEED = 0.01
"""Half length (in L) of the arcs that replace a merged arc's ends, and the longest seed of ONSET_SEEDS."""
ONSET_SEEDS = (1.5e-4, ARC_SEED)
"""Half lengths (in L) of the arc that replaces a point contact where the rod would curve into the
object, each tried where Newton fails from the shorter: an arc that has only just begun (its point's
curvature only just past the object's, as along a pull-out) is far shorter than ARC_SEED, and on an
ellipse whose curvature matches the finger's it then grows fast."""
QUADRATURE_NODES = 48
"""Gauss-Legendre nodes of an ellipse arc's length and energy."""

_GL_X, _GL_W = np.polynomial.legendre.leggauss(QUADRATURE_NODES)
_KIND_CODES = {"point": POINT, "arc": ARC, "corner": CORNER}


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def _wrap(a):
    return np.arctan2(np.sin(a), np.cos(a))


def _integrate(X, Q, EI, length, record=0, start=None, natural=None):
    """The free rod from states X (5, B) (x, y, theta, M, strain energy) over arc lengths ``length``
    (B,) with the force Q (2, B) and stiffness EI, spectrally: the piece is cut into m equal parts
    over each of which the rod turns by at most about SPECTRAL_REACH (from its end moment and force)
    and on each, theta at SPECTRAL_NODES Chebyshev-Lobatto nodes solves
    theta = theta_0 + (l / EI) (M_0 tau + l int int (Qx sin theta - Qy cos theta)) by Newton; x, y, M
    and the energy follow by spectral integration. record: also the states at that many + 1 equal
    steps (record + 1, 5, B). A column whose iteration does not converge (a wild Newton iterate of
    the grip) comes back NaN, so that the grip's line search backs off. natural: a natural moment
    m0(s) (a callable; ``start`` (B,): the pieces' first arc lengths): theta' = (M + m0(s)) / EI,
    M' as before (its integral, exact, joins theta as a known term); with a natural strain eps0(s)
    (the in-plane projection of a finger bent out of the plane is shorter), r' = (1 + eps0) t and
    M' = (1 + eps0) (Qx sin theta - Qy cos theta)."""
    B = X.shape[1]
    length = np.broadcast_to(np.asarray(length, dtype=float), (B,))
    n = SPECTRAL_NODES
    tau, S, P, V_inv = _spectral_tools(n)
    q = np.hypot(Q[0], Q[1])
    ell = np.abs(length)
    turn = ell * (np.sqrt(q / EI) + (np.abs(X[3]) + q * ell) / EI)
    if not (np.all(np.isfinite(X)) and np.all(turn <= SPECTRAL_REACH * SPECTRAL_PARTS_MAX)):
        nan = np.full_like(X, np.nan)
        return nan, (np.full((record + 1, 5, B), np.nan) if record else None)
    m = max(1, math.ceil(float(np.max(turn)) / SPECTRAL_REACH))
    part = length / m
    if natural is None:
        known, stretch = np.zeros((m, B, n)), np.ones((m, B, n))
    else:  # its integral exactly (a series' antiderivative), not by the nodes
        s0 = start[None, :] + part[None, :] * np.arange(m)[:, None]  # (m, B)
        at = s0[..., None] + part[None, :, None] * tau  # (m, B, n)
        known = (natural.integral(at) - natural.integral(s0)[..., None]) / EI
        stretch = natural.stretch(at) if natural.strained else np.ones((m, B, n))
    state = np.array(X, dtype=float)
    nodes = np.empty((m, 5, B, n))
    ok = integrate_parts(
        state,
        np.ascontiguousarray(Q[0], dtype=float),
        np.ascontiguousarray(Q[1], dtype=float),
        float(EI),
        np.ascontiguousarray(part),
        m,
        tau,
        S,
        P,
        False,
        np.ascontiguousarray(known),
        np.ascontiguousarray(stretch),
        SPECTRAL_TOL,
        SPECTRAL_NEWTON_MAX,
        nodes,
    )
    state[:, ~ok] = np.nan
    if not record:
        return state, None
    states = sample_parts(nodes, V_inv, record)
    states[:, :, ~ok] = np.nan
    return state, states


@lru_cache(maxsize=4)
def _spectral_tools(n: int):
    """Nodes tau in [0, 1], the antiderivative matrix S (from tau = 0), P = S S and V_inv."""
    x, _, _, V_inv = lobatto(n)
    S = 0.5 * np.asarray(antiderivative_matrix(n))
    return 0.5 * (x + 1.0), S, S @ S, np.asarray(V_inv)


@dataclass(frozen=True)
class NaturalMoment(ReadOnlyArrays):
    """A moment m0(s) that a finger's section carries on top of its bending: M = EI theta' - m0, so
    a free stretch curves by the natural curvature m0 / EI more than its moment alone would bend
    it (the out-of-plane moment rotated into the weak axis by the strip's twist, m0 = -B phi
    (1 - EI / EI_n): ``holding_force_z``). Samples ``s`` (length, increasing, covering 0 to the
    finger's length) and ``moment`` (force * length, sign of M), interpolated by a cubic spline
    through at least 4 samples (C2, so that the grip's spectral integration keeps its accuracy).
    ``strain`` (optional, same samples, dimensionless, > -0.5): the natural strain eps0 of the finger's
    in-plane projection, r' = (1 + eps0) t (a finger bent out of the plane by w(s) projects shorter,
    eps0 = -w'^2 / 2); on contact arcs it sets the arc's material length and the curvature at its
    ends (the arc's shear and tension leave it out: relative O(eps0))."""

    s: np.ndarray
    moment: np.ndarray
    strain: np.ndarray | None = None

    def __post_init__(self):
        s, m = np.asarray(self.s, dtype=float), np.asarray(self.moment, dtype=float)
        if s.ndim != 1 or s.size < 4 or not np.all(np.isfinite(s)) or np.any(np.diff(s) <= 0):
            raise ParameterError("natural_moment.s", "samples", "a finite, increasing array of >= 4 arc lengths")
        if m.shape != s.shape or not np.all(np.isfinite(m)):
            raise ParameterError("natural_moment.moment", "samples", f"{s.size} finite moments (one per s)")
        if self.strain is not None:
            e = np.asarray(self.strain, dtype=float)
            if e.shape != s.shape or not np.all(np.isfinite(e)) or np.any(e <= -0.5):
                raise ParameterError("natural_moment.strain", "samples", f"{s.size} finite strains > -0.5 (one per s)")
            object.__setattr__(self, "strain", e)
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "moment", m)
        freeze_arrays(self)

    def at(self, s) -> np.ndarray:
        """m0 at arc lengths s (the same cubic spline the grip uses)."""
        from scipy.interpolate import make_interp_spline

        return make_interp_spline(self.s, self.moment, k=3)(np.asarray(s, dtype=float))

    def strain_at(self, s) -> np.ndarray:
        """eps0 at arc lengths s (zero without a strain)."""
        from scipy.interpolate import make_interp_spline

        s = np.asarray(s, dtype=float)
        return np.zeros_like(s) if self.strain is None else make_interp_spline(self.s, self.strain, k=3)(s)


class _NaturalMoment:
    """A ``NaturalMoment`` in the grip's units (s / L, m0 L / EI) as a Chebyshev series of degree
    NATURAL_DEGREE over the finger (interpolating its spline): smooth, so that the fingers'
    spectral integration and the Newton iteration keep their round-off floor (a spline's knots
    left a residual floor of 5e-8); its value, slope d/ds and antiderivative."""

    def __init__(self, field: NaturalMoment, L: float, EI: float, length: float):
        self.spline = np.polynomial.Chebyshev.interpolate(
            lambda x: field.at(x * L) * L / EI, NATURAL_DEGREE, domain=[0.0, length / L]
        )
        self.derivative = self.spline.deriv()
        self.antiderivative = self.spline.integ()
        self.strained = field.strain is not None
        self.stretch_series = (
            np.polynomial.Chebyshev.interpolate(
                lambda x: 1.0 + field.strain_at(x * L), NATURAL_DEGREE, domain=[0.0, length / L]
            )
            if self.strained
            else None
        )

    def _inside(self, s):
        """s clipped to the finger: a Newton trial step may put an arc's ends far outside it, where
        the series overflows (the trial is refused by its residual either way)."""
        return np.clip(np.asarray(s, dtype=float), *self.spline.domain)

    def __call__(self, s):
        return self.spline(self._inside(s))

    def slope(self, s):
        return self.derivative(self._inside(s))

    def integral(self, s):
        return self.antiderivative(self._inside(s))

    def stretch(self, s):
        """1 + eps0 at s."""
        if self.stretch_series is None:
            return np.ones_like(np.asarray(s, dtype=float))
        return self.stretch_series(self._inside(s))


class _Blend:
    """(1 - lam) old + lam new of two natural moments and strains (either None: zero)."""

    def __init__(self, old, new, lam: float):
        self.parts = [(w, f) for w, f in ((1.0 - lam, old), (lam, new)) if f is not None and w != 0.0]
        self.strained = any(f.strained for _, f in self.parts)

    def __call__(self, s):
        return sum((w * f(s) for w, f in self.parts), np.zeros_like(np.asarray(s, dtype=float)))

    def slope(self, s):
        return sum((w * f.slope(s) for w, f in self.parts), np.zeros_like(np.asarray(s, dtype=float)))

    def integral(self, s):
        return sum((w * f.integral(s) for w, f in self.parts), np.zeros_like(np.asarray(s, dtype=float)))

    def stretch(self, s):
        one = np.ones_like(np.asarray(s, dtype=float))
        return one + sum((w * (f.stretch(s) - 1.0) for w, f in self.parts), np.zeros_like(one))


# ----------------------------------------------------------------------------- the object


class _Outline:
    """The object's outline offset by h = t/2 (nondimensional), at poses (3, B) relative to its
    placed pose (dx, dy, rotation about its centre). Curve features: "ellipse" (sigma: the ellipse's
    angle parameter, counter-clockwise) or ("side", j) of a counter-clockwise polygon (sigma: length
    from vertex j along the side); ("corner", i): vertex i."""

    def __init__(self, shape: Ellipse | Polygon, scale: float):
        self.shape = shape
        self.scale = scale
        if isinstance(shape, Ellipse):
            self.kind = "ellipse"
            self.c0 = np.asarray(shape.center, dtype=float) / scale
            self.a, self.b = (float(v) / scale for v in shape.semi_axes)
            self.phi0 = float(shape.angle)
            self.circle = shape.kind == "circle"
            self.local_vertices, self.side_lengths = np.zeros((1, 2)), np.ones(1)  # (none: for the compiled chain)
        else:
            self.kind = "polygon"
            v = np.asarray(shape.vertices, dtype=float) / scale
            if signed_area(v) < 0:
                v = v[::-1]
            self.c0 = shape.centroid / scale
            self.local_vertices = v - self.c0
            self.circle = False
            self.a = self.b = self.phi0 = 0.0
            e = np.roll(v, -1, axis=0) - v
            self.side_lengths = np.hypot(*e.T)

    @property
    def packed(self) -> np.ndarray:
        """(polygon, circle, centre x, y, a, b, phi0) for ``compiled.system_residual_jacobian``."""
        return np.array([self.kind == "polygon", self.circle, *self.c0, self.a, self.b, self.phi0], dtype=float)

    def center(self, pose):
        return self.c0[:, None] + pose[:2]

    def held(self, pose) -> Ellipse | Polygon:
        """The shape at ``pose`` (3,) in the caller's units."""
        return self.shape.moved(float(pose[0]) * self.scale, float(pose[1]) * self.scale, float(pose[2]))

    def vertices(self, pose):
        """(K, 2, B) world vertices."""
        c, s = np.cos(pose[2]), np.sin(pose[2])
        u, v = self.local_vertices[:, 0, None], self.local_vertices[:, 1, None]
        return np.stack([self.c0[0] + pose[0] + c * u - s * v, self.c0[1] + pose[1] + s * u + c * v], axis=1)

    def curve(self, feature, sigma, pose, h):
        """Offset-curve point c (2, B), its counter-clockwise tangent angle tau, curvature k (>= 0),
        dk/dsigma, speed |dc/dsigma| and the outward normal n (2, B) at sigma (B,)."""
        if self.kind == "ellipse":
            phi = self.phi0 + pose[2]
            cp, sp = np.cos(phi), np.sin(phi)
            cs, sn = np.cos(sigma), np.sin(sigma)
            a, b = self.a, self.b
            ex, ey = a * cs, b * sn
            g2 = a * a * sn * sn + b * b * cs * cs
            g = np.sqrt(g2)
            nx, ny = b * cs / g, a * sn / g
            k = a * b / (g2 * g)
            dg = (a * a - b * b) * sn * cs / g
            dk = -3.0 * a * b * dg / (g2 * g2)
            px, py = ex + h * nx, ey + h * ny
            c = self.center(pose) + np.stack([cp * px - sp * py, sp * px + cp * py])
            n = np.stack([cp * nx - sp * ny, sp * nx + cp * ny])
            tau = np.arctan2(n[0], -n[1])  # the tangent is the normal turned by -90 degrees
            one = 1.0 + h * k
            return c, tau, k / one, dk / one**2, g * one, n
        j = feature[1]
        v = self.vertices(pose)
        p0, p1 = v[j], v[(j + 1) % len(v)]
        u = (p1 - p0) / self.side_lengths[j]
        n = np.stack([u[1], -u[0]])
        c = p0 + sigma * u + h * n
        tau = np.arctan2(u[1], u[0])
        zero = np.zeros_like(sigma)
        return c, tau, zero, zero, np.ones_like(sigma), n

    def length(self, feature, s0, s1, h):
        """Length of the offset curve from sigma s0 to s1 (signed, + counter-clockwise) and the
        integral of k^2 over it (B,)."""
        if self.kind == "polygon":
            return s1 - s0, np.zeros_like(s0)
        if self.circle:  # speed a + h, curvature 1 / (a + h)
            turn = s1 - s0
            return (self.a + h) * turn, turn / (self.a + h)
        mid, half = 0.5 * (s0 + s1), 0.5 * (s1 - s0)
        sig = mid[None, :] + half[None, :] * _GL_X[:, None]
        zero = np.zeros((3, sig.size))
        _, _, k, _, speed, _ = self.curve(feature, sig.ravel(), zero, h)
        k, speed = k.reshape(sig.shape), speed.reshape(sig.shape)
        return half * (_GL_W @ speed), half * (_GL_W @ (k * k * speed))

    def length_along(self, feature, sig, h):
        """Length of the offset curve from sig[0] to each of the increasing or decreasing sig (M,)
        (signed, + counter-clockwise): 4-node Gauss-Legendre between neighbours, summed."""
        if self.kind == "polygon" or self.circle:
            return self.length(feature, np.full_like(sig, sig[0]), sig, h)[0]
        x, w = np.polynomial.legendre.leggauss(4)
        mid, half = 0.5 * (sig[1:] + sig[:-1]), 0.5 * np.diff(sig)
        at = (mid[:, None] + half[:, None] * x[None, :]).ravel()
        speed = self.curve(feature, at, np.zeros((3, at.size)), h)[4].reshape(-1, 4)
        return np.concatenate([[0.0], np.cumsum(half * (speed @ w))])

    def nearest(self, points, pose):
        """For surface points (2, M): the nearest feature and its parameter (for contact seeds)."""
        held = self.held(pose)
        if self.kind == "ellipse":
            uv = held.local(points.T * self.scale) / self.scale
            sig = np.arctan2(uv[:, 1] / self.b, uv[:, 0] / self.a)
            return [("ellipse", float(s)) for s in sig]
        v = self.vertices(pose[:, None])[..., 0]
        out = []
        for p in points.T:
            best = None
            for j in range(len(v)):
                p0, p1 = v[j], v[(j + 1) % len(v)]
                lj = self.side_lengths[j]
                t = float(np.clip((p - p0) @ (p1 - p0) / lj**2, 0.0, 1.0))
                d = float(np.hypot(*(p - p0 - t * (p1 - p0))))
                if best is None or d < best[0]:
                    if t <= 0.0:
                        feat = ("corner", j, 0.0)
                    elif t >= 1.0:
                        feat = ("corner", (j + 1) % len(v), 0.0)
                    else:
                        feat = ("side", j, t * lj)
                    best = (d, feat)
            assert best is not None
            out.append(best[1])
        return out


# ----------------------------------------------------------------------------- fingers and items


@dataclass
class _Item:
    """One contact of a finger: kind "point", "arc" or "corner"; feature: the outline's; the
    unknowns' start values; merged: an arc made of two point contacts."""

    kind: str
    feature: tuple
    values: list
    merged: bool = False
    """An arc made of two point contacts (split again at its ends if it pulls)."""

    @property
    def size(self) -> int:
        return {"point": 3, "arc": 4, "corner": 2}[self.kind]

    def label(self) -> str:
        where = "ellipse" if self.feature == ("ellipse",) else f"{self.feature[0]} {self.feature[1]}"
        return f"{self.kind} at s = {self.values[0]:.4f} on the {where}"


class _FingerModel:
    """One finger (nondimensional: lengths / L, stiffness / EI of the upper finger): its stiffness
    pieces, supports, which side the object lies on (+1: on the right of the direction of s) and
    surface offset h = t/2."""

    def __init__(self, bend: BendLine, L: float, EI: float, side: float):
        f = bend.finger
        self.bend = bend
        self.length = f.length / L
        self.pieces = [(a * self.length, b * self.length, z * f.EI / EI) for a, b, z in f.pieces()]
        self.piece_arrays = tuple(np.array(c, dtype=float) for c in zip(*self.pieces))
        self.packed_pieces = np.array(self.pieces, dtype=float)
        self.h = 0.5 * f.thickness / L
        self.base = np.array([bend.base.x / L, bend.base.y / L])
        self.base_angle = bend.base.angle
        self.drive = np.array([bend.drive.x / L, bend.drive.y / L, bend.drive.angle])
        self.side = side
        self.packed = np.array(
            [*self.base, self.base_angle is not None, self.base_angle or 0.0, *self.drive, side, self.h, self.length],
            dtype=float,
        )
        """The supports, side, h and length packed for ``compiled.system_residual_jacobian``."""
        st = bend.at(np.array([0.0]))
        q = bend.Q / (EI / L**2)
        first = float(st.theta[0]) if self.base_angle is None else float(st.M[0]) / (EI / L)
        self.base_guess = [first, float(q[0]), float(q[1])]
        self.natural = None
        """The natural moment (``_NaturalMoment``, nondimensional) or None: M = EI theta' - m0."""

    def m0(self, s):
        """m0 at arc lengths s (zero without a natural moment)."""
        return np.zeros_like(np.asarray(s, dtype=float)) if self.natural is None else self.natural(s)

    def dm0(self, s):
        """d m0 / ds at arc lengths s."""
        return np.zeros_like(np.asarray(s, dtype=float)) if self.natural is None else self.natural.slope(s)

    def stretch(self, s):
        """1 + eps0 at arc lengths s (one without a natural strain)."""
        if self.natural is None or not self.natural.strained:
            return np.ones_like(np.asarray(s, dtype=float))
        return self.natural.stretch(s)

    def stiffness_at(self, s):
        """EI at arc lengths s (array; an edge takes the right piece's)."""
        s = np.asarray(s, dtype=float)
        out = np.full(s.shape, self.pieces[-1][2])
        for a, b, z in reversed(self.pieces):
            out = np.where((s >= a) & (s < b), z, out)
        return out

    def stiffness(self, s: float) -> float:
        for a, b, z in self.pieces:
            if a <= s <= b:
                return z
        return self.pieces[-1][2]

    def edges_inside(self, s0: float, s1: float) -> bool:
        lo, hi = min(s0, s1), max(s0, s1)
        return any(lo < e < hi for a, b, _ in self.pieces for e in (a, b) if 0.0 < e < self.length)

    def free(self, X, Q, s0, s1, record=0):
        """Integrate the free piece [s0, s1] (B,) through the stiffness pieces (record: and sample
        it at that many points per L)."""
        if not record and self.natural is None:
            tau, S, P, _ = _spectral_tools(SPECTRAL_NODES)
            state = np.array(X, dtype=float)
            integrate_free(
                state,
                np.ascontiguousarray(Q[0], dtype=float),
                np.ascontiguousarray(Q[1], dtype=float),
                np.ascontiguousarray(np.broadcast_to(s0, state.shape[1]), dtype=float),
                np.ascontiguousarray(np.broadcast_to(s1, state.shape[1]), dtype=float),
                *self.piece_arrays,
                SPECTRAL_REACH,
                SPECTRAL_PARTS_MAX,
                tau,
                S,
                P,
                SPECTRAL_TOL,
                SPECTRAL_NEWTON_MAX,
            )
            return state, []
        if self.natural is None and np.shape(X)[1] == 1:
            tau, S, P, V_inv = _spectral_tools(SPECTRAL_NODES)
            state = np.array(X[:, 0], dtype=float)
            s_all, X_all, counts = sample_free(
                state,
                float(Q[0, 0]),
                float(Q[1, 0]),
                float(np.ravel(s0)[0]),
                float(np.ravel(s1)[0]),
                *self.piece_arrays,
                SPECTRAL_REACH,
                SPECTRAL_PARTS_MAX,
                tau,
                S,
                P,
                V_inv,
                SPECTRAL_TOL,
                SPECTRAL_NEWTON_MAX,
                float(record),
            )
            cuts = np.cumsum(counts[counts > 0])[:-1]
            return state[:, None], list(zip(np.split(s_all, cuts), np.split(X_all, cuts, axis=1)))
        recs = []
        for a, b, z in self.pieces:
            lo, hi = np.clip(a, s0, s1), np.clip(b, s0, s1)
            seg = hi - lo
            longest = float(np.max(np.abs(seg)))
            if longest <= 0.0:
                continue
            n = max(2, math.ceil(longest * record)) if record else 0
            X, rec = _integrate(X, Q, z, seg, n, lo, self.natural)
            if record:
                recs.append((lo[0] + np.arange(n + 1) * seg[0] / n, rec[:, :, 0].T))
        return X, recs


class _System:
    """Both fingers' chains and the object's pose as one nonlinear system."""

    def __init__(self, fingers, outline: _Outline, free_pose: list[int], pose0: np.ndarray):
        self.fingers = fingers
        self.outline = outline
        self.free_pose = free_pose
        self.pose0 = pose0
        self.mu = 0.0
        """Coulomb friction coefficient of the sliding contacts (0: the frictionless grip)."""
        self.slip = 0.0
        """The object's motion along x while it slides (-1: pulled out along -x; 0: no friction):
        the friction on a finger is mu times the normal force along the contact tangent, in the
        sense of the object's slip."""
        self.anchor = np.zeros(len(free_pose))
        """Where the spring pulls the free pose coordinates (offsets from the placed pose)."""
        self.spring = 0.0
        """Stiffness of a spring that pulls the object back to its placed pose (nondimensional, per
        L and per rad): the homotopy that leads a free object from held (large) to free (0)."""
        self.record_density = GAP_SAMPLES_PER_L
        """Samples per L of a recorded chain's free pieces and arcs."""

    def layout(self, items):
        sizes = [3 + sum(it.size for it in its) for its in items]
        return sizes, sum(sizes) + len(self.free_pose)

    def chain(self, k, items, u, pose, record=False, near_first=False):
        """Finger k's residuals (n_k, B), the force (2, B) and moment (B,) of the finger on the
        object, and (record) the solved finger's samples and contact data (column 0): compiled
        (``compiled.finger_chain``) where nothing is recorded, nothing slides and the finger has no
        natural moment (near_first: the columns are finite-difference neighbours of column 0, whose
        solution starts theirs); ``chain_numpy`` otherwise."""
        fm = self.fingers[k]
        if record or (self.mu and self.slip) or fm.natural is not None:
            return self.chain_numpy(k, items, u, pose, record)
        B = u.shape[1]
        rows = 3 + sum(it.size for it in items)
        res, force, moment = np.empty((rows, B)), np.empty((2, B)), np.empty(B)
        kinds, features = _codes(items)
        tau, S, P, _ = _spectral_tools(SPECTRAL_NODES)
        o = self.outline
        finger_chain(
            np.ascontiguousarray(u, dtype=float),
            np.ascontiguousarray(pose, dtype=float),
            kinds,
            features,
            fm.packed,
            fm.packed_pieces,
            o.packed,
            o.local_vertices,
            o.side_lengths,
            _GL_X,
            _GL_W,
            tau,
            S,
            P,
            _spectral_settings(),
            res,
            force,
            moment,
            near_first,
        )
        return res, force, moment, None

    def chain_numpy(self, k, items, u, pose, record=False):
        """``chain`` in numpy: the reference of the compiled chain and the path of recording,
        sliding friction and natural moments."""
        fm = self.fingers[k]
        B = u.shape[1]
        side, h = fm.side, fm.h
        X = np.zeros((5, B))
        X[0], X[1] = fm.base[0], fm.base[1]
        if fm.base_angle is None:
            X[2] = u[0]
        else:
            X[2], X[3] = fm.base_angle, u[0]
        Q = u[1:3].copy()
        s = np.zeros(B)
        res, idx = [], 3
        force, moment = np.zeros((2, B)), np.zeros(B)
        center = self.outline.center(pose)
        pieces, contacts = [], []
        for it in items:
            v = u[idx : idx + it.size]
            idx += it.size
            X, rec = fm.free(X, Q, s, v[0], record and self.record_density)
            pieces += rec
            s = v[0]
            r, th, M = X[:2], X[2], X[3]
            nl = np.stack([-np.sin(th), np.cos(th)])
            before = M + _cross(r - center, Q)
            Q_before = Q
            if it.kind == "corner":
                vert = self.outline.vertices(pose)[it.feature[1]]
                res += list(r - side * h * nl - vert)
                F = v[1]
                Q = Q - F * side * nl
                rub = np.zeros((2, B))
                if self.mu and self.slip:
                    t_rod = np.stack([np.cos(th), np.sin(th)])
                    rub = self.mu * F * np.sign(self.slip * t_rod[0]) * t_rod
                    Q = Q - rub
                if record:
                    contacts.append(
                        dict(kind="corner", s=float(s[0]), force=float(F[0]), feature=it.feature, friction=rub[:, 0])
                    )
            else:
                c, tau, kc, dkc, speed, n = self.outline.curve(it.feature, v[1], pose, h)
                tau_rod = tau + (math.pi if side > 0 else 0.0)
                res += list(r - c) + [_wrap(th - tau_rod)]
                EI = fm.stiffness(float(s[0]) + 1e-12)
                if it.kind == "point":
                    F = v[2]
                    Q = Q - F * n
                    rub = np.zeros((2, B))
                    if self.mu and self.slip:
                        t_c = np.stack([np.cos(tau), np.sin(tau)])
                        rub = self.mu * F * np.sign(self.slip * t_c[0]) * t_c
                        Q = Q - rub
                    if record:
                        contacts.append(
                            dict(
                                kind="point",
                                s=float(s[0]),
                                sigma=float(v[1][0]),
                                force=float(F[0]),
                                curvature_margin=float(
                                    side * (M[0] + fm.m0(s[:1])[0]) / (EI * fm.stretch(s[:1])[0]) + kc[0]
                                ),
                                shear_after=float(Q[0, 0] * nl[0, 0] + Q[1, 0] * nl[1, 0]),
                                feature=it.feature,
                                friction=rub[:, 0],
                            )
                        )
                else:
                    m0a = fm.m0(s)
                    res.append(M + EI * side * kc * fm.stretch(s) + m0a)
                    T_a = Q[0] * np.cos(th) + Q[1] * np.sin(th)
                    V_a = -EI * dkc / speed + fm.dm0(s)
                    F_a = side * (Q[0] * nl[0] + Q[1] * nl[1] - V_a)
                    rub_a = rub_b = np.zeros((2, B))
                    if self.mu and self.slip:  # Coulomb at the end point forces too, as at a point
                        t_a = np.stack([np.cos(tau), np.sin(tau)])
                        rub_a = self.mu * F_a * np.sign(self.slip * t_a[0]) * t_a
                        T_a = T_a - (rub_a[0] * np.cos(th) + rub_a[1] * np.sin(th))
                    ccw, k2 = self.outline.length(it.feature, v[1], v[2], h)
                    ell = -side * ccw
                    cb, tau_b, kb, dkb, speed_b, n_b = self.outline.curve(it.feature, v[2], pose, h)
                    th_b = th + _wrap(tau_b - tau)
                    if self.mu and self.slip:
                        T_b = _arc_tension(
                            self.outline, it.feature, v[1], v[2], pose, h, EI, side, T_a, self.mu * self.slip
                        )[0][-1]
                    else:
                        T_b = T_a - 0.5 * EI * (kb * kb - kc * kc)
                    V_b = -EI * dkb / speed_b
                    energy = 0.5 * EI * np.abs(k2)
                    M_b = -EI * side * kb
                    if fm.natural is not None:  # M = EI theta' - m0 along the arc: V, T, energy, length
                        turn, energy, ell = _arc_natural(self.outline, it.feature, v[1], v[2], h, fm, s)
                        m0b = fm.m0(s + ell)
                        T_b = T_b - side * (kb * m0b - kc * m0a - turn)
                        V_b = V_b + fm.dm0(s + ell)
                        M_b = M_b * fm.stretch(s + ell) - m0b
                    t_b = np.stack([np.cos(th_b), np.sin(th_b)])
                    nl_b = np.stack([-np.sin(th_b), np.cos(th_b)])
                    F_b = v[3]
                    Q = T_b * t_b + V_b * nl_b - F_b * n_b
                    if self.mu and self.slip:
                        t_cb = np.stack([np.cos(tau_b), np.sin(tau_b)])
                        rub_b = self.mu * F_b * np.sign(self.slip * t_cb[0]) * t_cb
                        Q = Q - rub_b
                    X = np.stack([cb[0], cb[1], th_b, M_b, X[4] + energy])
                    if record:
                        arc = self._arc_record(
                            it, fm, EI, float(s[0]), float(ell[0]), v[:, 0], pose[:, 0], float(T_a[0])
                        )
                        arc["friction"] = arc["friction"] + rub_a[:, 0] + rub_b[:, 0]
                        contacts.append(
                            arc | dict(force_start=float(F_a[0]), force_end=float(F_b[0]), tension_start=float(T_a[0]))
                        )
                    s = s + ell
            r2, M2 = X[:2], X[3]
            force += Q - Q_before
            moment += M2 + _cross(r2 - center, Q) - before
        X, rec = fm.free(X, Q, s, np.full(B, fm.length), record and self.record_density)
        pieces += rec
        res += [X[0] - fm.drive[0], X[1] - fm.drive[1], _wrap(X[2] - fm.drive[2])]
        extra = None
        if record:
            extra = dict(
                pieces=pieces,
                contacts=contacts,
                base_force=u[1:3, 0].copy(),
                drive_force=Q[:, 0].copy(),
                strain_energy=float(X[4, 0]),
                end_state=X[:, 0].copy(),
            )
        return np.array(res), force, moment, extra

    def tangent_applies(self, k, items) -> bool:
        """Whether ``chain_tangent`` covers finger k's chain: no natural moment, no arcs."""
        return self.fingers[k].natural is None and all(it.kind != "arc" for it in items)

    def chain_tangent(self, k, items, u, pose):
        """Finger k's chain at one column (u (n_k,), pose (3,)) with its derivatives, carried
        forward through the chain (free pieces by ``compiled.free_tangent``, the point and corner
        contacts, Coulomb friction included, by their closed-form derivatives): residuals (rows,)
        and d/d(u, pose) (rows, n_k + 3), the finger's force (2,) and moment on the object with
        theirs (2, n_k + 3), (n_k + 3,). As ``chain_numpy`` computes them; ``tangent_applies``."""
        fm = self.fingers[k]
        nk = u.shape[0]
        D = nk + 3
        side, h = fm.side, fm.h
        eye = np.eye(D)
        ex, ey, erot = eye[nk], eye[nk + 1], eye[nk + 2]
        X = np.zeros(5)
        dX = np.zeros((4, D))
        X[0], X[1] = fm.base
        if fm.base_angle is None:
            X[2], dX[2] = u[0], eye[0]
        else:
            X[2], X[3], dX[3] = fm.base_angle, u[0], eye[0]
        Q, dQ = u[1:3].astype(float).copy(), eye[1:3].copy()
        s, ds = 0.0, np.zeros(D)
        center = self.outline.c0 + pose[:2]
        dcenter = np.stack([ex, ey])
        res, dres = [], []
        force, dforce = np.zeros(2), np.zeros((2, D))
        moment, dmoment = 0.0, np.zeros(D)
        tau_n, S, P, _ = _spectral_tools(SPECTRAL_NODES)
        sliding = bool(self.mu and self.slip)

        def free(X, dX, Q, dQ, s, ds, s1, ds1):
            ok = free_tangent(
                X, dX, float(Q[0]), float(Q[1]), dQ, float(s), ds, float(s1), ds1, *fm.piece_arrays,
                SPECTRAL_REACH, SPECTRAL_PARTS_MAX, tau_n, S, P, SPECTRAL_TOL, SPECTRAL_NEWTON_MAX,
            )  # fmt: skip
            if not ok:
                X[:], dX[:] = np.nan, np.nan

        idx = 3
        for it in items:
            free(X, dX, Q, dQ, s, ds, u[idx], eye[idx])
            s, ds = float(u[idx]), eye[idx]
            r, dr, th, dth, M, dM = X[:2].copy(), dX[:2].copy(), X[2], dX[2].copy(), X[3], dX[3].copy()
            nl, dnl = np.array([-np.sin(th), np.cos(th)]), np.outer([-np.cos(th), -np.sin(th)], dth)
            arm, darm = r - center, dr - dcenter
            before = M + _cross(arm, Q)
            dbefore = dM + darm[0] * Q[1] + arm[0] * dQ[1] - darm[1] * Q[0] - arm[1] * dQ[0]
            Q_before, dQ_before = Q.copy(), dQ.copy()
            if it.kind == "corner":
                F, dF = u[idx + 1], eye[idx + 1]
                vert = self.outline.vertices(pose[:, None])[it.feature[1], :, 0]
                w = vert - center
                dvert = dcenter + np.outer([-w[1], w[0]], erot)
                res += list(r - side * h * nl - vert)
                dres += list(dr - side * h * dnl - dvert)
                Q = Q - F * side * nl
                dQ = dQ - side * (np.outer(nl, dF) + F * dnl)
                if sliding:
                    t, dt = np.array([np.cos(th), np.sin(th)]), np.outer([-np.sin(th), np.cos(th)], dth)
                    grip_sign = np.sign(self.slip * t[0])
                    Q = Q - self.mu * grip_sign * F * t
                    dQ = dQ - self.mu * grip_sign * (np.outer(t, dF) + F * dt)
            else:
                sig, F, dsig, dF = u[idx + 1], u[idx + 2], eye[idx + 1], eye[idx + 2]
                c, tau, kc, _, speed, n = self.outline.curve(it.feature, np.array([sig]), pose[:, None], h)
                c, tau, kc, speed, n = c[:, 0], float(tau[0]), float(kc[0]), float(speed[0]), n[:, 0]
                t = np.array([np.cos(tau), np.sin(tau)])
                w = c - center
                dtau = kc * speed * dsig + erot
                dc = dcenter + np.outer(t, speed * dsig) + np.outer([-w[1], w[0]], erot)
                res += list(r - c) + [_wrap(th - tau - (math.pi if side > 0 else 0.0))]
                dres += list(dr - dc) + [dth - dtau]
                dn = np.outer(t, dtau)
                Q = Q - F * n
                dQ = dQ - (np.outer(n, dF) + F * dn)
                if sliding:
                    grip_sign = np.sign(self.slip * t[0])
                    Q = Q - self.mu * grip_sign * F * t
                    dQ = dQ - self.mu * grip_sign * (np.outer(t, dF) + F * np.outer(-n, dtau))
            force, dforce = force + Q - Q_before, dforce + dQ - dQ_before
            moment += M + _cross(arm, Q) - before
            dmoment += dM + darm[0] * Q[1] + arm[0] * dQ[1] - darm[1] * Q[0] - arm[1] * dQ[0] - dbefore
            idx += it.size
        free(X, dX, Q, dQ, s, ds, fm.length, np.zeros(D))
        res += [X[0] - fm.drive[0], X[1] - fm.drive[1], _wrap(X[2] - fm.drive[2])]
        dres += [dX[0], dX[1], dX[2]]
        return np.array(res, dtype=float), np.array(dres), force, dforce, moment, dmoment

    def _arc_record(self, it, fm, EI, s_a, ell, v, pose, T_a):
        """The arc's samples (s, centreline, angle, curvature, shear, speed, sigma), its tension T
        there, its friction force on the finger and (with friction) its normal load (column 0)."""
        side, h = fm.side, fm.h
        m = max(9, int(ell * self.record_density) + 1)
        sig = np.linspace(v[1], v[2], m)
        poses = np.repeat(pose[:, None], m, axis=1)
        c, tau, kc, dkc, speed, n = self.outline.curve(it.feature, sig, poses, h)
        ccw = self.outline.length_along(it.feature, sig, h)
        s = s_a - side * ccw
        if fm.natural is not None and fm.natural.strained and ccw[-1] != 0.0:  # material length: ell
            s = s_a + (s - s_a) * ell / (-side * ccw[-1])
        m0 = fm.m0(s)
        V = -EI * dkc / speed + fm.dm0(s)
        friction, load = np.zeros(2), None
        if self.mu and self.slip:
            Tn, _, fr, ld = _arc_tension(
                self.outline,
                it.feature,
                v[1:2],
                v[2:3],
                pose[:, None],
                h,
                EI,
                side,
                np.array([T_a]),
                self.mu * self.slip,
            )
            mid, half = 0.5 * (v[1] + v[2]), 0.5 * (v[2] - v[1])
            xi = np.clip((sig - mid) / half, -1.0, 1.0) if half != 0 else np.zeros_like(sig)
            T = np.polynomial.chebyshev.chebval(xi, lobatto(QUADRATURE_NODES)[3] @ Tn[:, 0])
            friction, load = fr[:, 0], float(ld[0])
        else:
            T = T_a - 0.5 * EI * (kc * kc - kc[0] * kc[0])
        if fm.natural is not None:
            turn = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(sig) * (m0[1:] * dkc[1:] + m0[:-1] * dkc[:-1]))])
            T = T - side * (kc * m0 - kc[0] * m0[0] - turn)
            f = T * kc * speed
            load = float(-side * (np.sum(0.5 * np.diff(sig) * (f[1:] + f[:-1])) + V[-1] - V[0]))
        return dict(
            kind="arc",
            s=s_a,
            length=ell,
            sigma=(float(v[1]), float(v[2])),
            feature=it.feature,
            samples=(s, c, tau, kc, V, speed, sig),
            EI=EI,
            T=T,
            M=-(EI * side * kc * fm.stretch(s) + m0),
            friction=friction,
            load=load,
        )

    def _compiled(self) -> bool:
        """Whether the compiled system applies: nothing slides and no finger has a natural moment."""
        return not (self.mu and self.slip) and all(fm.natural is None for fm in self.fingers)

    def _compiled_system(self, items, u, jacobian: bool):
        """``compiled.system_residual_jacobian`` at u (n,): R and (jacobian) J, else None."""
        sizes, n = self.layout(items)
        (k0, f0), (k1, f1) = _codes(items[0]), _codes(items[1])
        tau, S, P, _ = _spectral_tools(SPECTRAL_NODES)
        o, (a, b) = self.outline, self.fingers
        R = np.empty(n)
        J = np.zeros((n, n)) if jacobian else np.zeros((1, 1))
        system_residual_jacobian(
            np.ascontiguousarray(u, dtype=float),
            self.pose0.astype(float),
            np.array(self.free_pose, dtype=np.int64),
            float(self.spring),
            np.asarray(self.anchor, dtype=float),
            k0,
            f0,
            a.packed,
            a.packed_pieces,
            k1,
            f1,
            b.packed,
            b.packed_pieces,
            o.packed,
            o.local_vertices,
            o.side_lengths,
            _GL_X,
            _GL_W,
            tau,
            S,
            P,
            _spectral_settings(),
            FD_STEP,
            sizes[0],
            sizes[1],
            jacobian,
            R,
            J,
        )
        return R, (J if jacobian else None)

    def residual(self, items, u_all):
        """All residuals for the unknown vectors u_all (n, B)."""
        if u_all.shape[1] == 1 and self._compiled():
            return self._compiled_system(items, u_all[:, 0], False)[0][:, None]
        sizes, n = self.layout(items)
        B = u_all.shape[1]
        pose = np.repeat(self.pose0[:, None], B, axis=1).astype(float)
        for j, d in enumerate(self.free_pose):
            pose[d] = pose[d] + u_all[sum(sizes) + j]
        out, force, moment, start = [], np.zeros((2, B)), np.zeros(B), 0
        for k in range(2):
            r, f, m, _ = self.chain(k, items[k], u_all[start : start + sizes[k]], pose)
            start += sizes[k]
            out.append(r)
            force += f
            moment += m
        balance = np.stack([force[0], force[1], moment])[self.free_pose]
        if len(self.free_pose):
            balance = balance - self.spring * (u_all[sum(sizes) :] - self.anchor[:, None])
        return np.vstack(out + [balance]) if len(self.free_pose) else np.vstack(out)

    def jacobian(self, items, u):
        """Residual at u (n,) and its Jacobian: compiled finite differences where the compiled
        chain applies; otherwise, per finger, the exact derivatives of ``chain_tangent`` where it
        covers the finger's chain (a sliding grip on points and corners), else finite differences
        in one batch."""
        if self._compiled():
            return self._compiled_system(items, u, True)
        sizes, n = self.layout(items)
        npose = len(self.free_pose)
        offsets = [0, sizes[0]]
        pose_at = sum(sizes)
        R = np.zeros(n)
        J = np.zeros((n, n))
        base_pose = self.pose0.astype(float).copy()
        for j, d in enumerate(self.free_pose):
            base_pose[d] += u[pose_at + j]
        fb = np.zeros((2, 3))
        fcols = []
        for k in range(2):
            own = list(range(offsets[k], offsets[k] + sizes[k]))
            cols = own + list(range(pose_at, pose_at + npose))
            if self.tangent_applies(k, items[k]):  # exact derivatives where the chain has them
                r, dr, f, df, m, dm = self.chain_tangent(k, items[k], u[own], base_pose)
                picked = list(range(sizes[k])) + [sizes[k] + d for d in self.free_pose]
                R[own] = r
                J[np.ix_(own, cols)] = dr[:, picked]
                fb[k] = [f[0], f[1], m]
                fcols.append((cols, np.vstack([df, dm[None]])[:, picked]))
                continue
            steps = FD_STEP * (1.0 + np.abs(u[cols]))
            U = np.repeat(u[:, None], len(cols) + 1, axis=1)
            U[cols, np.arange(1, len(cols) + 1)] += steps
            pose = np.repeat(base_pose[:, None], len(cols) + 1, axis=1)
            for j, d in enumerate(self.free_pose):
                pose[d] = base_pose[d] + (U[pose_at + j] - u[pose_at + j])
            r, f, m, _ = self.chain(k, items[k], U[own], pose)
            R[own] = r[:, 0]
            J[np.ix_(own, cols)] = (r[:, 1:] - r[:, :1]) / steps
            bal = np.stack([f[0], f[1], m])
            fb[k] = bal[:, 0]
            fcols.append((cols, (bal[:, 1:] - bal[:, :1]) / steps))
        if npose:
            rows = list(range(pose_at, pose_at + npose))
            R[rows] = (fb[0] + fb[1])[self.free_pose] - self.spring * (u[pose_at:] - self.anchor)
            J[rows, rows] -= self.spring
            for cols, d in fcols:
                J[np.ix_(rows, cols)] += d[self.free_pose]
        return R, J

    def _finite_jacobian(self, items, u):
        """``jacobian`` with numpy's overflow and invalid-value warnings off: a wild iterate's rods
        may integrate to inf or NaN, which ``newton`` rejects (its line search backs off, and at the
        start a ConvergenceError says so), never passes on."""
        with np.errstate(over="ignore", invalid="ignore"):
            R, J = self.jacobian(items, u)
        return R, J

    @staticmethod
    def _monotone(J, r_trial, du, alpha) -> bool:
        """Deuflhard's natural monotonicity test: the simplified Newton correction at the trial
        point, J^-1 R(trial) with the last Jacobian, shorter than (1 - alpha / 4) times the step.
        It accepts the full steps of a stiff shooting problem (a loaded free piece turns a small
        change of its base force into a large miss at its end) whose residual norm first grows."""
        try:
            simplified = np.linalg.solve(J, r_trial)
        except np.linalg.LinAlgError:
            return False
        return bool(np.linalg.norm(simplified) <= (1.0 - 0.25 * alpha) * np.linalg.norm(du))

    def newton(self, items, u, monotone=False):
        """Newton's method from u: full steps while the residual stays within NEWTON_GROWTH of the
        last (the first steps after a change of stroke or contact set may raise it), halved steps
        otherwise. monotone: u solves the same contact set at a nearby stroke, and a step that
        raises the residual up to MONOTONE_GROWTH is taken where it passes the natural
        monotonicity test (after a change of contact set it led the default ellipse astray)."""
        R, J = self._finite_jacobian(items, u)
        norm = float(np.linalg.norm(R))
        if not (np.isfinite(norm) and np.all(np.isfinite(J))):
            raise ConvergenceError("the residual or its Jacobian is not finite at the start", norm)
        norms = [norm]
        for _ in range(NEWTON_MAX):
            if np.max(np.abs(R)) < NEWTON_TOL:
                return u, float(np.max(np.abs(R)))
            if len(norms) > NEWTON_STALL + 2 and min(norms[-NEWTON_STALL:]) > 0.5 * min(norms[:-NEWTON_STALL]):
                raise ConvergenceError(
                    f"Newton stalled at residual {float(np.max(np.abs(R))):.3g} "
                    f"({NEWTON_STALL} steps without halving it)",
                    norm,
                )
            try:
                du = np.linalg.solve(J, -R)
            except np.linalg.LinAlgError:
                du = np.linalg.lstsq(J, -R, rcond=None)[0]
            alpha = 1.0
            while True:  # the line search by residuals alone; the Jacobian only where a step is taken
                trial = u + alpha * du
                with np.errstate(over="ignore", invalid="ignore"):
                    r_trial = self.residual(items, trial[:, None])[:, 0]
                nt = float(np.linalg.norm(r_trial))
                if np.isfinite(nt) and float(np.max(np.abs(r_trial))) < NEWTON_TOL:
                    return trial, float(np.max(np.abs(r_trial)))  # (no Jacobian at the answer)
                if np.isfinite(nt) and (
                    nt < NEWTON_GROWTH * norm
                    or (monotone and nt < MONOTONE_GROWTH * norm and self._monotone(J, r_trial, du, alpha))
                ):
                    Rt, Jt = self._finite_jacobian(items, trial)
                    if np.all(np.isfinite(Jt)):
                        break
                alpha *= 0.5
                if alpha < 1.0 / 64:
                    raise ConvergenceError(f"Newton's steps stopped lowering the residual {norm:.3g}", norm)
            floor = min(NEWTON_FLOOR * max(1.0, float(np.max(np.abs(trial)))), NEWTON_FLOOR_MAX)
            stalled = (  # a step of round-off size that no longer halves a residual of round-off size
                nt > 0.5 * norm and float(np.max(np.abs(Rt))) < floor and float(np.max(np.abs(alpha * du))) < floor
            )
            u, R, J, norm = trial, Rt, Jt, nt
            norms.append(norm)
            if stalled:  # the integration's round-off floor, above NEWTON_TOL
                return u, float(np.max(np.abs(R)))
        if np.max(np.abs(R)) < NEWTON_TOL:
            return u, float(np.max(np.abs(R)))
        raise ConvergenceError(f"Newton stopped at residual {float(np.max(np.abs(R))):.3g}", norm)


# ----------------------------------------------------------------------------- results


@dataclass(frozen=True)
class ExactContact(ReadOnlyArrays):
    """One contact of a finger (caller's units). kind: "point", "arc" or "corner". s_start, s_end:
    where it begins and ends on the finger's centreline (equal for a point or corner). force: a
    point's or corner's force (along the object's outward normal, resp. the finger's surface normal;
    >= 0). force_start, force_end: an arc's end point forces. tension_start: T at the arc's start.
    s, pressure: the arc's samples of the contact pressure p(s) (force per length, >= 0; empty for a
    point). normal_force: the contact's whole normal force (points: force; arcs: both end forces
    plus the integral of p). feature: "ellipse", "side j" or "corner i" of the object."""

    kind: str
    s_start: float
    s_end: float
    force: float
    force_start: float
    force_end: float
    tension_start: float
    s: np.ndarray
    pressure: np.ndarray
    normal_force: float
    feature: str
    friction_force: np.ndarray = field(default_factory=lambda: np.zeros(2))
    """The contact's Coulomb friction force on the finger (2,; zero unless the object slides)."""

    def __post_init__(self):
        freeze_arrays(self)


@dataclass(frozen=True)
class ExactFinger(ReadOnlyArrays):
    """One finger of the exact grip (caller's units): samples ``s``, ``points`` (M, 2) centreline,
    ``theta`` (rad, modulo 2 pi: a contact arc takes the object's tangent angle, so theta may jump
    by 2 pi there; np.unwrap before differencing it), ``M`` and ``surface`` (M, 2, the centreline
    offset by t/2 towards the object); ``contacts`` in order of s; ``base_force`` Q(0) (what the
    base exerts is -Q(0)), ``drive_force`` Q(L) (the drive's force on the finger);
    ``strain_energy``; ``normal_force`` the sum of its contacts' normal forces."""

    s: np.ndarray
    points: np.ndarray
    theta: np.ndarray
    M: np.ndarray
    surface: np.ndarray
    contacts: tuple[ExactContact, ...]
    base_force: np.ndarray
    drive_force: np.ndarray
    strain_energy: float
    normal_force: float

    def __post_init__(self):
        freeze_arrays(self)


@dataclass(frozen=True)
class Admissibility:
    """The residuals the active set was accepted on (caller's units): min_gap (least distance of a
    free piece's surface, or a polygon's vertex, from the other body; >= -GAP_TOL L), min_pressure
    (least arc pressure), min_point_force (least point or arc-end force), newton_residual
    (nondimensional), contact_sets (how many sets were tried), stable (a free object: every
    eigenvalue of the symmetric part of d(resultant)/d(pose) with the fingers in equilibrium,
    pose_stiffness (force / length, force / rad), is negative, so a displaced object is pushed back;
    a held one: True). A free object found at an unstable equilibrium (the default gripper's
    upright ellipse) is led along its unstable mode to a stable state (that ellipse: turned to
    0.437 rad); only where none is found is the unstable equilibrium returned, with stable False:
    its forces hold only while nothing disturbs it."""

    min_gap: float
    min_pressure: float
    min_point_force: float
    newton_residual: float
    contact_sets: int
    stable: bool = True
    pose_stiffness: tuple[float, ...] = ()


@dataclass(frozen=True)
class ExactGrip(HasContact):
    """The exact grip (``solve_grip(method="exact")``), with ``GripPrediction``'s names: contact (the
    ``ContactMeasure`` of docs/model.md's geometric definition, read by contact_length,
    contact_lengths, contact_intervals), normal_force_total (both fingers), holding_force_z =
    mu * normal_force_total, object_pose (x, y, angle of the centre), drive_force (x force of the
    drive carriage on the fingers), loaded; plus fingers (``ExactFinger``: contact arcs, pressure,
    point forces), holder_force (force (2,) and moment the holder exerts on the object; zero when it
    is free) and admissibility."""

    config: GripperConfig
    shape: Ellipse | Polygon
    preload: float
    stroke: float
    fingers: tuple[ExactFinger, ExactFinger]
    object_pose: tuple[float, float, float]
    normal_force_total: float
    holding_force_z: float
    drive_force: float
    contact: ContactMeasure
    loaded: bool
    holder_force: tuple[np.ndarray, float]
    admissibility: Admissibility
    held_shape: Ellipse | Polygon | None = field(default=None, repr=False)
    method: str = "exact"
    hold: tuple[bool, bool] = (False, False)
    """(hold_pose, hold_angle) as solved."""
    natural_moment: tuple | None = field(default=None, repr=False)
    """The fingers' ``NaturalMoment`` pair (None each, or None: the planar rod) as solved."""

    @property
    def strain_energy(self) -> float:
        """Strain energy of both fingers (force * length)."""
        return self.fingers[0].strain_energy + self.fingers[1].strain_energy

    @property
    def centerlines(self) -> tuple[np.ndarray, np.ndarray]:
        return self.fingers[0].points, self.fingers[1].points

    def object_resultant(self) -> tuple[np.ndarray, float]:
        """Resultant force (2,) and moment about the object's centre of the finger forces on the
        object (force, force * length): zero in equilibrium unless the pose is held."""
        f, m = self.holder_force
        return -np.asarray(f), -m


# ----------------------------------------------------------------------------- the active set


@dataclass
class _Solved:
    u: np.ndarray
    residual: float
    records: list
    pose: np.ndarray


def _feature_text(feature) -> str:
    return "ellipse" if feature[0] == "ellipse" else f"{feature[0]} {feature[1]}"


def _spectral_settings() -> np.ndarray:
    """(SPECTRAL_REACH, SPECTRAL_PARTS_MAX, SPECTRAL_TOL, SPECTRAL_NEWTON_MAX) for the compiled
    chain, read when called (tests change them)."""
    return np.array([SPECTRAL_REACH, SPECTRAL_PARTS_MAX, SPECTRAL_TOL, SPECTRAL_NEWTON_MAX], dtype=float)


def _codes(items) -> tuple[np.ndarray, np.ndarray]:
    """A finger's contacts for the compiled chain: their kinds (compiled.POINT, ARC, CORNER) and
    features (a polygon's side or corner index; 0 on an ellipse)."""
    kinds = np.array([_KIND_CODES[it.kind] for it in items], dtype=np.int64)
    features = np.array([it.feature[1] if len(it.feature) > 1 else 0 for it in items], dtype=np.int64)
    return kinds, features


def _signature(items) -> tuple:
    """A contact set's kinds and features, finger by finger."""
    return tuple(tuple((it.kind, it.feature) for it in its) for its in items)


def _seed(outline: _Outline, s: float, point: np.ndarray, theta: float, pose: np.ndarray) -> _Item:
    """A zero-force contact at arc length s whose surface point is ``point`` (2,) and tangent angle
    ``theta``, on the nearest feature of the outline; a polygon side the rod crosses at more than
    SIDE_SEED_ANGLE gives its nearer corner instead (a rod can lie tangent only to a side it runs
    along)."""
    near = outline.nearest(point[:, None], pose)[0]
    if near[0] == "ellipse":
        return _Item("point", ("ellipse",), [s, near[1], 0.0])
    if near[0] == "corner":
        return _Item("corner", ("corner", near[1]), [s, 0.0])
    j, sigma = near[1], near[2]
    v = outline.vertices(pose[:, None])[..., 0]
    edge = v[(j + 1) % len(v)] - v[j]
    if abs(math.sin(theta - math.atan2(edge[1], edge[0]))) > math.sin(SIDE_SEED_ANGLE):
        corner = j if sigma < 0.5 * outline.side_lengths[j] else (j + 1) % len(v)
        return _Item("corner", ("corner", corner), [s, 0.0])
    return _Item("point", ("side", j), [s, sigma, 0.0])


class _Grip:
    """The active-set loop around ``_System``, continued in the stroke from where the object is
    first touched to the grip stroke."""

    def __init__(self, config, shape, preload, hold_pose, hold_angle, hold_x=False, lines_of=None):
        self.config, self.shape, self.preload = config, shape, preload
        self.hold = (bool(hold_pose), bool(hold_angle))
        self.natural_moment = None
        """The caller's ``NaturalMoment`` pair behind ``natural`` (None: none)."""
        L, EI = config.finger.length, config.finger.EI
        self.L, self.EI = L, EI
        self.stroke = config.stroke + preload
        self.outline = _Outline(shape, L)
        free = [] if hold_pose else [0, 1, 2]
        if 2 in free and (self.outline.circle or hold_angle):
            free.remove(2)
        if hold_x and 0 in free:
            free.remove(0)
        self.free_pose = free
        self.natural = (None, None)
        """The fingers' natural moments (``_NaturalMoment`` or None each)."""
        self.tried = 0
        self.spring = 0.0
        self.pose_stiffness = np.zeros(0)
        self.record_density = GAP_SAMPLES_PER_L
        """Samples per L of the recorded chains (``_System.record_density``)."""
        self._bend_lines: dict = {} if lines_of is None else lines_of._bend_lines
        """The free bend lines solved so far, by stroke (lines_of: shared with that grip of the
        same gripper)."""
        self._last_lines = None
        self._samples: dict = {} if lines_of is None else lines_of._samples
        """``_free_samples`` of those bend lines."""
        self.at(preload)

    def at(self, preload: float) -> None:
        """Set the system up at the stroke d + preload (the fingers' supports and free bend lines)."""
        L, EI = self.L, self.EI
        self.stroke_now = self.config.stroke + preload
        lines = self._bend_lines.get(self.stroke_now)
        if lines is None:  # warm-started from the last stroke's (the same bend lines to their tolerance)
            lines = bend_lines(self.config.with_stroke(self.stroke_now), guess=self._last_lines)
            self._bend_lines[self.stroke_now] = lines
        self._last_lines = lines
        upper, lower = lines
        center = self.outline.c0
        fingers = []
        for bend in (upper, lower):
            i = int(np.argmin(np.hypot(bend.x / L - center[0], bend.y / L - center[1])))
            t = np.array([math.cos(bend.theta[i]), math.sin(bend.theta[i])])
            side = 1.0 if _cross(t, center - np.array([bend.x[i], bend.y[i]]) / L) < 0 else -1.0
            fingers.append(_FingerModel(bend, L, EI, side))
        for fm, m0 in zip(fingers, self.natural):
            fm.natural = m0
        self.system = _System(fingers, self.outline, list(self.free_pose), np.zeros(3))
        self.system.spring = self.spring
        self.system.anchor = np.zeros(len(self.free_pose))
        self.system.record_density = self.record_density

    def least_gap(self, preload: float) -> float:
        """Least gap (in L) between the object at its placed pose and the free fingers at d + preload."""
        self.at(preload)
        out = math.inf
        held = self.outline.held(np.zeros(3))
        for fm in self.system.fingers:
            s, X = self._free_samples(fm.bend)
            gap = held.signed_distance(self._surface(fm, X).T * self.L) / self.L
            i = int(np.argmin(gap))  # refined between its neighbours
            fine = np.linspace(s[max(i - 1, 0)], s[min(i + 1, len(s) - 1)], LEAST_GAP_REFINE) * self.L
            st = fm.bend.at(fine)
            X_fine = np.stack([st.x / self.L, st.y / self.L, st.theta])
            fine_gap = held.signed_distance(self._surface(fm, X_fine).T * self.L) / self.L
            out = min(out, float(np.min(gap)), float(np.min(fine_gap)))
        return out

    # the unknown vector <-> items
    def pack(self, items, bases, pose_offsets):
        parts = []
        for k in range(2):
            parts.append(bases[k])
            for it in items[k]:
                parts.append(it.values)
        parts.append(pose_offsets)
        return np.concatenate([np.asarray(p, dtype=float) for p in parts])

    def unpack(self, items, u):
        idx, bases = 0, []
        for k in range(2):
            bases.append(list(u[idx : idx + 3]))
            idx += 3
            for it in items[k]:
                it.values = list(u[idx : idx + it.size])
                idx += it.size
        return bases, u[idx:]

    def pose_of(self, offsets):
        """The object's pose (offsets from its placed pose) for the free coordinates' ``offsets``."""
        pose = np.asarray(self.system.pose0, dtype=float).copy()
        for j, d in enumerate(self.system.free_pose):
            pose[d] += offsets[j]
        return pose

    def start_slide(self, solved: _Solved) -> list:
        """After ``solve``: the object's x becomes prescribed at its present value (its y and angle
        stay free unless held) for ``slide_to``; returns the state to slide from."""
        bases, off = self.unpack(self.items, solved.u)
        pose = self.pose_of(off)
        free = [d for d in self.free_pose if d != 0]
        self.free_pose = self.system.free_pose = free
        self.system.pose0 = pose
        self.system.anchor = np.zeros(len(free))
        self.pose_stiffness = np.zeros(0)
        return [self.items, bases, np.zeros(len(free))]

    def slide_to(self, state: list, x: float, mu: float, motion: float) -> tuple[_Solved, list]:
        """The grip with the object's x at ``x`` (an offset from its placed pose, in L) while it
        slides along ``motion`` (-1: -x) against Coulomb friction ``mu``, from ``state``."""
        if any(m0 is not None for m0 in self.natural):
            raise ParameterError(
                "natural_moment", "set", "none while the object slides (friction with it is not modelled)"
            )
        self.system.pose0[0] = x
        self.system.mu, self.system.slip = mu, motion
        solved, items, bases, offsets = self._active_set(*state)
        self.items = items
        return solved, [items, bases, offsets]

    def _free_samples(self, bend: BendLine):
        """Arc lengths and (x, y, theta) (in L) of the free bend line at COARSE_GAP_SAMPLES_PER_L
        (for contact seeds and the least gap, which refines its minimum)."""
        if id(bend) in self._samples:
            return self._samples[id(bend)][1]
        s = np.linspace(0.0, bend.finger.length, int(COARSE_GAP_SAMPLES_PER_L * bend.finger.length / self.L) + 1)
        st = bend.at(s)
        out = s / self.L, np.stack([st.x / self.L, st.y / self.L, st.theta])
        self._samples[id(bend)] = (bend, out)  # (the bend line kept: its id stays its own)
        return out

    def _surface(self, fm, X):
        nl = np.stack([-np.sin(X[2]), np.cos(X[2])])
        return X[:2] - fm.side * fm.h * nl

    def _penetrations(self, fm, samples, pose, corners=None):
        """Seeds for the stretches of the finger's surface samples that lie inside the object: a
        polygon's vertices past the surface within a stretch give corner contacts there (a rod
        lying over a side's end touches the corner, not the side), otherwise one contact at the
        stretch's deepest point. ``corners``: those vertices as ``_vertices_past`` gives them (None:
        found here, none in contact yet)."""
        s, X = samples
        surf = self._surface(fm, X)
        gap = self.outline.held(pose).depth_inside(surf.T * self.L) / self.L
        out = []
        inside = gap < -GAP_TOL
        if not np.any(inside):
            return out
        if corners is None:
            corners = self._vertices_past(fm, s, X, pose) if self.outline.kind == "polygon" else []
        edges = np.flatnonzero(np.diff(np.concatenate([[0], inside.astype(int), [0]])))
        for a, b in zip(edges[::2], edges[1::2]):
            here = [it for j, it in corners if a <= j < b]
            if here:
                out += here
                continue
            i = a + int(np.argmin(gap[a:b]))
            out.append(_seed(self.outline, float(s[i]), surf[:, i], float(X[2, i]), pose))
        return out

    def solve(self) -> _Solved:
        """The admissible grip (the free fingers when the object is not touched at the grip stroke)."""
        from scipy.optimize import brentq

        if self.least_gap(self.preload) >= -GAP_TOL:
            self.free_pose = self.system.free_pose = []
            free_bases = [list(fm.base_guess) for fm in self.system.fingers]
            solved, self.items, _, _ = self._active_set([[], []], free_bases, np.zeros(0))
            return solved
        self.spring = RELEASE_SPRINGS[0] * 10.0 if self.free_pose else 0.0
        try:  # the whole way at once where it converges (most grips)
            solved, items, bases, offsets = self._direct()
        except ConvergenceError:
            start = 0.0  # the stroke of first touch, d + start (needed only here)
            if self.least_gap(0.0) > GAP_TOL:  # (an object placed touching the unloaded fingers is touched at once)
                start = float(brentq(self.least_gap, 0.0, self.preload, xtol=1e-12 * self.L))
            try:  # halved steps (the whole way, tried above, counts as the first halving)
                solved, items, bases, offsets = self._continuation(
                    start, [0.5, 1.0], keep_halved=True, halvings=CONTINUATION_HALVINGS - 1
                )
            except ConvergenceError:  # the fixed strokes, each halved where it fails
                solved, items, bases, offsets = self._continuation(start, list(CONTINUATION_STROKES), keep_halved=False)
        if self.free_pose:  # release the object from its spring: at once, or else in steps
            self.record_density = self.system.record_density = GAP_SAMPLES_PER_L
            self.spring = self.system.spring = 0.0
            try:
                solved, items, bases, offsets = self._active_set(items, bases, offsets)
            except ConvergenceError:
                for spring in RELEASE_SPRINGS:
                    self.spring = self.system.spring = spring
                    try:
                        solved, items, bases, offsets = self._active_set(items, bases, offsets)
                    except ConvergenceError as err:
                        raise ConvergenceError(
                            f"releasing the object (spring {spring:g} EI/L^3): {err.message}", err.residual
                        ) from None
        self.pose_stiffness, modes = self._pose_modes(items, solved.u)
        first = (solved, items, self.pose_stiffness)
        for _ in range(DESCENTS):
            if not (self.free_pose and np.max(self.pose_stiffness) > 0.0):
                break
            found = self._descend(offsets, modes, items, bases)
            if found is None:
                break
            solved, items, bases, offsets = found
            self.pose_stiffness, modes = self._pose_modes(items, solved.u)
        if self.free_pose and np.max(self.pose_stiffness) > 0.0:  # no stable state: the first equilibrium
            solved, items, self.pose_stiffness = first
        self.items = items
        return solved

    def _direct(self):
        """The grip stroke solved at once from the load condition's bend line there, from its
        point seeds (as ``_continuation`` returns it)."""
        return self._continuation(self.preload, [1.0], keep_halved=False, halvings=0)

    def _continuation(self, start: float, lams: list, keep_halved: bool, halvings: int = CONTINUATION_HALVINGS):
        """The grip continued from first touch (the stroke d + ``start``) through the strokes
        ``lams`` (fractions of the way to the grip stroke), each solve from the last one solved. A
        stroke whose contact sets fail is halved towards the last one solved, ``halvings`` times in
        all; keep_halved: the strokes after it keep the halved step (else the list goes
        on). Returns the last stroke's solution, contact set, base unknowns and pose offsets."""
        items: list[list[_Item]] = [[], []]
        bases: list | None = None
        offsets = np.zeros(len(self.free_pose))
        done, failures = 0.0, 0
        solved_at: list = []  # (lam, contact set, unknowns) of the last two strokes solved
        while lams:
            lam = lams[0]
            last = lam == 1.0 and not self.free_pose  # (a free object's answer is its release's)
            self.record_density = GAP_SAMPLES_PER_L if last else COARSE_GAP_SAMPLES_PER_L
            self.at(start + lam * (self.preload - start))
            if bases is None:
                bases = [list(fm.base_guess) for fm in self.system.fingers]
            try:
                solved, items_new, bases_new, offsets_new = self._predicted(solved_at, lam, items, bases, offsets)
            except ConvergenceError:
                if failures >= halvings:
                    raise
                failures += 1
                half = 0.5 * (lam - done)
                if keep_halved:
                    lams = [min(done + half * j, 1.0) for j in range(1, math.ceil((1.0 - done) / half - 1e-9) + 1)]
                else:
                    lams.insert(0, done + half)
                continue
            items, bases, offsets, done = items_new, bases_new, offsets_new, lam
            solved_at = [*solved_at[-1:], (lam, _signature(items), solved.u)]
            lams.pop(0)
        return solved, items, bases, offsets

    def _predicted(self, solved_at: list, lam: float, items, bases, offsets):
        """``_active_set`` at continuation parameter lam, from the secant through the last two
        strokes solved where both had this contact set (its error is second order in the step, so
        Newton starts close instead of wandering off the last stroke's solution); from the last
        stroke's solution where there is no secant or Newton fails from it."""
        if len(solved_at) == 2 and solved_at[0][1] == solved_at[1][1] == _signature(items):
            (lam0, _, u0), (lam1, _, u1) = solved_at
            guess = [[_Item(it.kind, it.feature, list(it.values), it.merged) for it in its] for its in items]
            guess_bases, guess_offsets = self.unpack(guess, u1 + (lam - lam1) / (lam1 - lam0) * (u1 - u0))
            try:
                return self._active_set(guess, guess_bases, np.asarray(guess_offsets))
            except ConvergenceError:
                pass
        return self._active_set(items, bases, offsets)

    def bend_naturally(self, solved: _Solved, fields) -> _Solved:
        """After ``solve``: the same grip with the fingers' natural moments ``fields`` (two
        ``_NaturalMoment`` or None), continued from the present ones in NATURAL_STEPS equal steps
        (halved where a step's contact sets fail), on the present branch (no new stable-state search)."""
        bases, offsets = self.unpack(self.items, solved.u)
        state = (self.items, bases, np.asarray(offsets))
        old = self.natural
        lams, done, depth = list(np.linspace(0.0, 1.0, NATURAL_STEPS + 1)[1:]), 0.0, 0
        while lams:
            lam = lams[0]
            for fm, a, b in zip(self.system.fingers, old, fields):
                fm.natural = None if a is None and b is None else _Blend(a, b, lam)
            try:
                solved, *rest = self._active_set(*state)
            except ConvergenceError as err:
                if depth >= CONTINUATION_HALVINGS:
                    raise ConvergenceError(
                        f"bending by the natural moment ({lam:.3g} of it): {err.message}", err.residual
                    ) from None
                depth += 1
                lams.insert(0, 0.5 * (done + lam))
                continue
            state, done = tuple(rest), lam
            lams.pop(0)
        self.natural = tuple(fields)
        for fm, m0 in zip(self.system.fingers, self.natural):
            fm.natural = m0
        self.items = state[0]
        self.pose_stiffness, _ = self._pose_modes(self.items, solved.u)
        return solved

    def _pose_modes(self, items, u) -> tuple[np.ndarray, np.ndarray]:
        """Eigenvalues and eigenvectors of the symmetric part of d(resultant on the object)/d(pose)
        with the fingers kept in equilibrium (the Schur complement of the Newton Jacobian;
        nondimensional): all negative where the free object's equilibrium is stable (a displaced
        object is pushed back)."""
        npose = len(self.system.free_pose)
        if not npose or self.system.spring != 0.0:
            return np.zeros(0), np.zeros((0, 0))
        _, J = self.system._finite_jacobian(items, u)
        A, B, C, D = J[:-npose, :-npose], J[:-npose, -npose:], J[-npose:, :-npose], J[-npose:, -npose:]
        K = D - C @ np.linalg.solve(A, B)
        return np.linalg.eigh(0.5 * (K + K.T))

    def _descend(self, offsets, modes, items, bases):
        """From an unstable equilibrium of the free object (``offsets``, ``items``, ``bases``), the
        stable one it falls into along its unstable mode (towards the placed pose): the object held
        at poses DESCENT_STEP apart along the mode (each continued from the last, or solved afresh
        where that fails) until the fingers' resultant on it turns restoring; from that held state a spring
        (DESCENT_SPRING x the mode's stiffness) at that pose lets the object settle, and is then
        released through RELEASE_SPRINGS. None when no stable state is found within DESCENT_STEPS."""
        lam, vecs = self.pose_stiffness, modes
        v = vecs[:, int(np.argmax(lam))]
        if float(v @ (-offsets)) < 0.0:
            v = -v
        spring = DESCENT_SPRING * float(np.max(lam))
        eq = np.asarray(offsets, dtype=float).copy()
        try:
            last = (items, bases)
            for j in range(1, DESCENT_STEPS + 1):
                at = eq + j * DESCENT_STEP * v
                held = self._held_at(at, last)
                if held is None:
                    continue
                h_items, h_bases = last = held
                self.spring = self.system.spring = 0.0
                u = self.pack(h_items, h_bases, at)
                push = float(v @ self.system.residual(h_items, u[:, None])[-len(at) :, 0])
                if push < 0.0:  # the fingers push the object back: a stable state lies behind
                    break
            else:
                return None
            self.spring = self.system.spring = spring
            self.system.anchor = at
            solved, items, bases, offsets = self._active_set(h_items, h_bases, at)
            self.system.anchor = np.asarray(offsets, dtype=float).copy()
            settled = (solved, items, bases, offsets)
            try:  # released at once, or else in steps
                self.spring = self.system.spring = 0.0
                solved, items, bases, offsets = self._active_set(items, bases, offsets)
            except ConvergenceError:
                solved, items, bases, offsets = settled
                for k in RELEASE_SPRINGS:
                    self.spring = self.system.spring = min(k, spring)
                    solved, items, bases, offsets = self._active_set(items, bases, offsets)
        except ConvergenceError:
            solved = None
        if solved is not None and self.system.spring == 0.0:
            return solved, items, bases, offsets
        self.spring = self.system.spring = 0.0
        self.system.anchor = np.zeros(len(self.free_pose))
        return None

    def _held_at(self, offsets, start):
        """The grip with the object held at ``offsets`` from its placed pose: continued from
        ``start`` (contact items and base unknowns of a nearby pose; the outline's parameters are
        the object's own, so they carry over) or, where that fails, solved afresh from first
        touch. Its contact items and base unknowns, or None when it has no contact or does not
        converge."""
        pose = self.pose_of(offsets)
        moved = self.outline.held(pose)
        other = _Grip(self.config, moved, self.preload, True, True, lines_of=self)
        other.system.record_density = COARSE_GAP_SAMPLES_PER_L  # a step of the search, not its answer
        try:
            solved, other.items, _, _ = other._active_set(*start, np.zeros(0))
        except ConvergenceError:
            other.items = [[], []]
        if not any(other.items):
            try:
                other = _Grip(self.config, moved, self.preload, True, True, lines_of=self)
                solved = other.solve()
            except ConvergenceError:
                return None
        if not any(other.items):
            return None
        bases, _ = other.unpack(other.items, solved.u)
        return [[_Item(it.kind, it.feature, list(it.values), it.merged) for it in its] for its in other.items], bases

    def _active_set(self, items, bases, offsets):
        items = [[_Item(it.kind, it.feature, list(it.values), it.merged) for it in its] for its in items]
        seeds = [self._new_seeds(k, its) for k, its in enumerate(items)]
        continued = any(items) and not any(seeds)  # a solved contact set, at a nearby stroke or pose
        items = [sorted(its + new, key=lambda it: it.values[0]) for its, new in zip(items, seeds)]
        seen = set()
        last = "no contact set tried"
        onset = None  # the last solved set and its seed's index, while its mending seeded an arc at a point
        for attempt in range(ACTIVE_SET_MAX):
            self.tried += 1
            signature = _signature(items)
            if signature in seen:
                raise ConvergenceError(f"the contact sets cycle at {self._describe(items)} ({last})", float("nan"))
            seen.add(signature)
            u0 = self.pack(items, bases, offsets)
            try:
                u, norm = self.system.newton(items, u0, monotone=continued and attempt == 0)
            except ConvergenceError as err:
                if onset is None or onset[-1] + 1 >= len(ONSET_SEEDS):
                    raise ConvergenceError(f"{self._describe(items)}: {err.message}", err.residual) from None
                seen.discard(signature)  # the same set again, from a longer seed arc
                items, bases, offsets, records, pose, seed = onset
                items, last, _ = self._mend(items, records, pose, seed + 1)
                onset = (*onset[:5], seed + 1)
                continue
            bases, off = self.unpack(items, u)
            offsets = np.asarray(off)
            pose = self.pose_of(offsets)
            records = [
                self.system.chain(k, items[k], u_k[:, None], pose[:, None], record=True)[3]
                for k, u_k in enumerate(self._split(items, u))
            ]
            fix, last, seeded = self._mend(items, records, pose)
            if fix is None:
                return _Solved(u, norm, records, pose), items, bases, offsets
            onset = (items, bases, offsets, records, pose, 0) if seeded else None
            items = fix
        raise ConvergenceError(
            f"no admissible contact set after {ACTIVE_SET_MAX}: {self._describe(items)} ({last})", float("nan")
        )

    def _new_seeds(self, k, its):
        """Seeds for the stretches of finger k's load-condition bend line (at this stroke) that
        penetrate the object, away from its present contacts."""
        if its:
            return []
        fm = self.system.fingers[k]
        return self._penetrations(fm, self._free_samples(fm.bend), np.zeros(3))

    def _split(self, items, u):
        sizes, _ = self.system.layout(items)
        return [u[: sizes[0]], u[sizes[0] : sizes[0] + sizes[1]]]

    def _describe(self, items) -> str:
        parts = []
        for name, its in zip(("upper", "lower"), items):
            parts.append(f"{name}: " + (", ".join(it.label() for it in its) or "no contact"))
        return "contact set [" + "; ".join(parts) + "]"

    # admissibility and its mending
    def _mend(self, items, records, pose, onset=0):
        """The next contact set, or None when this one is admissible, and what was violated (and
        whether it seeded an arc where a point was); a point that becomes an arc is seeded
        ONSET_SEEDS[onset] long on each side."""
        new = [list(its) for its in items]
        # 1 pulling point forces: drop each finger's worst
        said = []
        for k, rec in enumerate(records):
            worst = None
            for i, c in enumerate(rec["contacts"]):
                f = c["force"] if c["kind"] != "arc" else min(c["force_start"], c["force_end"], _arc_pressure(c).min())
                if f < -FORCE_TOL and (worst is None or f < worst[0]):
                    worst = (f, i, c)
            if worst is None:
                continue
            f, i, c = worst
            it = new[k][i]
            lifted = _lifted_middle(c) if c["kind"] == "arc" and c["length"] > 4.0 * ARC_SEED else None
            ends = _pressed_ends(c) if c["kind"] == "arc" and lifted is None else None
            if ends is not None:
                new[k][i : i + 1] = [_Item("point", it.feature, part) for part in ends]
                said.append(f"the {it.label()} pulls all along ({f:.3g} EI/L^2): a point contact at each end")
            elif lifted is not None:
                new[k][i : i + 1] = [_Item(kind, it.feature, part) for kind, part in lifted]
                said.append(f"the middle of the {it.label()} lifts off ({f:.3g} EI/L^2): an arc on each side of it")
            elif c["kind"] == "arc" and it.merged and c["length"] > 4.0 * ARC_SEED:
                fm = self.system.fingers[k]
                (sa, sb), ell = c["sigma"], c["length"]
                dsig = 2.0 * ARC_SEED * (sb - sa) / ell  # the curve's parameter per length along the arc
                first = [c["s"], sa, sa + dsig, 0.5 * c["force_start"]]
                second = [c["s"] + ell - 2.0 * ARC_SEED, sb - dsig, sb, c["force_end"]]
                new[k][i : i + 1] = [_Item("arc", it.feature, first), _Item("arc", it.feature, second)]
                said.append(f"the {it.label()} pulls ({f:.3g} EI/L^2): an arc at each of its ends instead")
            elif c["kind"] == "arc":
                sig = 0.5 * (c["sigma"][0] + c["sigma"][1])
                new[k][i] = _Item("point", it.feature, [c["s"] + 0.5 * c["length"], sig, 0.0])
                said.append(f"the {it.label()} pulls ({f:.3g} EI/L^2): it becomes a point")
            else:
                del new[k][i]
                said.append(f"the {it.label()} pulls ({f:.3g} EI/L^2): dropped")
        if said:
            return new, "; ".join(said), False
        # 2 order of the contacts along each finger, arcs of positive length, sides within their ends
        for k, rec in enumerate(records):
            fm = self.system.fingers[k]
            end = 0.0
            for i, c in enumerate(rec["contacts"]):
                it = new[k][i]
                if i and c["s"] < end - GAP_TOL and c["feature"] == new[k][i - 1].feature:
                    prev = new[k][i - 1]
                    tail = [c["sigma"], c["force"]] if c["kind"] == "point" else list(it.values[2:])
                    if prev.kind == "arc":
                        merged = prev.values[:2] + tail
                    else:
                        merged = [prev.values[0], prev.values[1]] + tail
                    new[k][i - 1 : i + 1] = [_Item("arc", it.feature, merged)]
                    return new, f"the {prev.label()} and the {it.label()} overlap: one arc", False
                if c["s"] < end - GAP_TOL:
                    raise ConvergenceError(
                        f"{self._describe(items)}: the contacts overlap on the finger at s = {c['s']:.4g}", 0.0
                    )
                ell = c.get("length", 0.0)
                if ell < -GAP_TOL:
                    new[k][i] = _Item("point", it.feature, [c["s"], c["sigma"][0], 0.0])
                    return new, f"the {it.label()} has a negative length: it becomes a point", False
                if c["kind"] == "arc" and c["feature"][0] == "ellipse" and fm.edges_inside(c["s"], c["s"] + ell):
                    raise ConvergenceError(
                        f"{self._describe(items)}: the curved arc at s = {c['s']:.4g} crosses a stiffness edge", 0.0
                    )
                if c["feature"][0] == "side":
                    j = c["feature"][1]
                    lj = self.outline.side_lengths[j]
                    sig = c["sigma"] if c["kind"] == "arc" else (c["sigma"], c["sigma"])
                    for sg in sig:
                        if sg < -GAP_TOL or sg > lj + GAP_TOL:
                            corner = j if sg < 0 else (j + 1) % len(self.outline.side_lengths)
                            new[k][i] = _Item(
                                "corner",
                                ("corner", corner),
                                [c["s"], max(c["force"] if c["kind"] != "arc" else c["force_start"], 0.0)],
                            )
                            why = f"the {it.label()} runs off side {j}: a corner contact at vertex {corner}"
                            return new, why, False
                end = c["s"] + ell
            if end > fm.length + GAP_TOL:
                raise ConvergenceError(f"{self._describe(items)}: a contact lies beyond the finger's end", 0.0)
        # 3 a point contact where the rod curves into the object becomes an arc (two such points
        # with the rod between them lying on the curve: one arc between them)
        seeded = False
        for k, rec in enumerate(records):
            cs = rec["contacts"]
            fm = self.system.fingers[k]
            for i, c in enumerate(cs):
                if c["kind"] != "point" or c["curvature_margin"] >= -CURVATURE_TOL:
                    continue
                it = new[k][i]
                nxt = cs[i + 1] if i + 1 < len(cs) else None
                if (
                    nxt is not None
                    and nxt["kind"] == "point"
                    and nxt["feature"] == c["feature"]
                    and nxt["curvature_margin"] < -CURVATURE_TOL
                    and self._largest_gap(fm, rec, c["s"], nxt["s"], pose) < MERGE_GAP
                ):
                    merged = [c["s"], c["sigma"], nxt["sigma"], nxt["force"]]
                    new[k][i : i + 2] = [_Item("arc", it.feature, merged, merged=True)]
                    said.append(f"the {it.label()} and the next curve into the object: one arc between them")
                    break
                speed = self.outline.curve(it.feature, np.array([c["sigma"]]), np.zeros((3, 1)), fm.h)[4][0]
                half = ONSET_SEEDS[onset]
                dsig = half * fm.side / speed  # sigma decreases along s when the object is on the right
                seed = [c["s"] - half, c["sigma"] + dsig, c["sigma"] - dsig, self._end_force(fm, it, c, half, dsig)]
                new[k][i] = _Item("arc", it.feature, seed)
                said.append(f"the {it.label()} curves into the object: it becomes an arc")
                seeded = True
                break
        if said:
            return new, "; ".join(said), seeded
        # 4 penetration of the free pieces, and of polygon vertices into the fingers
        for k, rec in enumerate(records):
            fm = self.system.fingers[k]
            s = np.concatenate([p[0] for p in rec["pieces"]])
            X = np.concatenate([p[1] for p in rec["pieces"]], axis=1)
            used = {c["feature"][1] for c in rec["contacts"] if c["kind"] == "corner"}
            corners = self._vertices_past(fm, s, X, pose, used) if self.outline.kind == "polygon" else []
            found = self._penetrations(fm, (s, X), pose, corners) + [it for _, it in corners]
            if found:
                add = found[0]
                new[k] = sorted(new[k] + [add], key=lambda it: it.values[0])
                said.append(f"the {'upper' if k == 0 else 'lower'} finger penetrates near s = {add.values[0]:.4f}")
        if said:
            return new, "; ".join(said), False
        return None, "admissible", False

    def _end_force(self, fm, it, c, half, dsig) -> float:
        """The end force that seeds the arc replacing point contact ``c`` (ending at its sigma -
        dsig): the one that leaves the rod's shear after the arc what it was after the point, so the
        short arc starts where the point was (the arc's own shear, -EI dk/ds, need not split the
        point's force in half: on an ellipse it does not)."""
        s_b = c["s"] + half
        _, _, _, dk, speed, _ = self.outline.curve(it.feature, np.array([c["sigma"] - dsig]), np.zeros((3, 1)), fm.h)
        V_b = -fm.stiffness(s_b) * dk[0] / speed[0] + float(fm.dm0(np.array([s_b]))[0])
        return fm.side * (V_b - c["shear_after"])

    def _largest_gap(self, fm, rec, s0, s1, pose) -> float:
        """Largest gap (in L) between the object and finger k's free surface on (s0, s1)."""
        s = np.concatenate([p[0] for p in rec["pieces"]])
        X = np.concatenate([p[1] for p in rec["pieces"]], axis=1)
        on = (s > s0) & (s < s1)
        if not np.any(on):
            return 0.0
        surf = self._surface(fm, X[:, on])
        return float(np.max(self.outline.held(pose).signed_distance(surf.T * self.L))) / self.L

    def _vertices_past(self, fm, s, X, pose, used=()):
        """(sample index, corner seed) for each polygon vertex not in ``used`` that lies past the
        finger's surface (inside the finger), at its nearest surface sample."""
        out = []
        verts = self.outline.vertices(pose[:, None])[..., 0]
        surf = self._surface(fm, X)
        nl = np.stack([-np.sin(X[2]), np.cos(X[2])])
        for i, v in enumerate(verts):
            if i in used:
                continue
            j = int(np.argmin(np.hypot(*(surf - v[:, None]))))
            if j == 0 or j == len(s) - 1:
                continue
            depth = float((v - surf[:, j]) @ (fm.side * nl[:, j]))
            if depth > GAP_TOL:  # the vertex is past the surface, inside the finger
                out.append((j, _Item("corner", ("corner", i), [float(s[j]), 0.0])))
        return out


def _pressed_ends(c) -> list | None:
    """An arc whose end forces press but whose pressure pulls all along it (a compressed rod on a
    convex object lifts off between two contacts): a point contact's unknowns at each end, carrying
    that end's force; None otherwise."""
    if min(c["force_start"], c["force_end"]) < -FORCE_TOL or np.any(_arc_pressure(c) >= -FORCE_TOL):
        return None
    s, _, _, _, _, _, sig = c["samples"]
    return [[c["s"], sig[0], c["force_start"]], [float(s[-1]), sig[-1], c["force_end"]]]


def _lifted_middle(c) -> list | None:
    """An arc whose end forces press but whose pressure is negative on a stretch of it: the items
    (kind, unknowns) on either side of that stretch, each an arc, or a point contact at the arc's
    end (carrying its end force) where the stretch reaches that end; None otherwise."""
    if min(c["force_start"], c["force_end"]) < -FORCE_TOL:
        return None
    s, _, _, _, _, _, sig = c["samples"]
    neg = np.flatnonzero(_arc_pressure(c) < -FORCE_TOL)
    last = len(s) - 1
    if not len(neg) or (neg[0] < 2 and neg[-1] > last - 2):
        return None
    a, b = neg[0] - 1, neg[-1] + 1
    if a >= 2:
        first = ("arc", [c["s"], sig[0], sig[a], 0.0])
    else:
        first = ("point", [c["s"], sig[0], c["force_start"]])
    if b <= last - 2:
        second = ("arc", [float(s[b]), sig[b], sig[-1], c["force_end"]])
    else:
        second = ("point", [float(s[-1]), sig[-1], c["force_end"]])
    return [first, second]


def _arc_tension(outline, feature, sig_a, sig_b, pose, h, EI, side, T_a, mu_slip):
    """The tension along an arc with Coulomb friction (nondimensional): T' = kappa V - f_t with the
    friction load f_t = mu sign(slip t_x) p along the rod, p = T k + (dV/dsigma) / |c'|: a linear
    equation in T solved by its integrating factor on QUADRATURE_NODES Chebyshev-Lobatto nodes in
    sigma (a circle: T = T_a exp(-/+ mu s / R_c), the capstan law). Returns T at the nodes
    (n, B, ascending from sigma_a), the pressure there, the friction force on the finger (2, B)
    and the arc's normal load (the integral of p, B,)."""
    n = QUADRATURE_NODES
    x, D, w, _ = lobatto(n)
    B = np.size(sig_a)
    mid, half = 0.5 * (sig_a + sig_b), 0.5 * (sig_b - sig_a)
    sig = mid[None, :] + half[None, :] * x[:, None]
    _, tau, k, dk, speed, _ = outline.curve(feature, sig.ravel(), np.tile(pose, (1, n)), h)
    tau, k, dk, speed = (a.reshape(n, B) for a in (tau, k, dk, speed))
    V = -EI * dk / speed
    dV = (D @ V) / half[None, :]
    q = dV / speed
    theta = tau + (math.pi if side > 0 else 0.0)
    sense = np.sign(mu_slip * np.cos(theta))
    mu = abs(mu_slip)
    ds = -side * speed  # ds / dsigma
    A = -mu * sense * k * ds
    f = (-side * k * V - mu * sense * q) * ds
    S = np.asarray(antiderivative_matrix(n))  # from sigma_a, per unit of x
    G = (S @ A) * half[None, :]
    with np.errstate(over="ignore", invalid="ignore"):  # a wild Newton iterate: NaN, the line search backs off
        integral = (S @ (np.exp(-G) * f)) * half[None, :]
        T = np.exp(G) * (T_a[None, :] + integral)
    p = T * k + q
    length = np.abs(half) * speed  # |ds| per unit of x
    t_rod = np.stack([np.cos(theta), np.sin(theta)])
    friction = mu * np.einsum("j,cjb->cb", w, (sense * p * length)[None] * t_rod)
    load = np.einsum("j,jb->b", w, p * length)
    return T, p, friction, load


def _arc_natural(outline, feature, sig_a, sig_b, h, fm, s_a):
    """An arc's terms from finger fm's natural moment m0(s) (nondimensional, B columns): the
    integral of m0 dk/dsigma over sigma (the tension T' = theta' V picks up theta' m0'; by parts,
    the end terms are the caller's), the strain energy, the integral over s of M^2 / (2 EI) with
    M = -(EI side k (1 + eps0) + m0), and the arc's material length, the integral of the curve's
    length over 1 + eps0, all by Gauss-Legendre in sigma, s(sigma) = s_a - side * (curve length from
    sigma_a) (the strain's own shift of s is of second order in it)."""
    side = fm.side
    mid, half = 0.5 * (sig_a + sig_b), 0.5 * (sig_b - sig_a)
    sig = mid[None, :] + half[None, :] * _GL_X[:, None]  # (n, B)
    zero = np.zeros((3, sig.size))
    _, _, k, dk, speed, _ = outline.curve(feature, sig.ravel(), zero, h)
    ccw, _ = outline.length(feature, np.repeat(sig_a[None, :], QUADRATURE_NODES, axis=0).ravel(), sig.ravel(), h)
    s = np.repeat(s_a[None, :], QUADRATURE_NODES, axis=0).ravel() - side * ccw
    m0, EI, e = fm.m0(s), fm.stiffness_at(s), fm.stretch(s)
    k, dk, speed, m0, EI, e = (a.reshape(sig.shape) for a in (k, dk, speed, m0, EI, e))
    turn = half * (_GL_W @ (m0 * dk))
    energy = -0.5 * side * half * (_GL_W @ ((EI * k * e + side * m0) ** 2 / EI * speed / e))
    length = -side * half * (_GL_W @ (speed / e))
    return turn, energy, length


def _arc_pressure(c) -> np.ndarray:
    """p(s) on an arc's samples (nondimensional): T k + (dV/dsigma) / speed."""
    s, _, _, kc, V, speed, sig = c["samples"]
    dV = np.gradient(V, sig) if len(sig) > 2 and sig[-1] != sig[0] else np.zeros_like(V)
    return c["T"] * kc + dV / speed


def _arc_load(c, outline: _Outline, side: float, h: float) -> float:
    """The integral of p over an arc (nondimensional): -side [int T k speed dsigma + V_b - V_a],
    the first by Gauss-Legendre."""
    s0, s1 = c["sigma"]
    mid, half = 0.5 * (s0 + s1), 0.5 * (s1 - s0)
    sig = mid + half * _GL_X
    _, _, k, dk, speed, _ = outline.curve(c["feature"], sig, np.zeros((3, sig.size)), h)
    _, _, ka, dka, spa, _ = outline.curve(c["feature"], np.array([s0, s1]), np.zeros((3, 2)), h)
    T = c["tension_start"] - 0.5 * c["EI"] * (k * k - ka[0] ** 2)
    V = -c["EI"] * dka / spa
    return float(-side * (half * (_GL_W @ (T * k * speed)) + V[1] - V[0]))


def _finger_result(grip: _Grip, k: int, rec, pose) -> tuple[ExactFinger, float, float]:
    """Finger k's result in the caller's units, its least surface gap and least arc pressure."""
    fm, outline = grip.system.fingers[k], grip.outline
    L, EI = grip.L, grip.EI
    F_scale = EI / L**2
    parts = [(p[0], p[1][:4]) for p in rec["pieces"]]
    contacts = []
    min_p = math.inf
    for c in rec["contacts"]:
        if c["kind"] == "arc":
            s, cpt, tau, kc, V, speed, sig = c["samples"]
            theta = tau + (math.pi if fm.side > 0 else 0.0)
            theta = theta - 2 * math.pi * np.round((theta[0] - _theta_near(parts, c["s"])) / (2 * math.pi))
            parts.append((s, np.stack([cpt[0], cpt[1], theta, c["M"]])))
            p = _arc_pressure(c)
            min_p = min(min_p, float(p.min()))
            spread = c["load"] if c["load"] is not None else _arc_load(c, outline, fm.side, fm.h)
            load = spread + c["force_start"] + c["force_end"]
            contacts.append(
                ExactContact(
                    "arc",
                    c["s"] * L,
                    (c["s"] + c["length"]) * L,
                    0.0,
                    c["force_start"] * F_scale,
                    c["force_end"] * F_scale,
                    c["tension_start"] * F_scale,
                    s * L,
                    p * F_scale / L,
                    load * F_scale,
                    _feature_text(c["feature"]),
                    np.asarray(c["friction"]) * F_scale,
                )
            )
        else:
            contacts.append(
                ExactContact(
                    c["kind"],
                    c["s"] * L,
                    c["s"] * L,
                    c["force"] * F_scale,
                    0.0,
                    0.0,
                    0.0,
                    np.zeros(0),
                    np.zeros(0),
                    c["force"] * F_scale,
                    _feature_text(c["feature"]),
                    np.asarray(c["friction"]) * F_scale,
                )
            )
    order = np.argsort([p[0][0] for p in parts], kind="stable")
    s = np.concatenate([parts[i][0] for i in order])
    X = np.concatenate([parts[i][1] for i in order], axis=1)
    keep = np.concatenate([[True], np.diff(s) > 1e-13])
    s, X = s[keep], X[:, keep]
    surface = grip._surface(fm, X)
    free = np.concatenate([p[0] for p in rec["pieces"]])
    Xf = np.concatenate([p[1] for p in rec["pieces"]], axis=1)
    held = outline.held(pose)
    gap = float(np.min(held.signed_distance(grip._surface(fm, Xf).T * L))) / L if len(free) else math.inf
    finger = ExactFinger(
        s * L,
        X[:2].T * L,
        X[2].copy(),
        X[3] * EI / L,
        surface.T * L,
        tuple(contacts),
        rec["base_force"] * F_scale,
        rec["drive_force"] * F_scale,
        rec["strain_energy"] * EI / L,
        float(sum(c.normal_force for c in contacts)),
    )
    return finger, gap, min_p


def _theta_near(parts, s0: float) -> float:
    best = min(parts, key=lambda p: float(np.min(np.abs(p[0] - s0))))
    return float(best[1][2][int(np.argmin(np.abs(best[0] - s0)))])


def solve_exact_grip(
    config: GripperConfig,
    shape: Ellipse | Polygon,
    preload: float,
    mu: float = 0.5,
    hold_pose: bool = False,
    hold_angle: bool = False,
    natural_moment=None,
) -> ExactGrip:
    """The exact grip of ``shape`` (an ``Ellipse``, a circle being one with equal semi-axes, or a
    convex ``Polygon``) at its placed pose by ``config`` driven to ``config.stroke + preload``
    (length units of the config; preload signed). mu: Coulomb friction for F_z = mu N_total (the
    in-plane grip is frictionless). hold_pose: the object held at its placed pose (the holder's
    force reported); hold_angle: its rotation prevented. See the module's docstring; raises
    ParameterError for bad input and ConvergenceError (naming the last contact set and the violated
    condition) when no admissible contact set is found. natural_moment: a pair of ``NaturalMoment``
    (or None each) for the fingers, reached by continuation from the planar grip (the in-plane grip
    stays frictionless)."""
    from .grip import check_grip_input

    preload, mu, _ = check_grip_input(config, shape, preload, mu)
    if natural_moment is not None:
        _checked_fields(config, natural_moment)  # before the planar grip is solved
    grips = NaturalMomentGrips(config, shape, preload, mu, hold_pose, hold_angle)
    return grips.planar if natural_moment is None else grips.solve(natural_moment)


def _checked_fields(config: GripperConfig, fields) -> tuple:
    """``fields`` as a checked pair of ``NaturalMoment`` (or None), each covering its finger."""
    fields = tuple(fields) if isinstance(fields, (tuple, list)) else fields
    if (
        not isinstance(fields, tuple)
        or len(fields) != 2
        or any(f is not None and not isinstance(f, NaturalMoment) for f in fields)
    ):
        raise ParameterError("natural_moment", type(fields).__name__, "a pair of NaturalMoment or None")
    lower = config.lower.finger if config.lower is not None else config.finger
    for f, finger in zip(fields, (config.finger, lower)):
        tol = 1e-9 * finger.length
        if f is not None and (f.s[0] > tol or f.s[-1] < finger.length - tol):
            raise ParameterError(
                "natural_moment.s", f"[{f.s[0]:g}, {f.s[-1]:g}]", f"samples covering [0, {finger.length:g}]"
            )
    return fields


class NaturalMomentGrips:
    """The exact grip of one object (arguments as ``solve_exact_grip``) under a sequence of natural
    moments of its fingers, each solved by continuation from the last on the same branch (the fixed
    point of ``holding_force_z``'s feedback): ``planar`` the grip without, ``solve(fields)`` the
    grip with ``fields`` (a pair of ``NaturalMoment`` or None, upper and lower finger)."""

    def __init__(self, config, shape, preload, mu=0.5, hold_pose=False, hold_angle=False):
        from .grip import check_grip_input

        preload, self.mu, _ = check_grip_input(config, shape, preload, mu)
        self._grip = _Grip(config, shape, preload, bool(hold_pose), bool(hold_angle))
        self._solved = self._grip.solve()
        self.planar = _result(self._grip, self._solved, self.mu)

    def solve(self, fields) -> ExactGrip:
        grip = self._grip
        fields = _checked_fields(grip.config, fields)
        lower = grip.config.lower.finger if grip.config.lower is not None else grip.config.finger
        scaled = tuple(
            None if f is None else _NaturalMoment(f, grip.L, grip.EI, finger.length)
            for f, finger in zip(fields, (grip.config.finger, lower))
        )
        self._solved = grip.bend_naturally(self._solved, scaled)
        grip.natural_moment = None if all(f is None for f in fields) else fields
        return _result(grip, self._solved, self.mu)


def exact_slides(config, shape, preload, mu, shifts, motions, hold_pose=False, jam_force=math.inf):
    """The exact grip of ``shape`` (as ``solve_exact_grip``), then the object moved to each x shift
    of ``shifts`` (length, from its gripped x) while it slides along ``motions`` (-1: -x, +1: +x)
    against Coulomb friction ``mu`` (mu F along the tangent at points and corners, mu p on arcs,
    the friction's lever t/2 about the centreline neglected), its y and angle free unless
    ``hold_pose``: yields (``ExactGrip``, restarted) per shift, each solved from the last; where a
    step cannot be followed from the last (a fold of the path: the fingers snap, or contact sets it
    cannot follow) it is solved afresh at that shift from first touch and ``restarted`` is True;
    when that fails too, ConvergenceError. jam_force: a step stops at the substep whose x force on
    the object (caller's units) passes it (the jam of ``pullout``), and that substep's grip is the
    one yielded."""
    from .grip import check_grip_input

    preload, mu, _ = check_grip_input(config, shape, preload, mu)
    if not isinstance(jam_force, (int, float)) or not jam_force > 0.0:
        raise ParameterError("jam_force", jam_force, "a number > 0 (inf: no jam)")
    grip = _Grip(config, shape, preload, bool(hold_pose), False)
    state = grip.start_slide(grip.solve())
    x = x0 = float(grip.system.pose0[0])
    if len(motions) and mu:
        _, state = _friction_on(grip, state, x, mu, float(motions[0]))
    origin, L = 0.0, grip.L  # origin: where the present grip's placed x lies in the first one's offsets
    jam = float(jam_force) * L**2 / grip.EI  # nondimensional

    def passed(solved: _Solved) -> bool:
        return float(_object_load(grip, solved)[0][0]) > jam

    for shift, motion in zip(shifts, motions):
        target = x0 + float(shift) / L - origin
        restarted = False
        try:
            solved, state, x = _slide(grip, state, x, target, mu, float(motion), passed)
        except ConvergenceError as err:  # a fold of the path, or contact sets it cannot follow: afresh
            pose = grip.pose_of(state[2])
            pose[0] = target
            try:
                grip = _Grip(config, grip.outline.held(pose), preload, bool(hold_pose), False, hold_x=True)
                state = grip.start_slide(grip.solve())
                solved, state = _friction_on(grip, state, 0.0, mu, float(motion))
            except ConvergenceError as again:
                raise ConvergenceError(
                    f"{err.message}; solved afresh at the object's x there: {again.message}", again.residual
                ) from None
            origin, x, restarted = origin + target, 0.0, True
        yield _result(grip, solved, mu), restarted


def _continued(solve, state: list, a: float, b: float, parts: int = 1, pose=None, stop=None):
    """``solve(state, value)`` (-> solved, state) followed from value a (where the object's pose is
    ``pose``, None: not known) to b in ``parts`` or as many more equal substeps as it takes: the
    rest of the way halved, up to SLIDE_HALVINGS times, where a substep's contact sets fail or its
    object pose jumps (moves more than JUMP_RATE times faster per unit of the value than in any
    substep before, and by more than JUMP_FLOOR: Newton found another equilibrium, not the next one
    along the path). stop: a test of each substep's solution that ends the way there."""
    done, fastest = 0, 0.0
    while True:
        try:
            for j in range(done + 1, parts + 1):
                at = a + (b - a) * j / parts
                solved, new = solve(state, at)
                if pose is not None:
                    move = float(np.max(np.abs(solved.pose - pose)))
                    rate = move / abs((b - a) / parts)
                    if fastest and move > JUMP_FLOOR and rate > JUMP_RATE * fastest:
                        raise ConvergenceError(
                            f"the object's pose jumps by {move:.3g} (L, rad) in a substep at {at:.6g}: "
                            "another equilibrium",
                            move,
                        )
                    fastest = max(fastest, rate)
                state, pose, done = new, solved.pose.copy(), j
                if stop is not None and stop(solved):
                    return solved, state
            return solved, state
        except ConvergenceError:
            if parts >= 2**SLIDE_HALVINGS:
                raise
            a = a + (b - a) * done / parts
            parts, done = 2 * (parts - done), 0


def _slide(grip: _Grip, state: list, x: float, target: float, mu: float, motion: float, stop=None):
    """``grip.slide_to`` from x to ``target`` with friction ``mu`` (``_continued`` in x, ended early
    where ``stop``): the solution, its state and the x it reached."""
    reached: list[float] = []

    def halt(solved: _Solved) -> bool:
        if stop is not None and stop(solved):
            reached.append(float(grip.system.pose0[0]))
            return True
        return False

    solved, state = _continued(lambda st, at: grip.slide_to(st, at, mu, motion), state, x, target, stop=halt)
    return solved, state, reached[0] if reached else target


def _friction_on(grip: _Grip, state: list, x: float, mu: float, motion: float):
    """``grip.slide_to`` at x with friction ``mu`` from a frictionless ``state`` (``_continued`` in
    mu: the friction turns a free object, as far as 0.2 rad for the default study's ellipse, which
    one Newton solve from the frictionless grip does not follow)."""
    pose = grip.pose_of(state[2])
    return _continued(lambda st, m: grip.slide_to(st, x, m, motion), state, 0.0, mu, FRICTION_PARTS, pose)


def _result(grip: _Grip, solved: _Solved, mu: float) -> ExactGrip:
    """The ExactGrip of a solved ``_Grip`` (caller's units)."""
    config, shape, preload = grip.config, grip.shape, grip.preload
    L, EI = grip.L, grip.EI
    pose = solved.pose
    fingers, gaps, pressures = [], [], []
    for k in range(2):
        f, gap, p = _finger_result(grip, k, solved.records[k], pose)
        fingers.append(f)
        gaps.append(gap)
        pressures.append(p)
    center = grip.outline.center(pose[:, None])[:, 0] * L
    # the fingers' forces on the object: the jumps of Q and of M + (r - c) x Q across the contacts
    fsum, msum = _object_load(grip, solved)
    force, moment = fsum * EI / L**2, msum * EI / L
    held = grip.outline.held(pose)
    surfaces = [
        Surface(f.surface, f.s, np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(f.surface, axis=0).T))]), name)
        for f, name in zip(fingers, ("upper", "lower"))
    ]
    cm = measure_contact(held, surfaces[0], surfaces[1], length_scale=L)
    n_total = float(fingers[0].normal_force + fingers[1].normal_force)
    carriage = 0.0
    span = L - grip.stroke
    for fm, f in zip(grip.system.fingers, fingers):
        at_carriage = abs(fm.drive[0] * L - span) < 1e-9 * L
        carriage += float(f.drive_force[0]) if at_carriage else float(-f.base_force[0])
    point_forces = [c.force for f in fingers for c in f.contacts if c.kind != "arc"] + [
        min(c.force_start, c.force_end) for f in fingers for c in f.contacts if c.kind == "arc"
    ]
    return ExactGrip(
        config=config,
        shape=shape,
        preload=preload,
        stroke=grip.stroke,
        fingers=(fingers[0], fingers[1]),
        object_pose=(float(center[0]), float(center[1]), float(pose[2])),
        normal_force_total=n_total,
        holding_force_z=mu * n_total,
        drive_force=carriage,
        contact=cm,
        loaded=n_total > 0.0,
        holder_force=(-force, -moment),
        admissibility=Admissibility(
            min_gap=min(gaps) * L,
            min_pressure=min(pressures) * EI / L**3 if math.isfinite(min(pressures)) else 0.0,
            min_point_force=min(point_forces) if point_forces else 0.0,
            newton_residual=solved.residual,
            contact_sets=grip.tried,
            stable=bool(np.all(grip.pose_stiffness < 0.0)),
            pose_stiffness=tuple(float(v) * EI / L**3 for v in grip.pose_stiffness),
        ),
        held_shape=held,
        hold=grip.hold,
        natural_moment=grip.natural_moment,
    )


def _object_load(grip: _Grip, solved: _Solved):
    """The fingers' resultant force (2,) and moment on the object (nondimensional)."""
    items = grip.items
    force, moment = np.zeros(2), 0.0
    for k, u_k in enumerate(grip._split(items, solved.u)):
        _, f, m, _ = grip.system.chain(k, items[k], u_k[:, None], solved.pose[:, None])
        force += f[:, 0]
        moment += float(m[0])
    return force, moment
