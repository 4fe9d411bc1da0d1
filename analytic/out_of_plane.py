"""The fingers' out-of-plane response to a pull along z and its feedback into the grip (issue 13).

A finger bent in the grip is a planar curved strip: in-plane curvature kappa(s) = M / EI about z,
the weak axis. Pulled along z by the object's friction it bends about its in-plane normal n (the
strong axis, stiffness EI_n = EI (w / t)^2) and twists about its tangent t (GJ), the two coupled
through kappa. Linear theory of a planar curved rod, inextensible and unshearable, small rotations
psi = phi t + psi_n n about the bent shape (t = (cos theta, sin theta, 0), n = z x t, t' = kappa n):

    w' = -psi_n                     (z displacement of the centreline)
    phi' = T / GJ + kappa psi_n      (twist; T the torsion moment about t)
    psi_n' = B / EI_n - kappa phi    (B the bending moment about n)
    V' = -f_z                        (V the z shear force)
    T' = kappa B - m_t
    B' = V - kappa T

with f_z, m_t the distributed z force and torque about t: a strip curved at rest. The fingers are
straight at rest and held bent by the in-plane moment M = EI kappa and force Q (tangential Q_t,
normal Q_n = -M'); linearised about that prestressed state (Kirchhoff's rod, the constitutive law
in the turned section's axes and the balance with the tilted tangent) the equations gain
-M / GJ psi_n in phi', +M / EI_n phi in psi_n', -Q_n psi_n in T' and +Q_t psi_n in B'
(``CurvedStrip``'s prestress; ``StripSection.prestressed``, on by default). A friction force f at the finger's
surface (the centreline offset by d = a n towards the object, a = +-t/2) moves with the surface
point's z displacement w + a phi and loads the centreline with f and the torque a f about t.
Solved by its fundamental matrix (a matrix exponential per sample interval at the interval's
midpoint curvature: exact for piecewise-constant curvature, second order in the spacing otherwise;
the exact grip samples its fingers 4000 times per L), point loads as jumps of V and T, each end
clamped (w = phi = psi_n = 0; Model 1's pin turns about z only, so it clamps out of the plane too)
or free (V = T = B = 0).

On top of it ``holding_force_z`` loads a grip's contacts by the object's z displacement Z: a stuck
contact's surface follows the object, a sliding one carries mu times its normal force; contacts
slip one after another as Z grows until all slide, where F_z = mu N_total (the planar holding force,
the first-order term).

The feedback into the in-plane grip (second order in the pull): a section twisted by phi carries
the out-of-plane moment B partly about its weak axis. Resolving the moment m = M z + B n + T t on
the twisted section's axes (d_z = z - phi n, d_n = n + phi z) and its curvature back onto z:

    EI theta' = M - B phi (1 - EI / EI_n) + O(phi^2),

so the bent finger behaves as a planar rod with the natural moment m0 = -B phi (1 - EI / EI_n)
(``exact_grip.NaturalMoment``: M = EI theta' - m0). At full slip every contact carries mu N_i, the
out-of-plane state follows from those loads alone, m0 from it, the in-plane grip from m0 and N_i
from the grip: ``holding_force_z`` iterates this to a fixed point (each grip continued from the
last). With ``shortening`` the fingers' in-plane projection, shorter by w'^2 / 2 per length as
they are dragged along z, goes back too (the natural strain eps0 = -psi_n^2 / 2). F_z = mu N at
that fixed point. Left out (docs/limits.md): the twist rate times the tangent's tilt, and the edge
contact of a twisted strip on an object that meets its whole width (the object here meets the
strip on its mid-width line, as the simulated cylinder does).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm

from .errors import ConvergenceError, ParameterError
from .finger import Finger
from .frozen import ReadOnlyArrays, freeze_arrays

ARC_NODES = 4
"""Friction nodes per contact arc: the arc's pressure lumped onto this many equal stretches (each
stretch sticks or slides as a whole; the arc's end forces join its first and last)."""
EVENTS_PER_CONTACT = 8
"""Stick-slip events allowed per contact node before ``ConvergenceError``."""
SLIP_RATE_TOL = 1e-9
"""A sliding contact whose slip rate d(slip)/dz turns against its friction by more than this sticks."""
SAINT_VENANT_WALL = 0.63
"""J = w t^3 / 3 (1 - 0.63 t / w): the thin rectangle's torsion constant."""
TORSION_MODELS = ("saint-venant", "wide-strip")
"""saint-venant: GJ of the straight strip (what MuJoCo's rod uses); wide-strip: GJ / (1 - nu), a
bent wide strip whose anticlastic curvature is suppressed (w^2 kappa / t >> 1)."""
ENDS = ("clamped", "free")
REINFORCED_MODELS = ("scaled", "in-plane")
"""How a reinforced segment is stiffer out of the plane (``StripSection.reinforced``)."""
FEEDBACK_TOL = 1e-7
"""The fixed point of the second-order feedback: relative change of N_total between iterations."""
FEEDBACK_MAX = 30
"""Fixed-point iterations before ``ConvergenceError``."""
NATURAL_SAMPLES = 401
"""Samples of each finger's natural moment m0 (uniform in s, a cubic spline through them)."""


@dataclass(frozen=True)
class StripSection:
    """The out-of-plane stiffness of a finger of width w and thickness t, in units of its in-plane EI
    (whatever units EI has): EI_n / EI = (w / t)^2, GJ / EI = 2 (1 - 0.63 t / w) / (1 + nu) (times
    1 / (1 - nu) for the wide-strip model). poisson: nu, in [0, 0.5). reinforced: how a reinforced
    segment is stiffer out of the plane: "scaled" (all three stiffnesses times its factor: a
    uniformly stiffer stretch) or "in-plane" (only EI; EI_n and GJ those of the plain strip: what
    the simulated rod does, which scales only its in-plane bending records)."""

    width: float
    thickness: float
    poisson: float = 0.3
    torsion: str = "saint-venant"
    reinforced: str = "scaled"
    prestressed: bool = True
    """The finger is straight at rest and held bent by its grip (``CurvedStrip``'s prestress terms:
    its moment and force turned with the section); False: a strip curved at rest."""

    def __post_init__(self):
        for name in ("width", "thickness"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ParameterError(name, v, "a finite length > 0")
        if not self.thickness < self.width:
            raise ParameterError("thickness", self.thickness, f"< width {self.width:g} (a strip)")
        if not (isinstance(self.poisson, (int, float)) and 0.0 <= self.poisson < 0.5):
            raise ParameterError("poisson", self.poisson, "in [0, 0.5)")
        if self.torsion not in TORSION_MODELS:
            raise ParameterError("torsion", self.torsion, f"one of {TORSION_MODELS}")
        if self.reinforced not in REINFORCED_MODELS:
            raise ParameterError("reinforced", self.reinforced, f"one of {REINFORCED_MODELS}")

    @classmethod
    def of(
        cls, finger: Finger, poisson: float = 0.3, torsion: str = "saint-venant", reinforced: str = "scaled"
    ) -> StripSection:
        if finger.width is None:
            raise ParameterError("finger.width", None, "the strip's width (Finger.from_strip or width=...)")
        if not finger.thickness > 0:
            raise ParameterError("finger.thickness", finger.thickness, "> 0")
        return cls(finger.width, finger.thickness, poisson, torsion, reinforced)

    def out_of_plane_EI(self, finger: Finger, EI):
        """The stiffness (array like EI, the in-plane EI(s)) that EI_n and GJ scale with."""
        return EI if self.reinforced == "scaled" else np.full_like(np.asarray(EI, dtype=float), finger.EI)

    @property
    def lateral_ratio(self) -> float:
        """EI_n / EI."""
        return (self.width / self.thickness) ** 2

    @property
    def torsion_ratio(self) -> float:
        """GJ / EI."""
        r = 2.0 * (1.0 - SAINT_VENANT_WALL * self.thickness / self.width) / (1.0 + self.poisson)
        return r / (1.0 - self.poisson) if self.torsion == "wide-strip" else r


@dataclass(frozen=True)
class StripResponse(ReadOnlyArrays):
    """The out-of-plane state along a strip at ``s`` (length): ``w`` z displacement (length), ``phi``
    twist about the tangent (rad, right-handed about t), ``psi`` rotation about the in-plane normal
    n = z x t (rad), ``V`` z shear force, ``T`` torsion moment, ``B`` bending moment about n (the
    strip's own units); ``surface_z`` (K,) the z displacement of each load's surface point."""

    s: np.ndarray
    w: np.ndarray
    phi: np.ndarray
    psi: np.ndarray
    V: np.ndarray
    T: np.ndarray
    B: np.ndarray
    surface_z: np.ndarray

    def __post_init__(self):
        freeze_arrays(self)


class CurvedStrip:
    """A planar curved strip's linear out-of-plane response: samples ``s`` (M,, increasing, from 0 to
    the strip's length), in-plane curvature ``kappa`` (M,, 1 / length), stiffnesses ``EI_n`` and
    ``GJ`` (M,, or scalars; a jump between two equal s values marks a segment edge), ``ends``: each
    "clamped" or "free" (not both free). Loads are z forces at arc lengths with levers a (the surface
    offset along n: the force also twists the strip by a f).

    Prestress (a naturally straight strip held bent, as the fingers are; default none: a strip
    curved at rest): the in-plane moment ``moment`` M(s) = EI kappa and force components
    ``force_t`` Q_t (tension > 0) and ``force_n`` Q_n = -M' (M,, or scalars). Linearising
    Kirchhoff's rod about that state adds, for the rotation psi_n that tilts the tangent out of the
    plane and the twist phi that turns the weak axis,
    phi' = T / GJ + (kappa - M / GJ) psi_n,  psi_n' = B / EI_n - (kappa - M / EI_n) phi,
    T' = kappa B - Q_n psi_n - m_t,  B' = V - kappa T + Q_t psi_n:
    the bending moment M carried about the turned section's axes and the in-plane force turned
    with the tilted tangent (the strip curved at rest has neither)."""

    def __init__(self, s, kappa, EI_n, GJ, ends=("clamped", "clamped"), moment=0.0, force_t=0.0, force_n=0.0):
        s = np.asarray(s, dtype=float)
        if s.ndim != 1 or s.size < 2 or not np.all(np.isfinite(s)) or np.any(np.diff(s) < 0) or s[-1] <= s[0]:
            raise ParameterError("s", "samples", "a finite, non-decreasing array of at least 2 arc lengths")
        self.s = s - s[0]
        self.length = float(self.s[-1])
        self.kappa = self._field("kappa", kappa, s.size, positive=False)
        self.EI_n = self._field("EI_n", EI_n, s.size, positive=True)
        self.GJ = self._field("GJ", GJ, s.size, positive=True)
        self.moment = self._field("moment", moment, s.size, positive=False)
        self.force_t = self._field("force_t", force_t, s.size, positive=False)
        self.force_n = self._field("force_n", force_n, s.size, positive=False)
        ends = tuple(ends)
        if len(ends) != 2 or any(e not in ENDS for e in ends) or ends == ("free", "free"):
            raise ParameterError("ends", ends, f"two of {ENDS}, not both free")
        self.ends = ends
        self._fundamental()

    @staticmethod
    def _field(name, v, n, positive):
        a = np.broadcast_to(np.asarray(v, dtype=float), (n,)).copy()
        if not np.all(np.isfinite(a)) or (positive and np.any(a <= 0)):
            raise ParameterError(name, "array", "finite" + (" and > 0" if positive else ""))
        return a

    def _matrix(self, k, ein, gj, M=0.0, qt=0.0, qn=0.0):
        """A(s) (..., 6, 6) of y' = A y, y = (w, phi, psi_n, V, T, B)."""
        k, ein, gj, M, qt, qn = np.broadcast_arrays(*(np.asarray(a, float) for a in (k, ein, gj, M, qt, qn)))
        A = np.zeros(k.shape + (6, 6))
        A[..., 0, 2] = -1.0
        A[..., 1, 4] = 1.0 / gj
        A[..., 1, 2] = k - M / gj
        A[..., 2, 5] = 1.0 / ein
        A[..., 2, 1] = -k + M / ein
        A[..., 4, 5] = k
        A[..., 4, 2] = -qn
        A[..., 5, 3] = 1.0
        A[..., 5, 4] = -k
        A[..., 5, 2] = qt
        return A

    def _fundamental(self):
        """Y at every sample (Y(0) = I): on each sample interval the midpoint values of kappa, EI_n
        and GJ (exact where they are constant, second order in the spacing elsewhere) and the
        interval's matrix exponential; across a segment edge (two equal samples) Y is continuous."""
        h = np.diff(self.s)
        mid = lambda f: 0.5 * (f[1:] + f[:-1])  # noqa: E731
        self._A = self._matrix(
            mid(self.kappa), mid(self.EI_n), mid(self.GJ), mid(self.moment), mid(self.force_t), mid(self.force_n)
        )
        steps = expm(self._A * h[:, None, None])
        Y = np.empty((self.s.size, 6, 6))
        Y[0] = np.eye(6)
        for i in range(h.size):
            Y[i + 1] = steps[i] @ Y[i]
        self._Y = Y

    def fundamental(self, x) -> np.ndarray:
        """Y(x) (K, 6, 6) for arc lengths x (K,): the state at x from the state at 0 with no load."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        i = np.clip(np.searchsorted(self.s, x, side="right") - 1, 0, self.s.size - 2)
        return expm(self._A[i] * (x - self.s[i])[:, None, None]) @ self._Y[i]

    def response(self, at, force, lever=0.0, samples=None) -> StripResponse:
        """The strip under z forces ``force`` (K,) at arc lengths ``at`` (K,) on surface levers
        ``lever`` (K,): the state at ``samples`` (default: the strip's own) and each load point's
        surface z displacement."""
        at = np.atleast_1d(np.asarray(at, dtype=float))
        force = np.broadcast_to(np.asarray(force, dtype=float), at.shape)
        lever = np.broadcast_to(np.asarray(lever, dtype=float), at.shape)
        if np.any(at < 0) or np.any(at > self.length) or not np.all(np.isfinite(at)):
            raise ParameterError("at", "loads", f"arc lengths in [0, {self.length:g}]")
        G = self._greens(at, lever)
        samples = self.s if samples is None else np.asarray(samples, dtype=float)
        Ys = self.fundamental(samples)
        w, phi, psi, V, T, B = self._state(Ys, samples, at, G, force)
        w_at, phi_at, *_ = self._state(self.fundamental(at), at, at, G, force)
        return StripResponse(samples.copy(), w, phi, psi, V, T, B, w_at + lever * phi_at)

    def _greens(self, at, lever):
        """Per load: the jump it causes, carried back to s = 0 (6, K): Y(at)^-1 J."""
        J = np.zeros((6, at.size))
        J[3] = -1.0  # V' = -f_z: a point force f lowers V by f
        J[4] = -lever  # T' = kappa B - m_t: its torque a f about t (a n x f z = a f t) lowers T by a f
        Yc = self.fundamental(at)
        return np.einsum("kij,jk->ik", np.linalg.inv(Yc), J)

    def _start(self, G, force):
        """The unknown start state (the three of the clamped or free base that are not zero) for the
        loads, from the end conditions."""
        YL = self.fundamental(self.length)[0]
        known0 = [0, 1, 2] if self.ends[0] == "clamped" else [3, 4, 5]
        free0 = [i for i in range(6) if i not in known0]
        endrows = [0, 1, 2] if self.ends[1] == "clamped" else [3, 4, 5]
        A = YL[np.ix_(endrows, free0)]
        rhs = -(YL @ (G @ force))[endrows]
        y0 = np.zeros(6)
        y0[free0] = np.linalg.solve(A, rhs)
        return y0

    def _state(self, Ys, x, at, G, force):
        y0 = self._start(G, force)
        passed = (at[None, :] < x[:, None]) | ((at[None, :] == x[:, None]) & (at[None, :] == self.length))
        inner = y0[None, :] + (passed * force[None, :]) @ G.T
        y = np.einsum("mij,mj->mi", Ys, inner)
        return tuple(y[:, i].copy() for i in range(6))

    def surface_compliance(self, at, lever) -> np.ndarray:
        """C (K, K): the surface z displacement at load point i per unit force at load point j."""
        at = np.atleast_1d(np.asarray(at, dtype=float))
        lever = np.broadcast_to(np.asarray(lever, dtype=float), at.shape)
        G = self._greens(at, lever)
        Ys = self.fundamental(at)
        C = np.empty((at.size, at.size))
        for j in range(at.size):
            unit = np.zeros(at.size)
            unit[j] = 1.0
            w, ph, *_ = self._state(Ys, at, at, G, unit)
            C[:, j] = w + lever * ph
        return C


@dataclass(frozen=True)
class SlipEvent:
    """A contact starting to slide along z: ``finger`` (0 upper, 1 lower), ``s`` (length) where on
    it, its ``normal_force``, the object's z displacement ``z`` (length) and the pull ``force_z``
    (force) at that moment."""

    finger: int
    s: float
    normal_force: float
    z: float
    force_z: float


@dataclass(frozen=True)
class HoldingForceZ:
    """The out-of-plane holding force of a grip (caller's units). ``force_z``: the pull at which the
    last contact slides, mu N at slip (with the feedback: N of the grip at the fixed point; without:
    the planar grip's, equal to ``planar_force_z`` = mu N_total, reported beside it);
    ``normal_force_slip``: N_total then; ``slips``: the contacts in the order they start to slide,
    with the pull then; ``z_slip``: the object's z displacement when all slide; ``stiffness_z``: the
    grip's initial dF_z/dz, every contact stuck; ``fingers``: each finger's out-of-plane state
    just before the last slip (``StripResponse``: z displacement, twist, moments along s);
    ``section``: the stiffnesses used; ``feedback_iterations``: fixed-point iterations (0: first
    order); ``grip_slip``: the in-plane grip at the fixed point (with its natural moments; None at
    first order). The slip sequence is that of the grip at the fixed point."""

    force_z: float
    planar_force_z: float
    slips: tuple[SlipEvent, ...]
    z_slip: float
    stiffness_z: float
    fingers: tuple[StripResponse, StripResponse]
    section: StripSection
    normal_force_slip: float = float("nan")
    feedback_iterations: int = 0
    grip_slip: object = field(default=None, repr=False)

    @property
    def rise(self) -> float:
        """force_z / planar_force_z - 1: the second-order rise of the holding force."""
        return self.force_z / self.planar_force_z - 1.0

    @property
    def max_twist(self) -> tuple[float, float]:
        """Largest |phi| along each finger just before the last slip (rad)."""
        return tuple(float(np.max(np.abs(f.phi))) for f in self.fingers)  # type: ignore[return-value]


def finger_strip(finger: Finger, fg, section: StripSection, natural=None) -> CurvedStrip:
    """The bent ``finger`` as a curved strip, both ends clamped out of the plane, as
    ``holding_force_z`` builds it: ``fg`` is its state in the plane (anything with ``s``, ``M``,
    ``theta`` (rad) and ``base_force`` (the internal force at s = 0): an ``ExactFinger`` of an exact
    grip, or a load condition's bend line); ``section`` its cross-section (with the prestress of the
    naturally straight finger held bent unless ``section.prestressed`` is False). At a reinforced
    segment's edge the curvature (M + m0) / EI jumps (two samples at the edge). natural: the
    finger's ``NaturalMoment`` m0 in that grip (None: none)."""
    s, M = np.asarray(fg.s, dtype=float), np.asarray(fg.M, dtype=float)
    edges = [e * finger.length for r in finger.reinforcements for e in (r.start, r.end) if 0.0 < e < 1.0]
    s_all = np.sort(np.concatenate([s, edges, edges]))
    EI = finger.stiffness_at(s_all)
    for e in edges:  # the samples at the edge: the first has the left piece's stiffness, the rest the right's
        at = np.flatnonzero(s_all == e)
        EI[at] = finger.stiffness_at(e + 1e-12 * finger.length)
        EI[at[0]] = finger.stiffness_at(e - 1e-12 * finger.length)
    M_all = np.interp(s_all, s, M)
    kappa = (M_all + (natural.at(s_all) if natural is not None else 0.0)) / EI
    out = section.out_of_plane_EI(finger, EI)
    if not section.prestressed:
        return CurvedStrip(s_all, kappa, out * section.lateral_ratio, out * section.torsion_ratio)
    # the prestress of the naturally straight finger: M, Q_n = -M', Q_t' = kappa Q_n from Q_t(0)
    theta = np.unwrap(np.asarray(fg.theta, dtype=float))  # an arc may jump it by 2 pi (ExactFinger)
    q_n = -np.gradient(M, s)
    t0 = np.array([math.cos(theta[0]), math.sin(theta[0])])
    kap = np.gradient(theta, s)
    q_t = float(np.asarray(fg.base_force) @ t0) + np.concatenate(
        [[0.0], np.cumsum(0.5 * np.diff(s) * (kap[1:] * q_n[1:] + kap[:-1] * q_n[:-1]))]
    )
    return CurvedStrip(
        s_all,
        kappa,
        out * section.lateral_ratio,
        out * section.torsion_ratio,
        moment=M_all,
        force_t=np.interp(s_all, s, q_t),
        force_n=np.interp(s_all, s, q_n),
    )


def _contact_nodes(fg, arc_nodes: int):
    """The finger's friction nodes: arc length, normal force and surface lever a (the surface lies at
    the centreline + a n, n = z x t) per point, corner, arc end and arc stretch."""
    theta = np.asarray(fg.theta, dtype=float)
    d = np.asarray(fg.surface, dtype=float) - np.asarray(fg.points, dtype=float)
    a_s = -np.sin(theta) * d[:, 0] + np.cos(theta) * d[:, 1]
    at: list[float] = []
    normal: list[float] = []
    for c in fg.contacts:
        if c.kind != "arc":
            at.append(c.s_start)
            normal.append(c.force)
            continue
        at += [c.s_start, c.s_end]
        normal += [c.force_start, c.force_end]
        cuts = np.linspace(c.s_start, c.s_end, arc_nodes + 1)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (c.pressure[1:] + c.pressure[:-1]) * np.diff(c.s))])
        spread = c.normal_force - c.force_start - c.force_end  # the arc's own (exact) integral of p
        if cum[-1] > 0.0:
            cum = cum * (spread / cum[-1])
        load = np.diff(np.interp(cuts, c.s, cum))
        at += list(0.5 * (cuts[1:] + cuts[:-1]))
        normal += list(load)
    where, force = np.asarray(at, dtype=float), np.asarray(normal, dtype=float)
    return where, force, np.interp(where, fg.s, a_s)


def _stick_slip(C, cap):
    """Coulomb stick and slip of K contacts with surface compliance C (K, K) and friction limits cap
    (K,) as the object's z displacement z grows from 0: a stuck contact's surface follows the object
    up to its slip so far (u = z - slip), a sliding one carries +-cap in the sense of its slip; a
    stuck contact slides when its force reaches +-cap, a sliding one sticks again when its slip would
    turn back. Event by event (the response is linear between events) until every contact slides
    forward, where the pull is sum(cap). Returns the forces then, z, the events (contact, z, pull)
    and the initial stiffness dF/dz."""
    K = cap.size
    sense = np.zeros(K)  # 0 stuck, +1 / -1 sliding forward / back
    slip = np.zeros(K)
    z, events, stiffness = 0.0, [], None
    for _ in range(EVENTS_PER_CONTACT * K):
        st, sl = sense == 0, sense != 0
        f_sl = sense[sl] * cap[sl]
        Css = C[np.ix_(st, st)]
        a = np.linalg.solve(Css, -slip[st] - C[np.ix_(st, sl)] @ f_sl) if st.any() else np.zeros(0)
        b = np.linalg.solve(Css, np.ones(int(st.sum()))) if st.any() else np.zeros(0)
        if stiffness is None:
            stiffness = float(b.sum())
        rate = 1.0 - C[np.ix_(sl, st)] @ b  # d(slip)/dz of the sliding contacts
        back = np.flatnonzero(sl)[rate * sense[sl] < -SLIP_RATE_TOL]
        if back.size:  # their slip would turn: they stick again where they are
            f_now = np.zeros(K)
            f_now[st], f_now[sl] = a + b * z, f_sl
            u_now = C @ f_now
            slip[back] = z - u_now[back]
            sense[back] = 0.0
            continue
        if not st.any():
            if np.all(sense > 0):
                return cap.copy(), z, events, stiffness
            raise ConvergenceError("every contact slides but not all forward", float("nan"))
        with np.errstate(divide="ignore"):
            reach = np.where(b > 0, (cap[st] - a) / b, np.where(b < 0, (-cap[st] - a) / b, np.inf))
        j = int(np.argmin(reach))
        z = max(z, float(reach[j]))
        which = np.flatnonzero(st)[j]
        f_z = float(np.sum(a + b * z) + np.sum(f_sl))
        sense[which] = 1.0 if b[j] > 0 else -1.0
        slip[which] = 0.0
        events.append((int(which), z, f_z))
    raise ConvergenceError(f"stick and slip did not settle within {EVENTS_PER_CONTACT * K} events", float("nan"))


def _first_order(grip, mu: float, poisson: float, torsion: str, reinforced: str, arc_nodes: int, samples=None):
    """Stick and slip on ``grip`` (module docstring): the result's fields but the feedback's, and (with
    ``samples``, a pair of arc-length arrays) each finger's state at full slip there."""
    cfg = grip.config
    fingers = (cfg.finger, cfg.lower.finger if cfg.lower is not None else cfg.finger)
    naturals = grip.natural_moment if grip.natural_moment is not None else (None, None)
    section = StripSection.of(fingers[0], poisson, torsion, reinforced)
    strips, blocks, nodes = [], [], []
    for k, (finger, fg) in enumerate(zip(fingers, grip.fingers)):
        sec = StripSection.of(finger, poisson, torsion, reinforced)
        strip = finger_strip(finger, fg, sec, naturals[k])
        at, normal, lever = _contact_nodes(fg, arc_nodes)
        keep = normal > 0.0
        at, normal, lever = at[keep], normal[keep], lever[keep]
        strips.append((strip, at, lever))
        blocks.append(strip.surface_compliance(at, lever) if at.size else np.zeros((0, 0)))
        nodes += [(k, float(a), float(n)) for a, n in zip(at, normal)]
    K = len(nodes)
    if K == 0:
        raise ParameterError("grip", "no contact", "a grip that touches the object (N_total > 0)")
    C = np.zeros((K, K))
    n0 = blocks[0].shape[0]
    C[:n0, :n0], C[n0:, n0:] = blocks
    cap = mu * np.array([n for _, _, n in nodes])
    f, z, slips, stiffness = _stick_slip(C, cap)
    slips = [SlipEvent(nodes[i][0], nodes[i][1], nodes[i][2], zi, fz) for i, zi, fz in slips]
    responses, at_samples = [], []
    for k, (strip, at, lever) in enumerate(strips):
        sel = [i for i, (kk, _, _) in enumerate(nodes) if kk == k]
        where, force, levers = (at, f[sel], lever) if sel else (np.zeros(1), np.zeros(1), np.zeros(1))
        responses.append(strip.response(where, force, levers))
        if samples is not None:
            at_samples.append(strip.response(where, force, levers, samples=samples[k]))
    out = dict(
        force_z=float(f.sum()),
        planar_force_z=mu * grip.normal_force_total,
        slips=tuple(slips),
        z_slip=z,
        stiffness_z=stiffness,
        fingers=(responses[0], responses[1]),
        section=section,
        normal_force_slip=grip.normal_force_total,
    )
    return out, at_samples


def natural_moments(fingers, responses, shortening: bool = True, reinforced: str = "scaled") -> tuple:
    """What two fingers in the out-of-plane states ``responses`` (``StripResponse`` on uniform samples
    from 0 to each length) leave in the in-plane rod (module docstring): the natural moment
    m0 = -B phi (1 - EI / EI_n) and (``shortening``) the projection's strain eps0 = -psi^2 / 2."""
    from .exact_grip import NaturalMoment

    out = []
    for finger, r in zip(fingers, responses):
        section = StripSection.of(finger, reinforced=reinforced)
        EI = finger.stiffness_at(r.s)
        ratio = EI / (section.out_of_plane_EI(finger, EI) * section.lateral_ratio)
        strain = -0.5 * r.psi**2 if shortening else None
        out.append(NaturalMoment(r.s, -r.B * r.phi * (1.0 - ratio), strain))
    return tuple(out)


def _history(values) -> str:
    return " -> ".join(f"{v:.4g}" for v in values)


def holding_force_z(
    grip,
    mu: float,
    poisson: float = 0.3,
    torsion: str = "saint-venant",
    arc_nodes: int = ARC_NODES,
    feedback: bool = True,
    shortening: bool = True,
    reinforced: str = "scaled",
) -> HoldingForceZ:
    """The out-of-plane holding force of an exact grip (``solve_grip(method="exact")``, planar)
    pulled along +z with Coulomb friction ``mu``: each finger's linear out-of-plane response about
    its bent shape (both ends clamped), the contacts sticking and then sliding one after another as
    the object's z displacement grows; with ``feedback`` the rotated out-of-plane moment fed back
    into the in-plane grip and iterated to a fixed point at full slip, with (``shortening``) the
    shorter in-plane projection of the fingers bent out of the plane (module docstring; raises
    ConvergenceError if it does not settle); ``reinforced``: ``StripSection.reinforced``. Needs the
    fingers' width and thickness."""
    if getattr(grip, "method", None) != "exact":
        raise ParameterError("grip", type(grip).__name__, 'an exact grip (solve_grip(..., method="exact"))')
    if grip.natural_moment is not None:
        raise ParameterError("grip", "with natural moments", "the planar exact grip (no natural_moment)")
    if not (isinstance(mu, (int, float)) and math.isfinite(mu) and mu > 0):
        raise ParameterError("mu", mu, "a finite friction coefficient > 0")
    if not (isinstance(arc_nodes, int) and arc_nodes >= 1):
        raise ParameterError("arc_nodes", arc_nodes, "an integer >= 1")
    cfg = grip.config
    fingers = (cfg.finger, cfg.lower.finger if cfg.lower is not None else cfg.finger)
    samples = tuple(np.linspace(0.0, f.length, NATURAL_SAMPLES) for f in fingers)
    first, at_slip = _first_order(grip, mu, poisson, torsion, reinforced, arc_nodes, samples if feedback else None)
    if not feedback:
        return HoldingForceZ(**first)
    from .exact_grip import NaturalMomentGrips

    grips = NaturalMomentGrips(cfg, grip.shape, grip.preload, mu, *grip.hold)
    planar_N, N = grip.normal_force_total, grip.normal_force_total
    history = [N]
    last = math.inf
    for iteration in range(1, FEEDBACK_MAX + 1):
        try:
            fed = grips.solve(natural_moments(fingers, at_slip, shortening, reinforced))
        except ConvergenceError as err:
            raise ConvergenceError(
                f"the out-of-plane feedback, iteration {iteration} (N_total {_history(history)}): {err.message}",
                err.residual,
            ) from None
        result, at_slip = _first_order(fed, mu, poisson, torsion, reinforced, arc_nodes, samples)
        change = abs(fed.normal_force_total - N)
        N = fed.normal_force_total
        history.append(N)
        if iteration >= 2 and change >= last:
            raise ConvergenceError(
                f"the out-of-plane feedback runs away (N_total {_history(history)}; z at slip "
                f"{result['z_slip']:.3g}): no fixed point within the linear out-of-plane response",
                change,
            )
        last = change
        if change <= FEEDBACK_TOL * max(N, planar_N):
            result["planar_force_z"] = mu * planar_N
            return HoldingForceZ(**result, feedback_iterations=iteration, grip_slip=fed)
    raise ConvergenceError(
        f"the out-of-plane feedback did not settle in {FEEDBACK_MAX} iterations "
        f"(N_total {N:.6g}, last change {change:.3g})",
        change,
    )
