"""Tiers 1-2 without a closed form: Model 1 and 2 with y0 != 0, phi0 != 0 and elements A-D, checked by
equilibrium, energy, limits, exact images and convergence."""

import numpy as np
import pytest
import tolerances as tol
from scipy.integrate import solve_bvp

from leafgrip.analytic import (
    Finger,
    GripperConfig,
    LowerFinger,
    Reinforcement,
    Support,
    bend_lines,
    solve_finger,
    upper_supports,
)

PHI0 = np.radians(23.0)
ELEMENTS = {  # thesis elements A-D (positions of the reinforced segments are free parameters)
    "A": (),
    "B": (Reinforcement(0.3, 0.6, 8.0),),
    "C": (Reinforcement(0.15, 0.35, 5.0), Reinforcement(0.55, 0.8, 20.0)),
    "D": (Reinforcement(0.1, 0.3, 50.0), Reinforcement(0.4, 0.6, 50.0), Reinforcement(0.7, 0.9, 50.0)),
}
CONFIGS = [
    (model, y0, phi0, element)
    for model, phi0 in (("clamped-pinned", None), ("clamped-clamped", PHI0))
    for y0 in (0.0, 0.1)
    for element in ELEMENTS
]


def config(model, y0, phi0, element, stroke=0.15, **kw):
    return GripperConfig(model, y0, stroke, Finger(1.0, 1.0, ELEMENTS[element]), phi0=phi0, **kw)


def ids(c):
    return f"{c[0]}-y0={c[1]}-{c[3]}"


@pytest.mark.parametrize("case", CONFIGS, ids=ids)
def test_supports_and_equilibrium_of_every_subpiece(case):
    cfg = config(*case)
    upper, _ = bend_lines(cfg)
    P = np.linalg.norm(upper.drive_force)
    # Supports: base position (and angle for Model 2), drive position and angle, pinned end moment-free.
    start, end = upper.at(0.0), upper.at(1.0)
    assert abs(start.x) < tol.SUPPORT and abs(start.y - cfg.y0) < tol.SUPPORT
    assert abs(end.x - cfg.span) < tol.SUPPORT and abs(end.y) < tol.SUPPORT and abs(end.theta) < tol.SUPPORT
    if cfg.model == "clamped-clamped":
        assert abs(start.theta - PHI0) < tol.SUPPORT
    else:
        assert abs(start.M) < tol.EQUILIBRIUM * P
    # Free body [0, s] for every sample s: the internal moment at s balances the base reactions.
    # M(s) - M(0) + (r(s) - r(0)) x Q = 0 with M from the curvature and r from the integrated shape.
    Q = upper.drive_force
    lever = (upper.x - upper.x[0]) * Q[1] - (upper.y - upper.y[0]) * Q[0]
    assert np.max(np.abs(upper.M - upper.M[0] + lever)) < tol.EQUILIBRIUM * P
    # The whole finger: base and drive reactions and moments sum to zero.
    moment_about_base = upper.base_moment + upper.drive_moment + ((end.x - start.x) * Q[1] - (end.y - start.y) * Q[0])
    assert abs(moment_about_base) < tol.EQUILIBRIUM * P
    assert np.allclose(upper.base_force + upper.drive_force, 0.0, atol=0)


@pytest.mark.parametrize("case", CONFIGS, ids=ids)
def test_energy_derivative_is_the_drive_force(case):
    """Moving the drive by -h along x does work -Fx h: dU/dd = -Fx (energy vs work)."""
    h = 1e-4
    d = 0.15
    u_plus = bend_lines(config(*case, stroke=d + h))[0].strain_energy
    u_minus = bend_lines(config(*case, stroke=d - h))[0].strain_energy
    fx = bend_lines(config(*case, stroke=d))[0].drive_force[0]
    assert (u_plus - u_minus) / (2 * h) == pytest.approx(-fx, rel=tol.ENERGY_REL)


def test_energy_derivative_wrt_base_height_is_the_base_force():
    """Raising the clamped base by h does work Fy_base h: dU/dy0 = Fy of the base on the finger."""
    h = 1e-4
    cfg = dict(model="clamped-clamped", phi0=PHI0, element="D")
    u_plus = bend_lines(config(y0=0.1 + h, **cfg))[0].strain_energy
    u_minus = bend_lines(config(y0=0.1 - h, **cfg))[0].strain_energy
    fy = bend_lines(config(y0=0.1, **cfg))[0].base_force[1]
    assert (u_plus - u_minus) / (2 * h) == pytest.approx(fy, rel=tol.ENERGY_REL)


def test_stiff_segment_stays_straight():
    seg = Reinforcement(0.35, 0.65, tol.STIFF_FACTOR)
    finger = Finger(1.0, 1.0, (seg,))
    cfg = GripperConfig("clamped-clamped", 0.1, 0.2, finger, phi0=PHI0)
    upper, _ = bend_lines(cfg)
    inside = (upper.s >= seg.start) & (upper.s <= seg.end)
    pts = upper.points[inside]
    chord = pts[-1] - pts[0]
    n = np.array([-chord[1], chord[0]]) / np.linalg.norm(chord)
    sagitta = np.max(np.abs((pts - pts[0]) @ n))
    bound = np.max(np.abs(upper.M[inside])) * (seg.end - seg.start) ** 2 / (8 * seg.factor * finger.EI)
    assert sagitta <= tol.STRAIGHT_MARGIN * bound
    assert bound < 1e-6  # the check above is meaningful: the plain strip bends by ~1e-1 here
    assert np.ptp(upper.theta[inside]) < 1e-5
    # The flexible parts still bend: the segment is a rigid link, not a frozen finger.
    assert upper.max_deflection > 0.1


def test_stiff_limit_converges_like_one_over_factor():
    """Solutions for factors 1e4, 1e5, 1e6 approach the rigid-link limit with differences ~ 1/z."""

    def y_mid(z):
        f = Finger(1.0, 1.0, (Reinforcement(0.35, 0.65, z),))
        return bend_lines(GripperConfig("clamped-clamped", 0.1, 0.2, f, phi0=PHI0))[0].at(0.5).y

    y4, y5, y6 = (y_mid(z) for z in (1e4, 1e5, 1e6))
    assert abs(y4 - y5) / abs(y5 - y6) == pytest.approx(10.0, rel=0.05)


@pytest.mark.parametrize("model, phi0", [("clamped-pinned", None), ("clamped-clamped", PHI0)])
@pytest.mark.parametrize("element", ["A", "D"])
def test_arrangements_are_exact_images(model, phi0, element):
    """The lower finger solved directly from its own supports equals the mirrored / rotated upper."""
    y0, d = 0.1, 0.15
    finger = Finger(1.0, 1.0, ELEMENTS[element])
    sym = GripperConfig(model, y0, d, finger, phi0=phi0)
    upper, lower = bend_lines(sym)
    base_angle = None if phi0 is None else -phi0
    direct = solve_finger(finger, Support(0.0, -y0, base_angle), Support(1 - d, 0.0, 0.0), branch=-1)
    assert np.max(np.hypot(direct.x - lower.x, direct.y - lower.y)) < tol.IMAGE
    assert np.allclose(direct.drive_force, lower.drive_force, rtol=0, atol=tol.IMAGE * 50)
    assert np.allclose(lower.y, -upper.y) and np.allclose(lower.x, upper.x)

    _, lower_t = bend_lines(GripperConfig(model, y0, d, finger, phi0=phi0, arrangement="transposed"))
    base_angle = None if phi0 is None else phi0 + np.pi
    direct_t = solve_finger(finger, Support(1 - d, -y0, base_angle), Support(0.0, 0.0, np.pi), branch=1)
    assert np.max(np.hypot(direct_t.x - lower_t.x, direct_t.y - lower_t.y)) < tol.IMAGE
    assert np.allclose(direct_t.drive_force, lower_t.drive_force, rtol=0, atol=tol.IMAGE * 50)
    assert np.allclose(direct_t.M, lower_t.M, rtol=0, atol=tol.IMAGE * 50)
    # Half turn about the span centre: r -> (L - d, 0) - r.
    assert np.allclose(lower_t.x, (1 - d) - upper.x, atol=1e-14) and np.allclose(lower_t.y, -upper.y, atol=1e-14)


def test_custom_arrangement_solves_each_finger_on_its_own():
    plain = Finger(1.0, 1.0)
    stiff = Finger(1.0, 1.0, ELEMENTS["D"])
    cfg = GripperConfig(
        "clamped-pinned",
        0.1,
        0.15,
        plain,
        arrangement="custom",
        lower=LowerFinger(stiff, "clamped-clamped", 0.05, PHI0, base_side="right"),
    )
    upper, lower = bend_lines(cfg)
    alone = bend_lines(GripperConfig("clamped-clamped", 0.05, 0.15, stiff, phi0=PHI0, arrangement="transposed"))[1]
    assert np.max(np.hypot(alone.x - lower.x, alone.y - lower.y)) < tol.IMAGE
    assert upper.base.angle is None and np.max(lower.y) <= 1e-12  # lower finger stays below the axis


@pytest.mark.parametrize(
    "model, phi0, element",
    [("clamped-pinned", None, "B"), ("clamped-clamped", PHI0, "C"), ("clamped-clamped", PHI0, "D")],
)
def test_error_control_and_tolerance_halving(model, phi0, element):
    """Halving the tolerance ten times: the error against a tol = 1e-13 reference stays below
    ERROR_CONTROL * tol at every level, and falls by more than three decades overall."""
    cfg = config(model, 0.1, phi0, element, stroke=0.2)
    ref, _ = bend_lines(cfg, tol=1e-13)
    s = np.linspace(0, 1, 2001)
    r = ref.at(s)
    errors = []
    for t in 1e-4 / 2.0 ** np.arange(0, 21, 2):
        st = bend_lines(cfg, tol=t)[0].at(s)
        err = np.max(np.hypot(st.x - r.x, st.y - r.y))
        assert err <= tol.ERROR_CONTROL * t
        errors.append(err)
    assert errors[-1] < 1e-3 * errors[0]


def test_spectral_convergence_with_nodes():
    """On fixed grids the error falls geometrically with the node count (exponential order)."""
    from leafgrip.analytic.rod import _solve_nondimensional

    finger = Finger(1.0, 1.0, ELEMENTS["C"])
    base, drive = upper_supports("clamped-clamped", 0.1, PHI0, 0.8)
    pieces = finger.pieces()
    errs = []
    ref = solve_finger(finger, base, drive, tol=1e-13)
    for per_piece in (6, 9, 12, 16):
        counts = tuple(per_piece for _ in pieces)
        sys, u, _, _ = _solve_nondimensional(
            pieces, base.angle, drive.angle, drive.x, drive.y - base.y, 1, 1.0, counts=counts
        )
        errs.append(abs(u[-2] - ref.drive_force[0]) / abs(ref.drive_force[0]))
    rates = np.log(np.array(errs[:-1]) / np.array(errs[1:])) / np.diff([6, 9, 12, 16])
    assert np.all(rates > 0.5)  # each added node gains > 0.5 e-fold: exponential, not algebraic


def _solve_bvp_reference(finger, base, drive):
    """scipy's solve_bvp on the first-order system (theta, M, x, y) with unknowns Qx, Qy."""
    L = finger.length
    guess = solve_finger(finger, base, drive, tol=1e-4)

    def rhs(s, Y, p):
        th, M, x, y = Y
        return np.vstack([M / finger.stiffness_at(s), p[0] * np.sin(th) - p[1] * np.cos(th), np.cos(th), np.sin(th)])

    def bc(ya, yb, p):
        first = ya[0] - base.angle if base.angle is not None else ya[1]
        return np.array([first, ya[2] - base.x, ya[3] - base.y, yb[0] - drive.angle, yb[2] - drive.x, yb[3] - drive.y])

    edges = sorted({0.0, L} | {r.start * L for r in finger.reinforcements} | {r.end * L for r in finger.reinforcements})
    s = np.unique(np.concatenate([np.linspace(a, b, 40) for a, b in zip(edges, edges[1:])]))
    g = guess.at(s)
    Y0 = np.vstack([g.theta, g.M, g.x, g.y])
    sol = solve_bvp(rhs, bc, s, Y0, p=guess.drive_force, tol=1e-10, max_nodes=200000)
    assert sol.success, sol.message
    return sol


@pytest.mark.parametrize("model, phi0, element", [("clamped-pinned", None, "A"), ("clamped-clamped", PHI0, "A")])
def test_against_scipy_solve_bvp(model, phi0, element):
    """An independent solver (collocation with residual control, not spectral). solve_bvp cannot meet
    tol 1e-10 across a stiffness jump, so the reinforced elements are covered by the error-control test."""
    finger = Finger(1.0, 1.0, ELEMENTS[element])
    base, drive = upper_supports(model, 0.1, phi0, 0.85)
    ref = _solve_bvp_reference(finger, base, drive)
    bend = solve_finger(finger, base, drive)
    s = np.linspace(0, 1, 501)
    Y = ref.sol(s)
    st = bend.at(s)
    assert np.max(np.hypot(st.x - Y[2], st.y - Y[3])) < tol.SOLVE_BVP
    assert np.allclose(bend.drive_force, ref.p, rtol=0, atol=tol.SOLVE_BVP * np.linalg.norm(ref.p))
