"""The compiled (numba) inner loops: the free rod's spectral integration of the exact grip and the
signed distance to an ellipse.

``integrate_parts``: one call integrates a batch of free pieces (a Newton iterate of the grip and its finite-difference
columns) part by part: on each part theta at the Chebyshev-Lobatto nodes tau in [0, 1] solves
theta = theta_0 + a + (l^2 / EI) P (e (Qx sin theta - Qy cos theta)) by Newton (P = S S, S the
antiderivative matrix from tau = 0; a = (l / EI) (M_0 tau + the natural moment's integral); e = the
in-plane stretch 1 + eps0), then x, y, M and the strain energy follow by spectral integration. The
arithmetic is that of the numpy loop it replaced, column by column, so that a grip costs
microseconds per piece instead of the milliseconds of numpy call overhead (issue 12).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, error_model="numpy")
def _solve_in_place(J, g):
    """g <- J^-1 g by Gaussian elimination with partial pivoting (J is overwritten); False when J
    is singular."""
    n = g.shape[0]
    for k in range(n):
        p = k
        big = abs(J[k, k])
        for i in range(k + 1, n):
            if abs(J[i, k]) > big:
                big = abs(J[i, k])
                p = i
        if big == 0.0:
            return False
        if p != k:
            for j in range(k, n):
                J[k, j], J[p, j] = J[p, j], J[k, j]
            g[k], g[p] = g[p], g[k]
        inv = 1.0 / J[k, k]
        for i in range(k + 1, n):
            f = J[i, k] * inv
            if f != 0.0:
                for j in range(k + 1, n):
                    J[i, j] -= f * J[k, j]
                g[i] -= f * g[k]
    for k in range(n - 1, -1, -1):
        acc = g[k]
        for j in range(k + 1, n):
            acc -= J[k, j] * g[j]
        g[k] = acc / J[k, k]
    return True


@njit(cache=True, nogil=True, error_model="numpy")
def integrate_parts(state, qx, qy, EI, part, m, tau, S, P, plain, natural, stretch, tol, newton_max, nodes):
    """Integrate columns b of ``state`` (5, B: x, y, theta, M, energy; updated in place) over ``m``
    equal parts of length ``part[b]`` with the force (qx[b], qy[b]) and stiffness EI. Unless
    ``plain`` (no natural moment or strain; the two arrays are then not read): natural (m, B, n),
    the natural moment's integral over EI at the nodes, from each part's start; stretch (m, B, n),
    1 + eps0 there. nodes (m, 5, B, n) receives the node values (for sampling; with m = 1 it may be
    (1, 5, B, n) and is overwritten part by part). Returns ok (B,): False where a part's Newton
    iteration did not converge."""
    n = tau.shape[0]
    B = state.shape[1]
    ok = np.ones(B, dtype=np.bool_)
    th = np.empty(n)
    f = np.empty(n)
    d = np.empty(n)
    G = np.empty(n)
    a = np.empty(n)
    J = np.empty((n, n))
    for b in range(B):
        lin = part[b] / EI
        quad = part[b] * part[b] / EI
        Qx, Qy = qx[b], qy[b]
        for j in range(m):
            jj = j if nodes.shape[0] == m else 0
            th0, M0 = state[2, b], state[3, b]
            sn0, cs0 = np.sin(th0), np.cos(th0)
            for i in range(n):
                a[i] = lin * M0 * tau[i] + (0.0 if plain else natural[j, b, i])
                t2 = tau[i] * tau[i]
                th[i] = th0 + a[i] + quad * ((Qx * sn0 - Qy * cs0) * 0.5 * t2 + (Qx * cs0 + Qy * sn0) * a[i] * t2 / 6.0)
            converged = False
            for _ in range(newton_max):
                for i in range(n):
                    sn, cs = np.sin(th[i]), np.cos(th[i])
                    e = 1.0 if plain else stretch[j, b, i]
                    f[i] = e * (Qx * sn - Qy * cs)
                    d[i] = e * (Qx * cs + Qy * sn)
                for i in range(n):
                    acc = 0.0
                    for k in range(n):
                        acc += P[i, k] * f[k]
                        J[i, k] = -quad * P[i, k] * d[k]
                    J[i, i] += 1.0
                    G[i] = th[i] - th0 - a[i] - quad * acc
                if not _solve_in_place(J, G):
                    break
                big_step, big_th, finite = 0.0, 0.0, True
                for i in range(n):
                    th[i] -= G[i]
                    finite = finite and np.isfinite(th[i])
                    big_step = max(big_step, abs(G[i]))
                    big_th = max(big_th, abs(th[i]))
                if not finite:
                    break
                if big_step <= tol * (1.0 + big_th):
                    converged = True
                    break
            if not converged:
                ok[b] = False
            for i in range(n):
                sn, cs = np.sin(th[i]), np.cos(th[i])
                e = 1.0 if plain else stretch[j, b, i]
                f[i] = e * (Qx * sn - Qy * cs)
                d[i] = e * cs
                G[i] = e * sn
            x0, y0, E0 = state[0, b], state[1, b], state[4, b]
            for i in range(n):
                mi, xi, yi = 0.0, 0.0, 0.0
                for k in range(n):
                    mi += S[i, k] * f[k]
                    xi += S[i, k] * d[k]
                    yi += S[i, k] * G[k]
                nodes[jj, 0, b, i] = x0 + part[b] * xi
                nodes[jj, 1, b, i] = y0 + part[b] * yi
                nodes[jj, 2, b, i] = th[i]
                nodes[jj, 3, b, i] = M0 + part[b] * mi
            for i in range(n):
                ei = 0.0
                for k in range(n):
                    ei += S[i, k] * nodes[jj, 3, b, k] * nodes[jj, 3, b, k]
                nodes[jj, 4, b, i] = E0 + 0.5 * part[b] / EI * ei
            for r in range(5):
                state[r, b] = nodes[jj, r, b, n - 1]
    return ok


@njit(cache=True, nogil=True, error_model="numpy")
def integrate_free(
    state, qx, qy, s0, s1, piece_start, piece_end, piece_EI, reach, parts_max, tau, S, P, tol, newton_max
):
    """The free piece [s0, s1] (B,) of a finger through its stiffness pieces (piece_start,
    piece_end, piece_EI (K,)), without a natural moment: ``state`` (5, B) is updated in place. A
    piece is cut into the same number of parts in every column (the largest turning over ``reach``:
    the finite-difference columns of a Jacobian must share the discretisation). False (and state
    NaN) where the state is not finite or a piece would turn by more than reach times parts_max (a
    wild Newton iterate: the whole batch), or a part's iteration did not converge (that column)."""
    B = state.shape[1]
    n = tau.shape[0]
    ok = np.ones(B, dtype=np.bool_)
    lo, seg = np.empty(B), np.empty(B)
    nodes = np.empty((1, 5, B, n))
    dummy = np.empty((1, 1, 1))
    for p in range(piece_start.shape[0]):
        longest = 0.0
        for b in range(B):
            lo[b] = min(max(piece_start[p], s0[b]), s1[b])
            seg[b] = min(max(piece_end[p], s0[b]), s1[b]) - lo[b]
            longest = max(longest, abs(seg[b]))
        if longest <= 0.0:
            continue
        EI = piece_EI[p]
        most = 0.0
        finite = True
        for b in range(B):
            for r in range(5):
                finite = finite and np.isfinite(state[r, b])
            q = np.hypot(qx[b], qy[b])
            ell = abs(seg[b])
            turn = ell * (np.sqrt(q / EI) + (abs(state[3, b]) + q * ell) / EI)
            if not turn <= reach * parts_max:
                finite = False
            most = max(most, turn)
        if not finite:
            state[:, :] = np.nan
            ok[:] = False
            return ok
        m = max(1, int(np.ceil(most / reach)))
        part = seg / m
        ok &= integrate_parts(state, qx, qy, EI, part, m, tau, S, P, True, dummy, dummy, tol, newton_max, nodes)
    for b in range(B):
        if not ok[b]:
            state[:, b] = np.nan
    return ok


@njit(cache=True, nogil=True, error_model="numpy")
def ellipse_distance(u, v, a, b, iterations):
    """Signed distance (M,) from points (u, v) (M,) in the ellipse frame to x^2/a^2 + y^2/b^2 = 1,
    positive outside: Eberly's bisection, point by point, as ``contact.ellipse_signed_distance``."""
    out = np.empty(u.shape[0])
    for i in range(u.shape[0]):
        p, q = abs(u[i]), abs(v[i])
        A, Bb = a, b
        if A < Bb:
            p, q, A, Bb = q, p, Bb, A
        if A == Bb:
            out[i] = np.hypot(p, q) - A
            continue
        z0, z1 = p / A, q / Bb
        g = z0 * z0 + z1 * z1 - 1.0
        r0 = (A / Bb) ** 2
        n0 = r0 * z0
        s0 = z1 - 1.0
        s1 = 0.0 if g < 0.0 else np.hypot(n0, z1) - 1.0
        lo, hi = min(s0, s1), max(s0, s1)
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            ratio0 = n0 / (mid + r0)
            ratio1 = z1 / (mid + 1.0)
            if ratio0 * ratio0 + ratio1 * ratio1 - 1.0 > 0.0:
                lo = mid
            else:
                hi = mid
        sbar = 0.5 * (lo + hi)
        x0 = r0 * p / (sbar + r0)
        x1 = q / (sbar + 1.0)
        focal = A * A - Bb * Bb
        if q == 0.0 and p * A < focal:  # on the major axis inside: the closest point may be off it
            x0 = A * A * p / focal
            x1 = Bb * np.sqrt(max(1.0 - (x0 / A) ** 2, 0.0))
        dist = np.hypot(x0 - p, x1 - q)
        out[i] = -dist if g < 0.0 else dist
    return out
