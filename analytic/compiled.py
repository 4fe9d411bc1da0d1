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
def _lu_factor(J, piv):
    """J <- its LU factors with partial pivoting (row k swapped with piv[k]); False when singular."""
    n = J.shape[0]
    for k in range(n):
        p = k
        big = abs(J[k, k])
        for i in range(k + 1, n):
            if abs(J[i, k]) > big:
                big = abs(J[i, k])
                p = i
        if not big > 0.0:
            return False
        piv[k] = p
        if p != k:
            for j in range(n):
                J[k, j], J[p, j] = J[p, j], J[k, j]
        inv = 1.0 / J[k, k]
        for i in range(k + 1, n):
            J[i, k] *= inv
            f = J[i, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    J[i, j] -= f * J[k, j]
    return True


@njit(cache=True, nogil=True, error_model="numpy")
def _lu_solve(J, piv, g):
    """g <- A^-1 g for A's factors J, piv from ``_lu_factor``."""
    n = g.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            g[k], g[p] = g[p], g[k]
        for i in range(k + 1, n):
            g[i] -= J[i, k] * g[k]
    for k in range(n - 1, -1, -1):
        acc = g[k]
        for j in range(k + 1, n):
            acc -= J[k, j] * g[j]
        g[k] = acc / J[k, k]


@njit(cache=True, nogil=True, error_model="numpy")
def _part_newton(th, th0, a, e, quad, Qx, Qy, P, tol, newton_max, f, d, G, J, piv, chord):
    """Newton's iteration for one part's theta at the nodes (th: the first iterate, solved in
    place); False where it does not converge. chord: J, piv hold the factors of a neighbouring
    column's Jacobian, used as they are (the simplified Newton of a finite-difference neighbour:
    it contracts by about the neighbour's distance per step); otherwise each step factors its own
    into J, piv (the last is the one to reuse)."""
    n = th.shape[0]
    for _ in range(newton_max):
        for i in range(n):
            sn, cs = np.sin(th[i]), np.cos(th[i])
            f[i] = e[i] * (Qx * sn - Qy * cs)
            d[i] = e[i] * (Qx * cs + Qy * sn)
        for i in range(n):
            acc = 0.0
            for k in range(n):
                acc += P[i, k] * f[k]
            G[i] = th[i] - th0 - a[i] - quad * acc
        if not chord:
            for i in range(n):
                for k in range(n):
                    J[i, k] = -quad * P[i, k] * d[k]
                J[i, i] += 1.0
            if not _lu_factor(J, piv):
                return False
        _lu_solve(J, piv, G)
        big_step, big_th, finite = 0.0, 0.0, True
        for i in range(n):
            th[i] -= G[i]
            finite = finite and np.isfinite(th[i])
            big_step = max(big_step, abs(G[i]))
            big_th = max(big_th, abs(th[i]))
        if not finite:
            return False
        if big_step <= tol * (1.0 + big_th):
            return True
    return False


CHORD_STEPS = 6
"""Simplified-Newton steps a finite-difference neighbour gets before it starts afresh."""


@njit(cache=True, nogil=True, error_model="numpy")
def integrate_parts(
    state, qx, qy, EI, part, m, tau, S, P, plain, natural, stretch, tol, newton_max, nodes, near_first=False
):
    """Integrate columns b of ``state`` (5, B: x, y, theta, M, energy; updated in place) over ``m``
    equal parts of length ``part[b]`` with the force (qx[b], qy[b]) and stiffness EI. Unless
    ``plain`` (no natural moment or strain; the two arrays are then not read): natural (m, B, n),
    the natural moment's integral over EI at the nodes, from each part's start; stretch (m, B, n),
    1 + eps0 there. nodes (m, 5, B, n) receives the node values (for sampling; with m = 1 it may be
    (1, 5, B, n) and is overwritten part by part). near_first: the columns are finite-difference
    neighbours of column 0, whose theta (shifted by the difference of the parts' first angles) is
    their first iterate and whose last Jacobian their simplified Newton's (a column that does not
    converge so within CHORD_STEPS starts again from the series with Newton's own). Returns ok
    (B,): False where a part's Newton iteration did not converge."""
    n = tau.shape[0]
    B = state.shape[1]
    ok = np.ones(B, dtype=np.bool_)
    th = np.empty(n)
    f = np.empty(n)
    d = np.empty(n)
    G = np.empty(n)
    a = np.empty(n)
    e = np.ones(n)
    J = np.empty((n, n))
    piv = np.empty(n, dtype=np.int64)
    first = np.empty((m, n + 1))  # column 0's first angle and theta at the nodes, part by part
    first_J = np.empty((m, n, n))  # and its last Jacobian's factors
    first_piv = np.empty((m, n), dtype=np.int64)
    first_ok = np.zeros(m, dtype=np.bool_)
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
                if not plain:
                    e[i] = stretch[j, b, i]
            converged = False
            if near_first and b > 0 and first_ok[j]:
                for i in range(n):
                    th[i] = first[j, i + 1] + (th0 - first[j, 0])
                converged = _part_newton(
                    th, th0, a, e, quad, Qx, Qy, P, tol, CHORD_STEPS, f, d, G, first_J[j], first_piv[j], True
                )
            if not converged:
                for i in range(n):  # the Taylor series to tau^3 as the first iterate
                    t2 = tau[i] * tau[i]
                    th[i] = (
                        th0 + a[i] + quad * ((Qx * sn0 - Qy * cs0) * 0.5 * t2 + (Qx * cs0 + Qy * sn0) * a[i] * t2 / 6.0)
                    )
                converged = _part_newton(th, th0, a, e, quad, Qx, Qy, P, tol, newton_max, f, d, G, J, piv, False)
                if b == 0 and converged:
                    first_J[j] = J
                    first_piv[j] = piv
                    first_ok[j] = True
            if not converged:
                ok[b] = False
            if b == 0:
                first[j, 0] = th0
                for i in range(n):
                    first[j, i + 1] = th[i]
            for i in range(n):
                sn, cs = np.sin(th[i]), np.cos(th[i])
                f[i] = e[i] * (Qx * sn - Qy * cs)
                d[i] = e[i] * cs
                G[i] = e[i] * sn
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
    state,
    qx,
    qy,
    s0,
    s1,
    piece_start,
    piece_end,
    piece_EI,
    reach,
    parts_max,
    tau,
    S,
    P,
    tol,
    newton_max,
    near_first=False,
):
    """The free piece [s0, s1] (B,) of a finger through its stiffness pieces (piece_start,
    piece_end, piece_EI (K,)), without a natural moment: ``state`` (5, B) is updated in place. A
    piece is cut into the same number of parts in every column (the largest turning over ``reach``:
    the finite-difference columns of a Jacobian must share the discretisation). False (and state
    NaN) where the state is not finite or a piece would turn by more than reach times parts_max (a
    wild Newton iterate: the whole batch), or a part's iteration did not converge (that column).
    near_first: as ``integrate_parts``."""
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
        ok &= integrate_parts(
            state, qx, qy, EI, part, m, tau, S, P, True, dummy, dummy, tol, newton_max, nodes, near_first
        )
    for b in range(B):
        if not ok[b]:
            state[:, b] = np.nan
    return ok


@njit(cache=True, nogil=True, error_model="numpy")
def free_tangent(
    state,
    dstate,
    qx,
    qy,
    dq,
    s0,
    ds0,
    s1,
    ds1,
    piece_start,
    piece_end,
    piece_EI,
    reach,
    parts_max,
    tau,
    S,
    P,
    tol,
    newton_max,
):
    """``integrate_free`` of one column without a natural moment (state (5,): x, y, theta, M,
    energy, updated in place; force (qx, qy)) with its tangents: ``dstate`` (4, D) holds the
    derivatives of x, y, theta, M at s0 along D directions, in which the force moves by dq (2, D)
    and the ends by ds0, ds1 (D,); on return, those at s1 (the energy's are not carried). Each
    part's theta at the nodes solves G(theta) = 0 (``integrate_parts``); its tangent solves the
    linearisation at the converged theta, dG/dtheta dtheta = -dG/d(inputs) d(inputs), with the
    same collocation matrix, so that the derivatives are those of the discretised integration to
    round-off (no difference quotient's truncation error). The parts are cut as the column's own
    integration cuts them. False (state NaN) where the integration fails."""
    n = tau.shape[0]
    D = dstate.shape[1]
    th = np.empty(n)
    f = np.empty(n)
    d = np.empty(n)
    G = np.empty(n)
    a = np.empty(n)
    J = np.empty((n, n))
    piv = np.empty(n, dtype=np.int64)
    rhs = np.empty(n)
    dth = np.empty(n)
    e = np.ones(n)  # (no stretch)
    for p in range(piece_start.shape[0]):
        v = max(piece_start[p], s0)
        lo = min(v, s1)
        w = max(piece_end[p], s0)
        hi = min(w, s1)
        seg = hi - lo
        if not abs(seg) > 0.0:
            continue
        EI = piece_EI[p]
        finite = True
        for r in range(5):
            finite = finite and np.isfinite(state[r])
        q = np.hypot(qx, qy)
        turn = abs(seg) * (np.sqrt(q / EI) + (abs(state[3]) + q * abs(seg)) / EI)
        if not finite or not turn <= reach * parts_max:
            state[:] = np.nan
            return False
        m = max(1, int(np.ceil(turn / reach)))
        part = seg / m
        lin, quad = part / EI, part * part / EI
        dpart = np.empty(D)  # d(part) along each direction: the clipped ends' derivatives
        for c in range(D):
            dv = ds0[c] if s0 > piece_start[p] else 0.0
            dlo = ds1[c] if s1 < v else dv
            dw = ds0[c] if s0 > piece_end[p] else 0.0
            dhi = ds1[c] if s1 < w else dw
            dpart[c] = (dhi - dlo) / m
        for _ in range(m):
            th0, M0 = state[2], state[3]
            sn0, cs0 = np.sin(th0), np.cos(th0)
            for i in range(n):
                a[i] = lin * M0 * tau[i]
                t2 = tau[i] * tau[i]
                th[i] = th0 + a[i] + quad * ((qx * sn0 - qy * cs0) * 0.5 * t2 + (qx * cs0 + qy * sn0) * a[i] * t2 / 6.0)
            if not _part_newton(th, th0, a, e, quad, qx, qy, P, tol, newton_max, f, d, G, J, piv, False):
                state[:] = np.nan
                return False
            sn, cs = np.sin(th), np.cos(th)
            for i in range(n):
                f[i] = qx * sn[i] - qy * cs[i]
                d[i] = qx * cs[i] + qy * sn[i]
            for i in range(n):  # the collocation matrix at the converged theta
                for k in range(n):
                    J[i, k] = -quad * P[i, k] * d[k]
                J[i, i] += 1.0
            if not _lu_factor(J, piv):
                state[:] = np.nan
                return False
            Pf = np.zeros(n)
            for i in range(n):
                for k in range(n):
                    Pf[i] += P[i, k] * f[k]
            last = n - 1
            Sc, Ss, Sf = 0.0, 0.0, 0.0
            for k in range(n):
                Sc += S[last, k] * cs[k]
                Ss += S[last, k] * sn[k]
                Sf += S[last, k] * f[k]
            for c in range(D):
                dth0, dM0, dqx, dqy, dl = dstate[2, c], dstate[3, c], dq[0, c], dq[1, c], dpart[c]
                for i in range(n):
                    acc = 0.0
                    for k in range(n):
                        acc += P[i, k] * (sn[k] * dqx - cs[k] * dqy)
                    rhs[i] = dth0 + (dl * M0 + part * dM0) * tau[i] / EI + 2.0 * part * dl / EI * Pf[i] + quad * acc
                _lu_solve(J, piv, rhs)
                for i in range(n):
                    dth[i] = rhs[i]
                dx, dy, dM = 0.0, 0.0, 0.0
                for k in range(n):
                    dx -= S[last, k] * sn[k] * dth[k]
                    dy += S[last, k] * cs[k] * dth[k]
                    dM += S[last, k] * (d[k] * dth[k] + sn[k] * dqx - cs[k] * dqy)
                dstate[0, c] += dl * Sc + part * dx
                dstate[1, c] += dl * Ss + part * dy
                dstate[2, c] = dth[last]
                dstate[3, c] = dM0 + dl * Sf + part * dM
            ei = 0.0
            Mk = np.empty(n)
            for i in range(n):
                acc = 0.0
                for k in range(n):
                    acc += S[i, k] * f[k]
                Mk[i] = M0 + part * acc
            for k in range(n):
                ei += S[last, k] * Mk[k] * Mk[k]
            state[0] += part * Sc
            state[1] += part * Ss
            state[2] = th[last]
            state[3] = Mk[last]
            state[4] += 0.5 * part / EI * ei
    return True


@njit(cache=True, nogil=True, error_model="numpy")
def sample_free(
    state,
    qx,
    qy,
    s0,
    s1,
    piece_start,
    piece_end,
    piece_EI,
    reach,
    parts_max,
    tau,
    S,
    P,
    V_inv,
    tol,
    newton_max,
    density,
):
    """``integrate_free`` of one column (state (5,) updated in place; qx, qy its force) that also
    samples the solved rod: each stiffness piece that the free piece [s0, s1] crosses at
    max(2, ceil(its length x density)) + 1 equal steps, both ends included. Returns the samples' arc
    lengths (N,), states (5, N) and the count per crossed piece (as the numpy path,
    ``exact_grip._FingerModel.free``, records them piece by piece); NaN states where the
    integration fails (the whole rest of the rod)."""
    n = tau.shape[0]
    K = piece_start.shape[0]
    counts = np.zeros(K, dtype=np.int64)
    los, segs = np.empty(K), np.empty(K)
    total = 0
    for p in range(K):
        lo = min(max(piece_start[p], s0), s1)
        seg = min(max(piece_end[p], s0), s1) - lo
        los[p], segs[p] = lo, seg
        if abs(seg) > 0.0:
            counts[p] = max(2, int(np.ceil(abs(seg) * density))) + 1
            total += counts[p]
    s_out = np.empty(total)
    X_out = np.empty((5, total))
    col = np.empty((5, 1))
    for r in range(5):
        col[r, 0] = state[r]
    qx1, qy1 = np.full(1, qx), np.full(1, qy)
    at, failed = 0, False
    for p in range(K):
        c = counts[p]
        if c == 0:
            continue
        seg = segs[p]
        for i in range(c):
            s_out[at + i] = los[p] + i * seg / (c - 1)
        EI = piece_EI[p]
        finite = True
        for r in range(5):
            finite = finite and np.isfinite(col[r, 0])
        q = np.hypot(qx, qy)
        turn = abs(seg) * (np.sqrt(q / EI) + (abs(col[3, 0]) + q * abs(seg)) / EI)
        if failed or not finite or not turn <= reach * parts_max:
            failed = True
        else:
            m = max(1, int(np.ceil(turn / reach)))
            nodes = np.empty((m, 5, 1, n))
            part = np.full(1, seg / m)
            dummy = np.empty((1, 1, 1))
            ok = integrate_parts(col, qx1, qy1, EI, part, m, tau, S, P, True, dummy, dummy, tol, newton_max, nodes)
            if ok[0]:
                states = sample_parts(nodes, V_inv, c - 1)
                for i in range(c):
                    for r in range(5):
                        X_out[r, at + i] = states[i, r, 0]
            else:
                failed = True
        if failed:
            X_out[:, at : at + c] = np.nan
            col[:, 0] = np.nan
        at += c
    for r in range(5):
        state[r] = col[r, 0]
    return s_out, X_out, counts


@njit(cache=True, nogil=True, error_model="numpy")
def ellipse_distance(u, v, a, b, iterations):
    """Signed distance (M,) from points (u, v) (M,) in the ellipse frame to x^2/a^2 + y^2/b^2 = 1,
    positive outside: Eberly's root of a monotone function, point by point as
    ``contact.ellipse_signed_distance`` bisects it, by Newton's method kept inside the bracket."""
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
        sbar = 0.5 * (lo + hi)
        for _ in range(iterations):  # Newton inside the shrinking bracket, bisection where it leaves it
            ratio0 = n0 / (sbar + r0)
            ratio1 = z1 / (sbar + 1.0)
            f = ratio0 * ratio0 + ratio1 * ratio1 - 1.0
            if f > 0.0:
                lo = sbar
            else:
                hi = sbar
            df = -2.0 * (ratio0 * ratio0 / (sbar + r0) + ratio1 * ratio1 / (sbar + 1.0))
            step = sbar - f / df
            if not lo < step < hi:
                step = 0.5 * (lo + hi)
            if abs(step - sbar) <= 4e-16 * (1.0 + abs(sbar)) or hi - lo <= 4e-16 * (1.0 + abs(sbar)):
                sbar = step
                break
            sbar = step
        x0 = r0 * p / (sbar + r0)
        x1 = q / (sbar + 1.0)
        focal = A * A - Bb * Bb
        if q == 0.0 and p * A < focal:  # on the major axis inside: the closest point may be off it
            x0 = A * A * p / focal
            x1 = Bb * np.sqrt(max(1.0 - (x0 / A) ** 2, 0.0))
        dist = np.hypot(x0 - p, x1 - q)
        out[i] = -dist if g < 0.0 else dist
    return out


POINT, ARC, CORNER = 0, 1, 2
"""Contact kinds of ``finger_chain``'s items."""


@njit(cache=True, nogil=True, error_model="numpy")
def _wrap(a):
    return np.arctan2(np.sin(a), np.cos(a))


@njit(cache=True, nogil=True, error_model="numpy")
def _curve(polygon, feature, sigma, px, py, prot, c0, a, b, phi0, verts, side_lengths, h):
    """The object's offset curve at sigma for one column (pose px, py, prot): point (cx, cy), its
    counter-clockwise tangent angle, curvature, d curvature / d sigma, speed and outward normal, as
    ``exact_grip._Outline.curve``."""
    if not polygon:
        phi = phi0 + prot
        cp, sp = np.cos(phi), np.sin(phi)
        cs, sn = np.cos(sigma), np.sin(sigma)
        ex, ey = a * cs, b * sn
        g2 = a * a * sn * sn + b * b * cs * cs
        g = np.sqrt(g2)
        nx, ny = b * cs / g, a * sn / g
        k = a * b / (g2 * g)
        dg = (a * a - b * b) * sn * cs / g
        dk = -3.0 * a * b * dg / (g2 * g2)
        qx, qy = ex + h * nx, ey + h * ny
        cx = c0[0] + px + cp * qx - sp * qy
        cy = c0[1] + py + sp * qx + cp * qy
        wx, wy = cp * nx - sp * ny, sp * nx + cp * ny
        one = 1.0 + h * k
        return cx, cy, np.arctan2(wx, -wy), k / one, dk / (one * one), g * one, wx, wy
    K = verts.shape[0]
    j = feature
    c, s = np.cos(prot), np.sin(prot)
    x0 = c0[0] + px + c * verts[j, 0] - s * verts[j, 1]
    y0 = c0[1] + py + s * verts[j, 0] + c * verts[j, 1]
    jn = (j + 1) % K
    x1 = c0[0] + px + c * verts[jn, 0] - s * verts[jn, 1]
    y1 = c0[1] + py + s * verts[jn, 0] + c * verts[jn, 1]
    ux, uy = (x1 - x0) / side_lengths[j], (y1 - y0) / side_lengths[j]
    nx, ny = uy, -ux
    return x0 + sigma * ux + h * nx, y0 + sigma * uy + h * ny, np.arctan2(uy, ux), 0.0, 0.0, 1.0, nx, ny


@njit(cache=True, nogil=True, error_model="numpy")
def _arc_length(polygon, circle, s0, s1, a, b, h, gl_x, gl_w, verts, side_lengths):
    """Length of the offset curve from sigma s0 to s1 (signed) and the integral of k^2 over it, as
    ``exact_grip._Outline.length``."""
    if polygon:
        return s1 - s0, 0.0
    if circle:
        return (a + h) * (s1 - s0), (s1 - s0) / (a + h)
    mid, half = 0.5 * (s0 + s1), 0.5 * (s1 - s0)
    length, k2 = 0.0, 0.0
    for i in range(gl_x.shape[0]):
        _, _, _, k, _, speed, _, _ = _curve(
            False, 0, mid + half * gl_x[i], 0.0, 0.0, 0.0, np.zeros(2), a, b, 0.0, verts, side_lengths, h
        )
        length += gl_w[i] * speed
        k2 += gl_w[i] * k * k * speed
    return half * length, half * k2


@njit(cache=True, nogil=True, error_model="numpy")
def finger_chain(
    u,
    pose,
    kinds,
    features,
    finger,
    pieces,
    outline,
    verts,
    side_lengths,
    gl_x,
    gl_w,
    tau,
    S,
    P,
    settings,
    res,
    force,
    moment,
    near_first=False,
):
    """One finger's chain for the columns of u (n_k, B) at object poses (3, B), frictionless and
    without a natural moment: its residuals into res (rows, B), the force (2, B) and moment (B,) of
    the finger on the object into force and moment. The finger is packed as ``finger`` (base x, y,
    clamped, base angle, drive x, y, angle, side, h, length) and ``pieces`` (K, 3: start, end, EI),
    the outline as ``outline`` (polygon, circle, centre x, y, a, b, phi0; a polygon's ``verts``
    about its centre and ``side_lengths``), the spectral settings as ``settings`` (reach, parts
    max, tol, Newton max); near_first: the columns are finite-difference neighbours of column 0, as
    in ``integrate_parts``. The arithmetic of ``exact_grip._System.chain_numpy``, which stays the
    reference (tests) and the path of recording, friction and natural moments."""
    base, clamped, base_angle, drive = finger[0:2], finger[2] != 0.0, finger[3], finger[4:7]
    side, h, length = finger[7], finger[8], finger[9]
    piece_start, piece_end, piece_EI = pieces[:, 0].copy(), pieces[:, 1].copy(), pieces[:, 2].copy()
    polygon, circle, c0 = outline[0] != 0.0, outline[1] != 0.0, outline[2:4]
    a, b, phi0 = outline[4], outline[5], outline[6]
    reach, parts_max, tol, newton_max = settings[0], int(settings[1]), settings[2], int(settings[3])
    B = u.shape[1]
    X = np.zeros((5, B))
    Qx, Qy = u[1].copy(), u[2].copy()
    s = np.zeros(B)
    for c in range(B):
        X[0, c], X[1, c] = base[0], base[1]
        if clamped:
            X[2, c], X[3, c] = base_angle, u[0, c]
        else:
            X[2, c] = u[0, c]
        force[0, c], force[1, c], moment[c] = 0.0, 0.0, 0.0
    idx, row = 3, 0
    s1 = np.empty(B)
    for i in range(kinds.shape[0]):
        kind, feature = kinds[i], features[i]
        for c in range(B):
            s1[c] = u[idx, c]
        integrate_free(
            X, Qx, Qy, s, s1, piece_start, piece_end, piece_EI, reach, parts_max, tau, S, P, tol, newton_max, near_first
        )
        EI = piece_EI[-1]
        for p in range(piece_start.shape[0]):
            if piece_start[p] <= s1[0] + 1e-12 <= piece_end[p]:
                EI = piece_EI[p]
                break
        for c in range(B):
            s[c] = s1[c]
            px, py, prot = pose[0, c], pose[1, c], pose[2, c]
            cx0, cy0 = c0[0] + px, c0[1] + py
            rx, ry, th, M = X[0, c], X[1, c], X[2, c], X[3, c]
            nlx, nly = -np.sin(th), np.cos(th)
            before = M + (rx - cx0) * Qy[c] - (ry - cy0) * Qx[c]
            qbx, qby = Qx[c], Qy[c]
            if kind == CORNER:
                cr, sr = np.cos(prot), np.sin(prot)
                vx = c0[0] + px + cr * verts[feature, 0] - sr * verts[feature, 1]
                vy = c0[1] + py + sr * verts[feature, 0] + cr * verts[feature, 1]
                res[row, c] = rx - side * h * nlx - vx
                res[row + 1, c] = ry - side * h * nly - vy
                F = u[idx + 1, c]
                Qx[c] -= F * side * nlx
                Qy[c] -= F * side * nly
            else:
                cx, cy, tc, kc, dkc, speed, wx, wy = _curve(
                    polygon, feature, u[idx + 1, c], px, py, prot, c0, a, b, phi0, verts, side_lengths, h
                )
                tau_rod = tc + (np.pi if side > 0 else 0.0)
                res[row, c] = rx - cx
                res[row + 1, c] = ry - cy
                res[row + 2, c] = _wrap(th - tau_rod)
                if kind == POINT:
                    F = u[idx + 2, c]
                    Qx[c] -= F * wx
                    Qy[c] -= F * wy
                else:
                    res[row + 3, c] = M + EI * side * kc
                    T_a = Qx[c] * np.cos(th) + Qy[c] * np.sin(th)
                    ccw, k2 = _arc_length(
                        polygon, circle, u[idx + 1, c], u[idx + 2, c], a, b, h, gl_x, gl_w, verts, side_lengths
                    )
                    cbx, cby, tb, kb, dkb, speed_b, wbx, wby = _curve(
                        polygon, feature, u[idx + 2, c], px, py, prot, c0, a, b, phi0, verts, side_lengths, h
                    )
                    th_b = th + _wrap(tb - tc)
                    T_b = T_a - 0.5 * EI * (kb * kb - kc * kc)
                    V_b = -EI * dkb / speed_b
                    F_b = u[idx + 3, c]
                    cb, sb = np.cos(th_b), np.sin(th_b)
                    Qx[c] = T_b * cb - V_b * sb - F_b * wbx
                    Qy[c] = T_b * sb + V_b * cb - F_b * wby
                    X[0, c], X[1, c], X[2, c], X[3, c] = cbx, cby, th_b, -EI * side * kb
                    X[4, c] += 0.5 * EI * abs(k2)
                    s[c] = s[c] - side * ccw
            rx2, ry2, M2 = X[0, c], X[1, c], X[3, c]
            force[0, c] += Qx[c] - qbx
            force[1, c] += Qy[c] - qby
            moment[c] += M2 + (rx2 - cx0) * Qy[c] - (ry2 - cy0) * Qx[c] - before
        row += 2 if kind == CORNER else (3 if kind == POINT else 4)
        idx += 2 if kind == CORNER else (3 if kind == POINT else 4)
    for c in range(B):
        s1[c] = length
    integrate_free(
        X, Qx, Qy, s, s1, piece_start, piece_end, piece_EI, reach, parts_max, tau, S, P, tol, newton_max, near_first
    )
    for c in range(B):
        res[row, c] = X[0, c] - drive[0]
        res[row + 1, c] = X[1, c] - drive[1]
        res[row + 2, c] = _wrap(X[2, c] - drive[2])


@njit(cache=True, nogil=True, error_model="numpy")
def sample_parts(nodes, V_inv, record):
    """The states (record + 1, 5, B) at record + 1 equal steps over the m parts of ``nodes`` (m, 5,
    B, n: values at the Chebyshev-Lobatto nodes of each part; V_inv their values-to-coefficients
    matrix), as the Chebyshev interpolant of each part."""
    m, rows, B, n = nodes.shape
    coef = np.zeros((m, rows, B, n))
    for p in range(m):
        for q in range(rows):
            for b in range(B):
                for k in range(n):
                    acc = 0.0
                    for j in range(n):
                        acc += V_inv[k, j] * nodes[p, q, b, j]
                    coef[p, q, b, k] = acc
    out = np.empty((record + 1, rows, B))
    for i in range(record + 1):
        r = m * i / record
        which = min(int(r), m - 1)
        x = 2.0 * (r - which) - 1.0
        for q in range(rows):
            for b in range(B):
                b1, b2 = 0.0, 0.0
                for k in range(n - 1, 0, -1):
                    b1, b2 = 2.0 * x * b1 - b2 + coef[which, q, b, k], b1
                out[i, q, b] = x * b1 - b2 + coef[which, q, b, 0]
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def chebyshev_series(coef, t, out):
    """out[:, i] <- the Chebyshev series coef (r, n) at t[i] (clipped to [-1, 1]), by Clenshaw's
    recurrence (a bend line's piece evaluated at arc lengths: ``BendLine.at``)."""
    r, n = coef.shape
    for i in range(t.size):
        x = min(1.0, max(-1.0, t[i]))
        for q in range(r):
            b1, b2 = 0.0, 0.0
            for k in range(n - 1, 0, -1):
                b1, b2 = 2.0 * x * b1 - b2 + coef[q, k], b1
            out[q, i] = x * b1 - b2 + coef[q, 0]


@njit(cache=True, nogil=True, error_model="numpy")
def system_residual_jacobian(
    u,
    pose0,
    free_pose,
    spring,
    anchor,
    kinds0,
    features0,
    finger0,
    pieces0,
    kinds1,
    features1,
    finger1,
    pieces1,
    outline,
    verts,
    side_lengths,
    gl_x,
    gl_w,
    tau,
    S,
    P,
    settings,
    fd_step,
    size0,
    size1,
    jacobian,
    R,
    J,
):
    """Both fingers' chains and the object's balance as one system, compiled: the residual R (n,)
    at u (n,) and (jacobian) its forward-difference Jacobian J (n, n), one batch per finger (its
    own unknowns and the free pose's), as ``exact_grip._System.residual`` and ``jacobian``. Fingers
    as ``finger_chain``; free_pose: the pose coordinates (0 x, 1 y, 2 angle) that are unknowns, after
    both fingers' (size0 + size1) in u; the spring (stiffness, anchor) pulls them back."""
    npose = free_pose.shape[0]
    pose_at = size0 + size1
    base_pose = pose0.copy()
    for j in range(npose):
        base_pose[free_pose[j]] += u[pose_at + j]
    balance = np.zeros(3)
    dbal = np.zeros((3, u.shape[0]))
    for k in range(2):
        start, size = (0, size0) if k == 0 else (size0, size1)
        kinds, features, finger, pieces = (
            (kinds0, features0, finger0, pieces0) if k == 0 else (kinds1, features1, finger1, pieces1)
        )
        ncols = (size + npose) if jacobian else 0
        cols = np.empty(ncols, dtype=np.int64)
        for c in range(size if jacobian else 0):
            cols[c] = start + c
        for j in range(npose if jacobian else 0):
            cols[size + j] = pose_at + j
        B = ncols + 1
        U = np.empty((size, B))
        pose = np.empty((3, B))
        steps = np.empty(ncols)
        for b in range(B):
            for r in range(size):
                U[r, b] = u[start + r]
            for d in range(3):
                pose[d, b] = base_pose[d]
        for c in range(ncols):
            steps[c] = fd_step * (1.0 + abs(u[cols[c]]))
            if c < size:
                U[c, c + 1] += steps[c]
            else:
                pose[free_pose[c - size], c + 1] += steps[c]
        res = np.empty((size, B))
        force = np.empty((2, B))
        moment = np.empty(B)
        finger_chain(
            U,
            pose,
            kinds,
            features,
            finger,
            pieces,
            outline,
            verts,
            side_lengths,
            gl_x,
            gl_w,
            tau,
            S,
            P,
            settings,
            res,
            force,
            moment,
            jacobian,
        )
        for r in range(size):
            R[start + r] = res[r, 0]
        balance[0] += force[0, 0]
        balance[1] += force[1, 0]
        balance[2] += moment[0]
        for c in range(ncols):
            for r in range(size):
                J[start + r, cols[c]] = (res[r, c + 1] - res[r, 0]) / steps[c]
            dbal[0, cols[c]] += (force[0, c + 1] - force[0, 0]) / steps[c]
            dbal[1, cols[c]] += (force[1, c + 1] - force[1, 0]) / steps[c]
            dbal[2, cols[c]] += (moment[c + 1] - moment[0]) / steps[c]
    for j in range(npose):
        d = free_pose[j]
        R[pose_at + j] = balance[d] - spring * (u[pose_at + j] - anchor[j])
        if jacobian:
            for c in range(u.shape[0]):
                J[pose_at + j, c] = dbal[d, c]
            J[pose_at + j, pose_at + j] -= spring
