"""Large-deflection bend line of a finger between two supports (thesis eq. 1-7 and 27, "Module 0").

The finger is an inextensible, initially straight planar rod with piecewise-constant stiffness
``EI(s)``. With no distributed load the internal force ``Q = (Qx, Qy)`` is constant along the rod
(eq. 1-2) and the moment obeys ``M' = Qx sin(theta) - Qy cos(theta)`` (eq. 3), ``theta' = M / EI(s)``
(eq. 4, 7, 27), ``x' = cos(theta)``, ``y' = sin(theta)`` (eq. 5-6).

Sign conventions: ``Q`` and ``M`` at ``s`` act on the part ``[0, s]`` from the part beyond ``s``. So
the drive (at ``s = L``) exerts ``Q`` and ``M(L)`` on the finger, the base exerts ``-Q`` and ``-M(0)``.
Moments are counter-clockwise positive.

Method: multi-domain Chebyshev collocation (one Lobatto grid per uniform piece, continuity of
``theta`` and ``M`` across reinforcement edges), unknowns ``theta`` at the nodes and ``Qx, Qy``, the
support positions imposed through the integrals of ``cos(theta)`` and ``sin(theta)``; Newton's method
with the exact Jacobian. The grid is refined until the trailing Chebyshev coefficients of ``theta``
are below the requested tolerance, so the error falls exponentially with the node count.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import NamedTuple

import numpy as np
from numpy.polynomial import chebyshev as C

from . import chebyshev as cheb
from .compiled import chebyshev_series
from .errors import BranchError, ConvergenceError, ParameterError, require_finite
from .finger import Finger, Support

DEFAULT_TOL = 1e-10
"""Default accuracy of ``solve_finger``: bound on the trailing Chebyshev coefficients of theta."""

BOW_TOL = 1e-12
"""Signed bow area (in L^2) below which a solution counts as bowing to neither side (an S-shape)."""

SAMPLES = 401
"""Samples of the BendLine arrays over the whole finger (>= 200 as the API promises)."""

_NODES_PER_LENGTH = 28
_MIN_NODES = 8
_MAX_NODES = 400
_MAX_TOTAL_NODES = 1200
_MAX_NEWTON = 40
_STEP_TOL = 1e-13
_STALL_TOL = 1e-8
"""Newton stops at a full step below _STEP_TOL, or below _STALL_TOL once the residual stops falling
(the round-off floor of an ill-conditioned grid: large forces, sharp bends); the last step then
enters the reported error estimate."""


class RodState(NamedTuple):
    """Position (length), tangent angle (rad) and bending moment (force * length) at arc lengths s."""

    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    M: np.ndarray


@dataclass(frozen=True)
class _Piece:
    """One uniform piece of a solved finger: ``[s0, s1]`` (length), stiffness ``EI`` and the Chebyshev
    coefficients, in the local variable t in [-1, 1], of x, y, theta and M (rows of ``coef``)."""

    s0: float
    s1: float
    EI: float
    coef: np.ndarray

    def local(self, s):
        return (2.0 * np.asarray(s, dtype=float) - self.s0 - self.s1) / (self.s1 - self.s0)

    @classmethod
    def from_angle(cls, s0, s1, EI, c_theta, c_x, c_y, c_M):
        n = len(c_theta)
        coef = np.zeros((4, n + 1))
        coef[0, : len(c_x)] = c_x
        coef[1, : len(c_y)] = c_y
        coef[2, :n] = c_theta
        coef[3, : len(c_M)] = c_M
        coef.setflags(write=False)
        return cls(s0, s1, EI, coef)


def _chebyshev_matrix(t, n):
    """T_k(t) for k < n at points t in [-1, 1], as a (len(t), n) matrix (three-term recurrence)."""
    t = np.clip(np.asarray(t, dtype=float), -1.0, 1.0)
    T = np.empty((t.size, n))
    T[:, 0] = 1.0
    if n > 1:
        T[:, 1] = t
    for k in range(2, n):
        T[:, k] = 2.0 * t * T[:, k - 1] - T[:, k - 2]
    return T


@lru_cache(maxsize=256)
def _uniform_sampling_matrix(count: int, n: int) -> np.ndarray:
    """Transposed T matrix at ``count`` uniform points from t = -1 (included) to t = +1 (excluded)."""
    T = _chebyshev_matrix(np.linspace(-1.0, 1.0, count + 1)[:-1], n).T.copy()
    T.setflags(write=False)
    return T


class BendLine:
    """The equilibrium shape of one finger with its internal forces.

    Arrays ``s, x, y, theta, M, Qx, Qy, kappa`` are sampled along the arc length (ordered by s, with
    every reinforcement edge among the samples); ``at(s)`` evaluates the spectral solution anywhere.
    ``theta`` is continuous along s (not wrapped to (-pi, pi]).
    """

    def __init__(
        self,
        finger: Finger,
        base: Support,
        drive: Support,
        branch: int,
        pieces,
        Q,
        residual: float,
        error_estimate: float,
        nodes: int,
        iterations: int,
    ):
        self.finger = finger
        self.base = base
        self.drive = drive
        self.branch = int(branch)
        self._pieces = tuple(pieces)
        self.Q = np.asarray(Q, dtype=float).copy()
        self.residual = float(residual)
        self.error_estimate = float(error_estimate)
        self.nodes = int(nodes)
        self.iterations = int(iterations)
        s, st = _sample(self._pieces)
        self.s = s
        self.x, self.y, self.theta, self.M = st
        self.kappa = self.M / _stiffness_at_pieces(s, self._pieces)
        self.Qx = np.full_like(s, self.Q[0])
        self.Qy = np.full_like(s, self.Q[1])
        for a in (self.s, self.x, self.y, self.theta, self.M, self.kappa, self.Qx, self.Qy, self.Q):
            a.setflags(write=False)

    # ----- evaluation
    def at(self, s) -> RodState:
        """Position, angle and moment at arc length(s) ``s`` in [0, L] (spectral accuracy)."""
        s_arr = np.atleast_1d(np.asarray(s, dtype=float))
        L = self.finger.length
        if np.any(~np.isfinite(s_arr)) or np.any(s_arr < -1e-12 * L) or np.any(s_arr > L * (1 + 1e-12)):
            raise ParameterError("s", s, f"in [0, L = {L}]")
        out = np.empty((4, s_arr.size))
        assigned = np.zeros(s_arr.size, dtype=bool)
        for p in self._pieces:
            mask = (~assigned) & (s_arr <= p.s1 + 1e-14 * L)
            if not mask.any():
                continue
            values = np.empty((p.coef.shape[0], int(np.count_nonzero(mask))))
            chebyshev_series(p.coef, np.ascontiguousarray(p.local(s_arr[mask])), values)
            out[:, mask] = values
            assigned |= mask
        if np.ndim(s) == 0:
            return RodState(*(float(v[0]) for v in out))  # type: ignore[arg-type]  # a point: floats
        return RodState(*(v.reshape(np.shape(s)) for v in out))

    @property
    def points(self) -> np.ndarray:
        """Sampled centreline as an (N, 2) array (length)."""
        return np.column_stack([self.x, self.y])

    @property
    def length(self) -> float:
        return self.finger.length

    # ----- reactions and energy
    @property
    def drive_force(self) -> np.ndarray:
        """Force vector the drive support exerts on the finger at s = L (force)."""
        return self.Q.copy()

    @property
    def base_force(self) -> np.ndarray:
        """Force vector the base support exerts on the finger at s = 0 (force)."""
        return -self.Q

    @property
    def drive_moment(self) -> float:
        """Moment the drive support exerts on the finger (force * length, counter-clockwise > 0)."""
        return float(self.at(self.finger.length).M)

    @property
    def base_moment(self) -> float:
        """Moment the base support exerts on the finger (force * length, counter-clockwise > 0)."""
        return -float(self.at(0.0).M)

    @cached_property
    def strain_energy(self) -> float:
        """Bending energy ``integral M^2 / (2 EI) ds`` (force * length), by Clenshaw-Curtis quadrature."""
        total = 0.0
        for p in self._pieces:
            x, _, w, _ = cheb.lobatto(max(p.coef.shape[1] + 2, 8))
            m = C.chebval(x, p.coef[3])
            total += 0.5 * (p.s1 - p.s0) * float(w @ (m * (m / p.EI))) / 2.0  # M (M / EI): no overflow for huge EI
        return total

    # ----- geometry
    @cached_property
    def _deflection(self) -> tuple[float, float]:
        chord = self.drive.point - self.base.point
        n = np.array([-chord[1], chord[0]]) / np.linalg.norm(chord)

        def distance(s):
            st = self.at(s)
            return abs((st.x - self.base.x) * n[0] + (st.y - self.base.y) * n[1])

        d = np.abs((self.x - self.base.x) * n[0] + (self.y - self.base.y) * n[1])
        i = int(np.argmax(d))
        lo, hi = self.s[max(i - 1, 0)], self.s[min(i + 1, len(self.s) - 1)]
        from scipy.optimize import minimize_scalar

        res = minimize_scalar(
            lambda s: -distance(s), bounds=(lo, hi), method="bounded", options={"xatol": 1e-12 * self.finger.length}
        )
        if -res.fun >= d[i]:
            return float(-res.fun), float(res.x)
        return float(d[i]), float(self.s[i])

    @cached_property
    def bow_area(self) -> float:
        """Signed area between the finger and the chord from base to drive (length^2; > 0: the finger
        lies to the left of the chord on balance, branch +1), integrated exactly on the series."""
        chord = self.drive.point - self.base.point
        c = chord / np.linalg.norm(chord)
        k = np.arange(max(p.coef.shape[1] for p in self._pieces))
        moments = np.where(k % 2 == 0, 2.0 / (1.0 - k**2 + (k == 1)), 0.0)
        area = 0.0
        for p in self._pieces:
            n = p.coef.shape[1]
            offset = c[0] * (p.coef[1] - np.r_[self.base.y, np.zeros(n - 1)]) - c[1] * (
                p.coef[0] - np.r_[self.base.x, np.zeros(n - 1)]
            )
            area += 0.5 * (p.s1 - p.s0) * float(moments[:n] @ offset)
        return area

    @property
    def max_deflection(self) -> float:
        """Largest distance from the straight line through both supports (length)."""
        return self._deflection[0]

    @property
    def max_deflection_s(self) -> float:
        """Arc length at which the largest deflection occurs (length)."""
        return self._deflection[1]

    # ----- images (arrangements)
    def mirrored(self) -> "BendLine":
        """Mirror image about the x axis (y -> -y, theta -> -theta, M -> -M, Qy -> -Qy)."""
        return self._image(np.diag([1.0, -1.0]), np.zeros(2), theta_sign=-1.0, theta_shift=0.0)

    def rotated_half_turn(self, center) -> "BendLine":
        """Image rotated 180 degrees about ``center`` (theta -> theta + pi, Q -> -Q, M unchanged)."""
        c = np.asarray(center, dtype=float)
        shift = np.pi if np.mean(self.theta) <= 0.0 else -np.pi
        return self._image(-np.eye(2), 2.0 * c, theta_sign=1.0, theta_shift=shift)

    def _image(self, R, shift, theta_sign, theta_shift) -> "BendLine":
        det = float(np.linalg.det(R))
        pieces = []
        for p in self._pieces:
            coef = np.empty_like(p.coef)
            coef[:2] = R @ p.coef[:2]
            coef[:2, 0] += shift
            coef[2] = theta_sign * p.coef[2]
            coef[2, 0] += theta_shift
            coef[3] = det * p.coef[3]
            coef.setflags(write=False)
            pieces.append(_Piece(p.s0, p.s1, p.EI, coef))

        def support(sp: Support) -> Support:
            xy = R @ sp.point + shift
            ang = None if sp.angle is None else theta_sign * sp.angle + theta_shift
            return Support(xy[0], xy[1], ang)

        return BendLine(
            self.finger,
            support(self.base),
            support(self.drive),
            int(round(det)) * self.branch,
            pieces,
            R @ self.Q,
            self.residual,
            self.error_estimate,
            self.nodes,
            self.iterations,
        )

    def __repr__(self):
        return (
            f"BendLine(L={self.finger.length:g}, base=({self.base.x:g}, {self.base.y:g}), "
            f"drive=({self.drive.x:g}, {self.drive.y:g}), drive_force=({self.Q[0]:.6g}, {self.Q[1]:.6g}), "
            f"max_deflection={self.max_deflection:.6g}, residual={self.residual:.1e})"
        )


def _stiffness_at_pieces(s, pieces) -> np.ndarray:
    out = np.empty_like(s)
    lo = 0
    for p in pieces:
        hi = np.searchsorted(s, p.s1, side="right")
        out[lo:hi] = p.EI
        lo = hi
    out[lo:] = pieces[-1].EI
    return out


def _sample(pieces):
    """Arc lengths (uniform within each piece, every piece edge included) and the states there."""
    L = pieces[-1].s1
    s_parts, v_parts = [], []
    for p in pieces:
        count = max(int(np.ceil((SAMPLES - 1) * (p.s1 - p.s0) / L)), 2)
        s_parts.append(np.linspace(p.s0, p.s1, count + 1)[:-1])
        v_parts.append(p.coef @ _uniform_sampling_matrix(count, p.coef.shape[1]))
    s_parts.append(np.array([L]))
    v_parts.append(pieces[-1].coef.sum(axis=1)[:, None])
    return np.concatenate(s_parts), np.concatenate(v_parts, axis=1)


# --------------------------------------------------------------------------------------------
# The collocation system (nondimensional: length 1, plain stiffness 1)
# --------------------------------------------------------------------------------------------
class _System:
    """Collocation system for uniform pieces ``(s0, s1, z)`` of [0, 1] with ``counts`` nodes each.

    Unknowns ``u = [psi (n), mean angle per piece (J), Qx, Qy]`` with ``theta = mean_j + psi / z_j`` on
    piece j and the normalisation ``integral psi = 0`` per piece. ``psi' = M / EI`` stays O(1) however
    stiff a piece is, so a reinforcement of factor 1e6 is as well conditioned as a plain strip.
    """

    def __init__(self, pieces: tuple, counts: tuple, base_clamped: bool, drive_clamped: bool):
        self.pieces, self.counts = pieces, counts
        J = len(pieces)
        n = sum(counts)
        self.n, self.J, self.size = n, J, n + J + 2
        self.offsets = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(int)
        D1 = np.zeros((n, n))
        D2 = np.zeros((n, n))
        w = np.zeros(n)
        inv_z = np.zeros(n)
        piece = np.zeros(n, dtype=int)
        s_nodes = np.zeros(n)
        interior: list[int] = []
        for j, ((s0, s1, z), o, m) in enumerate(zip(pieces, self.offsets, counts)):
            x, D, wl, _ = cheb.lobatto(m)
            h = 0.5 * (s1 - s0)
            D1[o : o + m, o : o + m] = D / h
            D2[o : o + m, o : o + m] = (D @ D) / h**2
            w[o : o + m] = wl * h
            inv_z[o : o + m] = 1.0 / z
            piece[o : o + m] = j
            s_nodes[o : o + m] = s0 + h * (x + 1.0)
            interior.extend(range(o + 1, o + m - 1))
        self.w, self.inv_z, self.piece, self.s = w, inv_z, piece, s_nodes
        inner = np.array(interior, dtype=np.int64)
        self.inner = inner
        self.D2_inner = D2[inner]
        self.first = int(self.offsets[0])
        self.last = int(self.offsets[-1] + counts[-1] - 1)
        size = self.size
        J0 = np.zeros((size, size))
        J0[inner, :n] = D2[inner]

        def angle_row(i):
            row = np.zeros(size)
            row[i] = inv_z[i]
            row[n + piece[i]] = 1.0
            return row

        J0[self.first] = angle_row(self.first) if base_clamped else np.r_[D1[self.first], np.zeros(J + 2)]
        J0[self.last] = angle_row(self.last) if drive_clamped else np.r_[D1[self.last], np.zeros(J + 2)]
        for j in range(J - 1):
            end = self.offsets[j] + counts[j] - 1
            start = self.offsets[j + 1]
            J0[end] = angle_row(end) - angle_row(start)
            J0[start, :n] = D1[end] - D1[start]
        for j in range(J):
            o, m = self.offsets[j], counts[j]
            J0[n + j, o : o + m] = w[o : o + m]
        self.linear_rows = np.r_[np.setdiff1d(np.arange(n), inner), np.arange(n, n + J)]
        self.A_lin = J0[self.linear_rows, : n + J].copy()
        self.J0 = J0
        self.diag_flat = inner * size + inner
        self.mean_flat = inner * size + n + piece[inner]
        self.base_clamped, self.drive_clamped = base_clamped, drive_clamped

    def theta(self, u):
        return u[self.n + self.piece] + u[: self.n] * self.inv_z

    def from_theta(self, theta, Q):
        """Unknown vector for node angles ``theta`` and nondimensional force ``Q``."""
        means = np.bincount(self.piece, weights=self.w * theta) / np.bincount(self.piece, weights=self.w)
        psi = (theta - means[self.piece]) / self.inv_z
        return np.concatenate([psi, means, Q])

    def targets(self, base_angle, drive_angle, dx, dy):
        lin = np.zeros(self.n + self.J)
        if base_angle is not None:
            lin[self.first] = base_angle
        if drive_angle is not None:
            lin[self.last] = drive_angle
        return lin[self.linear_rows], dx, dy

    def residual(self, u, targets):
        n, J = self.n, self.J
        th = self.theta(u)
        qx, qy = u[n + J], u[n + J + 1]
        sn, cs = np.sin(th), np.cos(th)
        F = np.empty(self.size)
        inner = self.inner
        F[inner] = self.D2_inner @ u[:n] - (qx * sn[inner] - qy * cs[inner])
        lin, dx, dy = targets
        F[self.linear_rows] = self.A_lin @ u[: n + J] - lin
        F[n + J] = self.w @ cs - dx
        F[n + J + 1] = self.w @ sn - dy
        return F, sn, cs

    def jacobian(self, u, sn, cs):
        n, J = self.n, self.J
        qx, qy = u[n + J], u[n + J + 1]
        Jm = self.J0.copy()
        inner = self.inner
        g = qx * cs[inner] + qy * sn[inner]
        Jm.flat[self.diag_flat] -= g * self.inv_z[inner]
        Jm.flat[self.mean_flat] = -g
        Jm[inner, n + J] = -sn[inner]
        Jm[inner, n + J + 1] = cs[inner]
        ws, wc = self.w * sn, self.w * cs
        Jm[n + J, :n] = -ws * self.inv_z
        Jm[n + J, n : n + J] = -np.bincount(self.piece, weights=ws, minlength=J)
        Jm[n + J + 1, :n] = wc * self.inv_z
        Jm[n + J + 1, n : n + J] = np.bincount(self.piece, weights=wc, minlength=J)
        return Jm

    def blocks(self, u):
        """Per piece: (psi node values, theta node values)."""
        th = self.theta(u)
        return [(u[o : o + m], th[o : o + m]) for o, m in zip(self.offsets, self.counts)]

    def tail(self, u):
        """Per-piece error estimate: trailing Chebyshev coefficients of psi, scaled to theta where softer."""
        out = []
        for (psi, _), (_, _, z) in zip(self.blocks(u), self.pieces):
            c = cheb.coefficients(psi)
            out.append(np.max(np.abs(c[-3:])) * max(1.0, 1.0 / z))
        return np.array(out)

    def resampled(self, u, new_counts):
        parts = [cheb.resample(psi, m) for (psi, _), m in zip(self.blocks(u), new_counts)]
        return np.concatenate(parts + [u[self.n :]])

    def defect(self, u):
        """Relative ODE defect ``|psi'' - f| / (1 + |f|)`` of the polynomial solution on a grid twice as
        fine as the collocation grid (nondimensional; the measure of scipy's solve_bvp)."""
        qx, qy = u[-2], u[-1]
        worst = 0.0
        for (psi, th), (s0, s1, _) in zip(self.blocks(u), self.pieces):
            value, curvature = cheb.refinement(len(psi))
            t = value @ th
            p2 = (curvature @ psi) / (0.5 * (s1 - s0)) ** 2
            f = qx * np.sin(t) - qy * np.cos(t)
            worst = max(worst, float(np.max(np.abs(p2 - f) / (1.0 + np.abs(f)))))
        return worst

    def on_branch(self, u, dx, dy, branch) -> bool:
        """Whether the solution bows to the ``branch`` side of the chord: signed area between finger and
        chord (+: left) times branch above -BOW_TOL (an S-shape with no net bow belongs to both)."""
        area = 0.0
        start = np.zeros(2)
        for (_, th), (s0, s1, _), m in zip(self.blocks(u), self.pieces, self.counts):
            h = 0.5 * (s1 - s0)
            A = cheb.antiderivative_matrix(m) * h
            px = start[0] + A @ np.cos(th)
            py = start[1] + A @ np.sin(th)
            area += float(cheb.lobatto(m)[2] @ (dx * py - dy * px)) * h
            start = np.array([px[-1], py[-1]])
        return branch * area / np.hypot(dx, dy) > -BOW_TOL


@lru_cache(maxsize=128)
def _system(pieces: tuple, counts: tuple, base_clamped: bool, drive_clamped: bool) -> _System:
    return _System(pieces, counts, base_clamped, drive_clamped)


def _newton(sys: _System, u, targets):
    """Damped Newton with the exact Jacobian; returns (u, iterations, relative size of the last step)
    or raises ConvergenceError."""
    F, sn, cs = sys.residual(u, targets)
    norm = np.max(np.abs(F))
    for it in range(1, _MAX_NEWTON + 1):
        Jm = sys.jacobian(u, sn, cs)
        try:
            du = np.linalg.solve(Jm, -F)
        except np.linalg.LinAlgError:
            raise ConvergenceError("singular Jacobian in the rod solver", norm) from None
        size = np.max(np.abs(du)) / max(1.0, np.max(np.abs(u)))
        step = 1.0
        while True:
            u_new = u + step * du
            F_new, sn_new, cs_new = sys.residual(u_new, targets)
            norm_new = np.max(np.abs(F_new))
            if (
                step == 1.0
                and np.isfinite(norm_new)
                and (size < _STEP_TOL or (size < _STALL_TOL and norm_new > 0.5 * norm))
            ):
                return u_new, it, float(size)
            if np.isfinite(norm_new) and (norm_new < (1.0 - 0.25 * step) * norm or step < 1e-3):
                break
            step *= 0.5
        if not np.isfinite(norm_new) or norm_new > 1e8:
            raise ConvergenceError("rod solver diverged", norm)
        u, F, sn, cs, norm = u_new, F_new, sn_new, cs_new, norm_new
    raise ConvergenceError(f"rod solver did not converge in {_MAX_NEWTON} Newton iterations", norm)


# --------------------------------------------------------------------------------------------
# Initial guesses
# --------------------------------------------------------------------------------------------
_LAMBDA_PC = 4.493409457909064  # first root of tan(x) = x: pinned-clamped buckling
_CRITICAL_LOAD = {
    (True, True): 4.0 * np.pi**2,
    (False, True): _LAMBDA_PC**2,
    (True, False): _LAMBDA_PC**2,
    (False, False): np.pi**2,
}
"""First buckling loads (EI / L^2) by (base clamped, drive clamped)."""


def _mode(s, base_clamped, drive_clamped):
    """Normalised first buckling mode of the tangent angle (bowing to the left of the chord)."""
    if base_clamped and drive_clamped:
        g = np.sin(2 * np.pi * s)
    elif not base_clamped and drive_clamped:
        g = _LAMBDA_PC * np.cos(_LAMBDA_PC * s) - np.sin(_LAMBDA_PC)
    elif base_clamped and not drive_clamped:
        g = -(_LAMBDA_PC * np.cos(_LAMBDA_PC * (1 - s)) - np.sin(_LAMBDA_PC))
    else:
        g = np.cos(np.pi * s)
    return g / np.max(np.abs(g))


def _cold_guess(sys: _System, psi, chord, base_angle, drive_angle, branch):
    """Chord angle + zero-mean end-angle ramps + the first mode scaled to the chord length, with the
    critical load along the chord."""
    s = sys.s
    ramp = np.zeros_like(s)
    if base_angle is not None:
        ramp += (base_angle - psi) * (1 - s) * (1 - 3 * s)
    if drive_angle is not None:
        ramp += (drive_angle - psi) * s * (3 * s - 2)
    g = branch * _mode(s, base_angle is not None, drive_angle is not None)
    amps = np.linspace(0.0, 3.0, 121)
    proj = np.cos(ramp[None, :] + amps[:, None] * g[None, :]) @ sys.w - chord
    k = np.flatnonzero(np.diff(np.sign(proj)) != 0)
    if proj[0] <= 0.0:
        amp = 0.0
    elif len(k) == 0:
        amp = amps[-1]
    else:
        i = k[0]
        amp = amps[i] - proj[i] * (amps[i + 1] - amps[i]) / (proj[i + 1] - proj[i])
    P = _CRITICAL_LOAD[(base_angle is not None, drive_angle is not None)]
    return sys.from_theta(psi + ramp + amp * g, np.array([-P * np.cos(psi), -P * np.sin(psi)]))


# --------------------------------------------------------------------------------------------
# Public solver
# --------------------------------------------------------------------------------------------
def _validate_supports(finger: Finger, base: Support, drive: Support, branch):
    if not isinstance(finger, Finger):
        raise ParameterError("finger", finger, "a Finger")
    if not isinstance(base, Support):
        raise ParameterError("base", base, "a Support")
    if not isinstance(drive, Support):
        raise ParameterError("drive", drive, "a Support")
    if branch not in (1, -1):
        raise ParameterError("branch", branch, "+1 or -1")
    dist = float(np.hypot(drive.x - base.x, drive.y - base.y))
    if not dist < finger.length:
        raise ParameterError(
            "drive",
            (drive.x, drive.y),
            f"closer to the base than the finger length {finger.length:g}",
            f"distance between supports {dist:.6g}",
        )
    if dist <= 1e-9 * finger.length:
        raise ParameterError("drive", (drive.x, drive.y), "distinct from the base support")


def _initial_counts(pieces):
    return tuple(max(_MIN_NODES, int(np.ceil(_NODES_PER_LENGTH * (b - a)))) for a, b, _ in pieces)


def _solve_nondimensional(pieces, base_angle, drive_angle, dx, dy, branch, tol, start=None, counts=None):
    """Solve on [0, 1] with plain stiffness 1, refining the grid until the tail is below ``tol``.

    ``start(sys)`` gives the first Newton iterate (default: the cold guess). Returns
    (sys, u, iterations, error estimate)."""
    chord = float(np.hypot(dx, dy))
    psi = float(np.arctan2(dy, dx))
    counts = counts or _initial_counts(pieces)
    iterations = 0
    u = None
    while True:
        sys = _system(pieces, counts, base_angle is not None, drive_angle is not None)
        if u is None:
            u = start(sys) if start is not None else _cold_guess(sys, psi, chord, base_angle, drive_angle, branch)
        u, its, last_step = _newton(sys, u, sys.targets(base_angle, drive_angle, dx, dy))
        iterations += its
        tail = sys.tail(u)
        if np.all(tail <= tol):
            return sys, u, iterations, max(float(np.max(tail)), last_step)
        new_counts = tuple(min(_MAX_NODES, int(np.ceil(1.5 * m))) if e > tol else m for m, e in zip(counts, tail))
        if new_counts == counts or sum(new_counts) > _MAX_TOTAL_NODES:
            raise ConvergenceError(
                f"rod solver needs more than {sum(counts)} nodes to reach tol {tol:g} "
                "(a very sharp bend: is a stiff segment too close to a clamp?)",
                float(np.max(tail)),
            )
        u = sys.resampled(u, new_counts)
        counts = new_counts


def solve_finger(
    finger: Finger,
    base: Support,
    drive: Support,
    branch: int = +1,
    guess: BendLine | None = None,
    tol: float = DEFAULT_TOL,
) -> BendLine:
    """Equilibrium bend line of ``finger`` from ``base`` (s = 0) to ``drive`` (s = L).

    ``branch=+1`` picks the equilibrium that bows to the left of the chord from base to drive (for the
    upper finger of docs/model.md: away from the gripper axis), ``-1`` the other side. ``guess``: a BendLine
    of the same finger (e.g. the previous stroke of a sweep) to start Newton from. ``tol``: bound on the
    trailing Chebyshev coefficients of theta (rad), which bounds the position error in units of L.
    Raises ParameterError for bad input, ConvergenceError (with the residual) when no equilibrium is
    found, BranchError when only the other branch is found.
    """
    _validate_supports(finger, base, drive, branch)
    tol = require_finite("tol", tol)
    if not 1e-14 <= tol <= 1e-2:
        raise ParameterError("tol", tol, "in [1e-14, 1e-2]")
    if guess is not None and not isinstance(guess, BendLine):
        raise ParameterError("guess", guess, "a BendLine or None")
    L, EI = finger.length, finger.EI
    pieces = finger.pieces()
    dx, dy = (drive.x - base.x) / L, (drive.y - base.y) / L

    attempts: list[tuple] = []
    if guess is not None:
        if guess.finger.pieces() != pieces:
            raise ParameterError("guess", guess, "a BendLine of a finger with the same reinforcements")
        counts = tuple(int(p.coef.shape[1] - 1) for p in guess._pieces)
        attempts.append((_start_from_bendline(guess, L, EI), counts))
    attempts.append((None, None))
    last_error = None
    for start, counts in attempts:
        try:
            sys, u, its, tail = _solve_nondimensional(
                pieces, base.angle, drive.angle, dx, dy, branch, tol, start=start, counts=counts
            )
        except ConvergenceError as err:
            last_error = err
            continue
        if sys.on_branch(u, dx, dy, branch):
            return _make_bendline(finger, base, drive, branch, sys, u, its, tail)
        last_error = BranchError("rod solver converged on the other buckling branch", sys.defect(u))
    sys, u, its, tail = _continuation(pieces, base.angle, drive.angle, dx, dy, branch, tol, last_error)
    return _make_bendline(finger, base, drive, branch, sys, u, its, tail)


def _continuation(pieces, base_angle, drive_angle, dx, dy, branch, tol, last_error):
    """Follow the branch from an easy problem to the requested one, adapting the step; the fallback
    when Newton from the cold guess fails. At t = 0 the finger is plain (all factors 1), its chord
    0.995 L and its clamped ends along the chord; factors move as ``z**t``, chord and angles linearly."""
    chord = float(np.hypot(dx, dy))
    psi = float(np.arctan2(dy, dx))
    easy = max(chord, 0.995)
    plain = all(z == 1.0 for _, _, z in pieces)
    if easy == chord and base_angle is None and drive_angle is None and plain:
        raise last_error

    def problem(t):
        c = easy + t * (chord - easy)
        ba = None if base_angle is None else psi + t * (base_angle - psi)
        da = None if drive_angle is None else psi + t * (drive_angle - psi)
        return tuple((a, b, z**t) for a, b, z in pieces), ba, da, c * np.cos(psi), c * np.sin(psi)

    sys, u, total, tail = _solve_nondimensional(*problem(0.0), branch, tol)
    t, dt = 0.0, 0.1
    while t < 1.0:
        t_next = min(1.0, t + dt)
        try:
            sys_n, u_n, its, tail = _solve_nondimensional(
                *problem(t_next), branch, tol, start=lambda new, old=sys, u=u: _carry(old, u, new), counts=sys.counts
            )
        except ConvergenceError as err:
            dt *= 0.5
            if dt < 1e-4:
                raise ConvergenceError(
                    f"no equilibrium found on branch {branch:+d} (bowing to the "
                    f"{'left' if branch > 0 else 'right'} of the chord from base to drive): the continuation "
                    f"from a plain, nearly straight finger stopped at t = {t:.4f} of the way; close to full "
                    "extension with a clamp angle across the chord the finger may only bend the other way, "
                    "and very stiff segments next to a clamp need a larger stroke",
                    err.residual,
                ) from err
            continue
        total += its
        sys, u, t = sys_n, u_n, t_next
        dt = min(0.25, dt * 1.5)
    if not sys.on_branch(u, dx, dy, branch):
        raise BranchError("rod solver converged on the other buckling branch", sys.defect(u))
    return sys, u, total, tail


def _carry(old: _System, u, new: _System):
    """Start vector on grid ``new`` from the solution ``u`` on grid ``old`` (same piece edges)."""
    theta = np.concatenate([cheb.resample(th, m) for (_, th), m in zip(old.blocks(u), new.counts)])
    return new.from_theta(theta, u[-2:])


def _start_from_bendline(guess: BendLine, L, EI):
    def start(sys: _System):
        return sys.from_theta(guess.at(sys.s * L).theta, guess.Q * L**2 / EI)

    return start


def _make_bendline(finger, base, drive, branch, sys: _System, u, iterations, tail):
    L, EI = finger.length, finger.EI
    pieces = []
    start = np.array([base.x, base.y], dtype=float)
    for (psi, th), (s0, s1, zf) in zip(sys.blocks(u), sys.pieces):
        h = 0.5 * (s1 - s0) * L
        A = cheb.antiderivative_coefficients(len(th)) * h
        c_x = A @ np.cos(th)
        c_y = A @ np.sin(th)
        c_x[0] += start[0]
        c_y[0] += start[1]
        start = np.array([c_x.sum(), c_y.sum()])
        # M = EI z theta' = EI psi': from psi, so that a stiff piece's moment keeps its digits.
        c_M = (cheb.derivative_matrix(len(psi)) @ cheb.coefficients(psi)) * (2.0 * EI / ((s1 - s0) * L))
        pieces.append(_Piece.from_angle(s0 * L, s1 * L, EI * zf, cheb.coefficients(th), c_x, c_y, c_M))
    closure = max(abs(start[0] - drive.x), abs(start[1] - drive.y)) / L
    residual = max(sys.defect(u), closure)
    if not np.isfinite(residual) or not np.all(np.isfinite(u)):
        raise ConvergenceError("rod solver produced a non-finite solution", residual)
    Q = u[-2:] * EI / L**2
    return BendLine(finger, base, drive, branch, pieces, Q, residual, tail, sys.n, iterations)
