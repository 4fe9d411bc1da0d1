"""Closed-form (elliptic-integral) elastica of a straight rod buckled by end shortening.

Reference solutions for the rod solver. Frame: base at the origin (s = 0), drive at (L - d, 0)
(s = L), first mode bowing to +y. ``k = sin(alpha / 2)`` with ``alpha`` the largest tangent angle
relative to the line of the end force, ``m = k^2`` the parameter of scipy's elliptic functions,
``lambda = sqrt(P / EI)``.

- ``pinned_pinned``: ``lambda L = 2K``, ``d = 2 L (1 - E/K)``, ``y_max = k L / K``, ``P = 4 K^2 EI / L^2``.
- ``clamped_clamped`` (symmetric first mode): ``lambda L = 4K``, same ``d`` and ``y_max``,
  ``P = 16 K^2 EI / L^2``, no lateral reaction.
- ``clamped_pinned`` (thesis Model 1 with y0 = 0: pinned base, clamped drive): the pin is an inflection
  point on the force line, the clamp where the tangent is parallel to the chord; in the frame of the
  force ``lambda s = F(phi) - K``, ``lambda X = 2 (E(phi) - E) - (F(phi) - K)``, ``lambda Y = -2 k cos(phi)``.
  The end force has a lateral component.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipj, ellipk, elliprd, elliprf

from .errors import ParameterError, require_positive


def ellipkinc(phi, m):
    """Incomplete elliptic integral of the first kind F(phi | m), any real phi, via Carlson's R_F.

    scipy 1.17.1's ``ellipkinc``/``ellipeinc`` return wrong values at isolated amplitudes (e.g.
    ``ellipeinc(1.8963787042515918, 0.546431942622192)`` gives 1.2189 instead of 1.5506), so the
    closed forms use Carlson's symmetric integrals with reduction by multiples of pi.
    """
    phi = np.asarray(phi, dtype=float)
    j = np.round(phi / np.pi)
    r = phi - j * np.pi
    sn, cs = np.sin(r), np.cos(r)
    return 2.0 * j * ellipk(m) + sn * elliprf(cs * cs, 1.0 - m * sn * sn, 1.0)


def ellipeinc(phi, m):
    """Incomplete elliptic integral of the second kind E(phi | m), any real phi (see ``ellipkinc``)."""
    phi = np.asarray(phi, dtype=float)
    j = np.round(phi / np.pi)
    r = phi - j * np.pi
    sn, cs = np.sin(r), np.cos(r)
    d = 1.0 - m * sn * sn
    return 2.0 * j * ellipe(m) + sn * elliprf(cs * cs, d, 1.0) - (m / 3.0) * sn**3 * elliprd(cs * cs, d, 1.0)


@dataclass(frozen=True)
class ElasticaSolution:
    """A closed-form elastica.

    load: magnitude of the end force P (force). drive_force: the force vector the drive exerts on
    the rod at s = L (force); its y component is the lateral reaction. k: elliptic modulus.
    max_deflection: largest distance from the chord (length). base_moment, drive_moment: moments the
    supports exert on the rod (force * length, counter-clockwise > 0). shape(s) -> (x, y, theta).
    """

    kind: str
    stroke: float
    length: float
    EI: float
    k: float
    load: float
    drive_force: np.ndarray
    max_deflection: float
    base_moment: float
    drive_moment: float
    shape: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]

    @property
    def lateral_reaction(self) -> float:
        """Component of the drive force perpendicular to the chord (force)."""
        return float(self.drive_force[1])


def _check(stroke, length, EI):
    L = require_positive("length", length)
    require_positive("EI", EI)
    d = require_positive("stroke", stroke)
    if d >= L:
        raise ParameterError("stroke", stroke, f"< length = {L}")
    return d / L


def _modulus_for_symmetric(dn: float) -> float:
    """m with 2 (1 - E(m)/K(m)) = dn (nondimensional shortening of the pinned-pinned elastica)."""
    if not 0.0 < dn < 2.0:
        raise ParameterError("stroke", dn, "in (0, 2 L) for the pinned-pinned elastica")
    return brentq(
        lambda m: 2.0 * (1.0 - ellipe(m) / ellipk(m)) - dn, 1e-300, 1.0 - 1e-16, xtol=1e-300, rtol=1e-15, maxiter=500
    )


def pinned_pinned(stroke, length=1.0, EI=1.0) -> ElasticaSolution:
    """Euler's pinned-pinned elastica shortened by ``stroke`` (first mode)."""
    dn = _check(stroke, length, EI)
    m = _modulus_for_symmetric(dn)
    k, K, E = np.sqrt(m), ellipk(m), ellipe(m)
    L = float(length)
    lam = 2.0 * K / L
    P = lam**2 * EI

    def shape(s):
        s = np.asarray(s, dtype=float)
        sn, cn, dn_, ph = ellipj(lam * s + K, m)
        x = -s + (2.0 / lam) * (ellipeinc(ph, m) - E)
        y = -(2.0 * k / lam) * cn
        theta = 2.0 * np.arcsin(k * sn)
        return x, y, theta

    return ElasticaSolution(
        "pinned-pinned",
        float(stroke),
        L,
        float(EI),
        float(k),
        float(P),
        np.array([-P, 0.0]),
        float(k * L / K),
        0.0,
        0.0,
        shape,
    )


def clamped_clamped(stroke, length=1.0, EI=1.0) -> ElasticaSolution:
    """Clamped-clamped elastica shortened by ``stroke`` (symmetric first mode)."""
    dn = _check(stroke, length, EI)
    m = _modulus_for_symmetric(dn)
    k, K = np.sqrt(m), ellipk(m)
    L = float(length)
    lam = 4.0 * K / L
    P = lam**2 * EI

    def shape(s):
        s = np.asarray(s, dtype=float)
        sn, cn, dn_, ph = ellipj(lam * s, m)
        x = -s + (2.0 / lam) * ellipeinc(ph, m)
        y = (2.0 * k / lam) * (1.0 - cn)
        theta = 2.0 * np.arcsin(k * sn)
        return x, y, theta

    # theta' = 2 k lambda at both clamps: the base pushes counter-clockwise, the drive clockwise.
    M_clamp = 2.0 * k * lam * EI
    return ElasticaSolution(
        "clamped-clamped",
        float(stroke),
        L,
        float(EI),
        float(k),
        float(P),
        np.array([-P, 0.0]),
        float(k * L / K),
        -M_clamp,
        M_clamp,
        shape,
    )


def _clamped_pinned_frame(k, phi1):
    """Chord vector (times lambda) and end tangent angle in the force frame, from the pin (phi = pi/2)."""
    m = k * k
    K, E = ellipk(m), ellipe(m)
    X = 2.0 * (ellipeinc(phi1, m) - E) - (ellipkinc(phi1, m) - K)
    Y = -2.0 * k * np.cos(phi1)
    tangent = 2.0 * np.arcsin(k * np.sin(phi1))
    return X, Y, tangent


def _clamp_amplitude(k):
    """End amplitude phi1 where the tangent is parallel to (and along) the chord from the pin."""

    def mismatch(phi1):
        X, Y, tangent = _clamped_pinned_frame(k, phi1)
        return np.angle(np.exp(1j * (np.arctan2(Y, X) - tangent)))

    lo, hi = 1.5 * np.pi + 1e-9, 2.5 * np.pi - 1e-9
    grid = np.linspace(lo, hi, 200)
    vals = np.array([mismatch(p) for p in grid])
    for i in range(len(grid) - 1):
        if np.sign(vals[i]) != np.sign(vals[i + 1]) and abs(vals[i] - vals[i + 1]) < np.pi:
            return brentq(mismatch, grid[i], grid[i + 1], xtol=1e-15, rtol=1e-15, maxiter=200)
    raise ParameterError("stroke", k, "within the range of the clamped-pinned first mode")


def _clamped_pinned_shortening(k):
    m = k * k
    phi1 = _clamp_amplitude(k)
    X, Y, _ = _clamped_pinned_frame(k, phi1)
    lamL = ellipkinc(phi1, m) - ellipk(m)
    return 1.0 - np.hypot(X, Y) / lamL, phi1


def clamped_pinned(stroke, length=1.0, EI=1.0) -> ElasticaSolution:
    """Elastica pinned at the base (s = 0) and clamped parallel to the chord at the drive (s = L)."""
    dn = _check(stroke, length, EI)
    k_hi = 0.9  # d(k_hi) = 0.87 L: beyond it the clamp amplitude leaves the bracket of _clamp_amplitude
    d_hi = _clamped_pinned_shortening(k_hi)[0]
    if dn >= d_hi:
        raise ParameterError("stroke", stroke, f"< {d_hi:.4f} L for the clamped-pinned closed form")
    k = brentq(lambda kk: _clamped_pinned_shortening(kk)[0] - dn, 1e-9, k_hi, xtol=1e-16, rtol=1e-15, maxiter=500)
    _, phi1 = _clamped_pinned_shortening(k)
    m = k * k
    K, E = ellipk(m), ellipe(m)
    L = float(length)
    lam = (ellipkinc(phi1, m) - K) / L
    P = lam**2 * EI
    X1, Y1, _ = _clamped_pinned_frame(k, phi1)
    gamma = np.arctan2(Y1, X1)  # chord direction in the force frame
    c, s_ = np.cos(-gamma), np.sin(-gamma)

    def shape(s):
        s = np.asarray(s, dtype=float)
        u = K + lam * s
        sn, cn, dn_, ph = ellipj(u, m)
        X = (2.0 * (ellipeinc(ph, m) - E) - (u - K)) / lam
        Y = -2.0 * k * cn / lam
        theta = 2.0 * np.arcsin(k * sn) - gamma
        return c * X - s_ * Y, s_ * X + c * Y, theta

    force = np.array([c * (-P), s_ * (-P)])
    # Moment at the clamp: M(L) = EI theta'(L); the drive exerts M(L) on the rod.
    sn1, cn1, dn1, _ = ellipj(K + lam * L, m)
    dtheta = 2.0 * k * lam * cn1 * dn1 / np.sqrt(1.0 - (k * sn1) ** 2)
    ss = np.linspace(0.0, L, 4001)
    x, y, _ = shape(ss)
    i = int(np.argmax(y))
    ymax = brentq(lambda t: _slope(shape, t), ss[max(i - 1, 0)], ss[min(i + 1, len(ss) - 1)], xtol=1e-15)
    return ElasticaSolution(
        "clamped-pinned",
        float(stroke),
        L,
        float(EI),
        float(k),
        float(P),
        force,
        float(shape(ymax)[1]),
        0.0,
        float(EI * dtheta),
        shape,
    )


def _slope(shape, s):
    """sin(theta): zero where y is extremal."""
    return float(np.sin(shape(s)[2]))


SOLUTIONS = {"pinned-pinned": pinned_pinned, "clamped-clamped": clamped_clamped, "clamped-pinned": clamped_pinned}
