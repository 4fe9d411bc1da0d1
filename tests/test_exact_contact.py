"""The general exact grip (``analytic.exact_grip``: contact arcs and points as unknowns of the
fingers' boundary-value problem) against the closed construction of the centred circle
(``analytic.centred_circle``), and its own identities: the zero-preload limit, dU/dd = -F_drive,
independence of the integration tolerance, admissibility."""

import numpy as np
import pytest
import tolerances as tol

import leafgrip.analytic.exact_grip as exact
from leafgrip.analytic import (
    ConvergenceError,
    Ellipse,
    Finger,
    GripperConfig,
    ParameterError,
    Polygon,
    Reinforcement,
    bend_lines,
)
from leafgrip.analytic.centred_circle import centred_circle_grip, largest_centred_radius
from leafgrip.analytic.exact_grip import NaturalMoment, solve_exact_grip

CFG = GripperConfig("clamped-clamped", 0.0, 0.15, Finger(1.0, 1.0, thickness=0.003))
RETURN = -0.01  # issue 12's return stroke (in L): the centred circle is held on an arc
SMALL_RETURN = -0.002  # two point contacts per finger


@pytest.fixture(scope="module")
def radius():
    return largest_centred_radius(CFG)


def centred(radius, preload):
    """The circle centred in the span at the grip stroke (the construction's object)."""
    return Ellipse((0.5 * (CFG.span - preload), 0.0), (radius, radius))


@pytest.mark.parametrize("preload", [RETURN, SMALL_RETURN], ids=["arc", "points"])
@pytest.mark.parametrize("hold_pose", [True, False], ids=["held", "free"])
def test_the_centred_circle_agrees_with_its_closed_construction(radius, preload, hold_pose):
    """N_total, drive force, strain energy, contact start and (free) pose within EXACT_CONTACT_REL
    of the construction that shoots the free elastica to the arc's start (or the two points)."""
    ref = centred_circle_grip(CFG, radius, preload)
    got = solve_exact_grip(CFG, centred(radius, preload), preload, hold_pose=hold_pose)
    rel = tol.EXACT_CONTACT_REL
    assert got.normal_force_total == pytest.approx(ref.normal_force_total, rel=rel)
    assert got.drive_force == pytest.approx(ref.drive_force, rel=rel)
    assert got.strain_energy == pytest.approx(ref.strain_energy, rel=rel)
    kinds = {c.kind for f in got.fingers for c in f.contacts}
    assert kinds == {"arc" if ref.kind == "arc" else "point"}
    for f in got.fingers:
        assert f.contacts[0].s_start == pytest.approx(ref.contact_start, abs=rel)
        assert f.contacts[-1].s_end == pytest.approx(1.0 - ref.contact_start, abs=rel)
    if ref.kind == "arc":
        arc = got.fingers[0].contacts[0]
        assert arc.force_start == pytest.approx(ref.point_force, rel=rel)
        assert np.allclose(arc.pressure, ref.pressure, rtol=1e-6)  # p = T / R_c, sampled by differences
    assert np.allclose(got.object_pose[:2], ref.center, atol=rel)
    if hold_pose:
        force, moment = got.holder_force
        assert np.max(np.abs(force)) < tol.EXACT_CONTACT_REL * ref.normal_force_total
    assert got.admissibility.min_gap >= -exact.GAP_TOL
    assert got.admissibility.min_point_force >= 0.0
    assert got.contact.min_clearance >= -tol.EXACT_GRIP_GAP_L


def test_halving_the_integration_tolerance_changes_nothing(radius, monkeypatch):
    """N_total within EXACT_CONTACT_TOL_REL when the free pieces' parts are halved and get half as
    many nodes again."""
    a = solve_exact_grip(CFG, centred(radius, RETURN), RETURN, hold_pose=True)
    monkeypatch.setattr(exact, "SPECTRAL_REACH", 0.5 * exact.SPECTRAL_REACH)
    monkeypatch.setattr(exact, "SPECTRAL_NODES", 30)
    b = solve_exact_grip(CFG, centred(radius, RETURN), RETURN, hold_pose=True)
    assert b.normal_force_total == pytest.approx(a.normal_force_total, rel=tol.EXACT_CONTACT_TOL_REL)


def test_the_drive_force_is_the_stroke_derivative_of_the_energy(radius):
    """With the object held, dU/dd = -F_drive (central difference, Richardson over h and h/2)."""
    shape = centred(radius, SMALL_RETURN)
    g = solve_exact_grip(CFG, shape, SMALL_RETURN, hold_pose=True)

    def dU(h):
        up = solve_exact_grip(CFG, shape, SMALL_RETURN + h, hold_pose=True).strain_energy
        down = solve_exact_grip(CFG, shape, SMALL_RETURN - h, hold_pose=True).strain_energy
        return (up - down) / (2 * h)

    h = 2e-4
    slope = (4 * dU(h / 2) - dU(h)) / 3
    assert slope == pytest.approx(-g.drive_force, rel=tol.EXACT_CONTACT_ENERGY_REL)


def _natural(m0):
    """The same NaturalMoment m0(s) (s in L) on both fingers of CFG."""
    s = np.linspace(0.0, CFG.finger.length, 101)
    return (NaturalMoment(s, m0(s)),) * 2


def test_a_uniform_natural_moment_only_shifts_the_moment(radius):
    """theta' = (M + m0) / EI: on a uniform clamped-clamped finger a constant m0 leaves the shape,
    the forces and the contact as they are and lowers M by m0 everywhere (the held arc grip)."""
    shape = centred(radius, RETURN)
    a = solve_exact_grip(CFG, shape, RETURN, hold_pose=True)
    b = solve_exact_grip(CFG, shape, RETURN, hold_pose=True, natural_moment=_natural(lambda s: 0.3 + 0 * s))
    assert b.normal_force_total == pytest.approx(a.normal_force_total, rel=tol.EXACT_CONTACT_REL)
    assert b.drive_force == pytest.approx(a.drive_force, rel=tol.EXACT_CONTACT_REL)
    fa, fb = a.fingers[0], b.fingers[0]
    assert fb.contacts[0].s_start == pytest.approx(fa.contacts[0].s_start, abs=tol.EXACT_CONTACT_REL)
    M = np.interp(fa.s, fb.s, fb.M)
    assert np.max(np.abs(M - (fa.M - 0.3))) < tol.EXACT_CONTACT_REL * np.max(np.abs(fa.M))
    assert b.natural_moment is not None and a.natural_moment is None


@pytest.mark.parametrize("preload", [RETURN, SMALL_RETURN], ids=["arc", "points"])
def test_a_natural_moment_keeps_the_drive_force_the_stroke_derivative_of_the_energy(radius, preload):
    """With a non-uniform natural moment (M = EI theta' - m0, energy int M^2 / 2 EI) the held grip's
    dU/dd is still -F_drive: the natural moment enters the free pieces, the arcs' moment, shear,
    tension and energy consistently."""
    shape = centred(radius, preload)
    natural = _natural(lambda s: 0.5 * np.sin(np.pi * s) ** 2 + 0.2 * s)
    g = solve_exact_grip(CFG, shape, preload, hold_pose=True, natural_moment=natural)
    plain = solve_exact_grip(CFG, shape, preload, hold_pose=True)
    assert abs(g.normal_force_total / plain.normal_force_total - 1) > 1e-7  # it does change the grip

    def dU(h):
        up = solve_exact_grip(CFG, shape, preload + h, hold_pose=True, natural_moment=natural).strain_energy
        down = solve_exact_grip(CFG, shape, preload - h, hold_pose=True, natural_moment=natural).strain_energy
        return (up - down) / (2 * h)

    h = 1e-4
    slope = (4 * dU(h / 2) - dU(h)) / 3
    assert slope == pytest.approx(-g.drive_force, rel=tol.EXACT_CONTACT_ENERGY_REL)


def test_a_uniform_natural_strain_is_a_longer_softer_finger(radius):
    """r' = (1 + e) t, M' = (1 + e) (Q x t): a free finger of length L with the uniform strain e is one
    of length L (1 + e) and stiffness EI (1 + e) between the same supports (the object not reached:
    the free pieces alone)."""
    e = -0.01
    far = Ellipse((0.425, 0.0), (0.5 * radius, 0.5 * radius))
    s = np.linspace(0.0, 1.0, 11)
    strained = NaturalMoment(s, 0.0 * s, np.full_like(s, e))
    a = solve_exact_grip(CFG, far, RETURN, hold_pose=True, natural_moment=(strained, strained))
    f = CFG.finger
    longer = GripperConfig(
        CFG.model, CFG.y0, CFG.stroke + e * f.length, Finger(f.length * (1 + e), f.EI * (1 + e), thickness=f.thickness)
    )
    b = solve_exact_grip(longer, far, RETURN, hold_pose=True)
    assert not a.loaded and not b.loaded
    assert a.drive_force == pytest.approx(b.drive_force, rel=tol.EXACT_CONTACT_REL)
    scale = tol.EXACT_CONTACT_REL * np.max(np.abs(b.fingers[0].drive_force))
    np.testing.assert_allclose(a.fingers[0].drive_force, b.fingers[0].drive_force, rtol=0, atol=scale)
    mid_a = np.interp(0.5, a.fingers[0].s, a.fingers[0].points[:, 1])
    mid_b = np.interp(0.5 * (1 + e), b.fingers[0].s, b.fingers[0].points[:, 1])
    assert mid_a == pytest.approx(mid_b, abs=1e-7)


def test_a_bad_natural_moment_is_named(radius):
    s = np.linspace(0.0, 1.0, 11)
    for args, name in (((s[::-1], s), "natural_moment.s"), ((s, s[:5]), "natural_moment.moment")):
        with pytest.raises(ParameterError) as err:
            NaturalMoment(*args)
        assert err.value.parameter == name
    short = NaturalMoment(s * 0.5, s)  # covers half the finger only
    with pytest.raises(ParameterError) as err:
        solve_exact_grip(CFG, centred(radius, RETURN), RETURN, hold_pose=True, natural_moment=(short, None))
    assert err.value.parameter == "natural_moment.s"
    with pytest.raises(ParameterError) as err:
        solve_exact_grip(CFG, centred(radius, RETURN), RETURN, hold_pose=True, natural_moment=(s, s))
    assert err.value.parameter == "natural_moment"


def test_at_zero_preload_the_ideal_circle_carries_nothing(radius):
    """The largest centred circle at preload 0: no force, the fingers the load condition's."""
    from leafgrip.analytic import bend_lines

    g = solve_exact_grip(CFG, centred(radius, 0.0), 0.0, hold_pose=True)
    assert g.normal_force_total < tol.EXACT_GRIP_ZERO_FORCE
    upper, _ = bend_lines(CFG)
    st = upper.at(g.fingers[0].s)
    assert np.max(np.hypot(st.x - g.fingers[0].points[:, 0], st.y - g.fingers[0].points[:, 1])) < 1e-9


def test_an_object_that_is_not_reached_loads_nothing(radius):
    g = solve_exact_grip(CFG, Ellipse((0.425, 0.0), (0.5 * radius, 0.5 * radius)), RETURN, hold_pose=True)
    assert not g.loaded and g.normal_force_total == 0.0
    assert all(not f.contacts for f in g.fingers)


def test_bad_input_names_the_parameter(radius):
    with pytest.raises(ParameterError, match="shape"):
        solve_exact_grip(CFG, Polygon([[0, 0], [1, 0], [0.1, 0.1], [0, 1]]), RETURN)
    with pytest.raises(ParameterError, match="preload"):
        solve_exact_grip(CFG, centred(radius, 0.0), 0.9)
    with pytest.raises(ParameterError, match="mu"):
        solve_exact_grip(CFG, centred(radius, 0.0), RETURN, mu=-1.0)


def test_no_admissible_contact_set_raises_naming_it(radius, monkeypatch):
    """With the active set capped at one set, the arc case cannot be reached: the error names the
    last contact set and what it violated."""
    monkeypatch.setattr(exact, "ACTIVE_SET_MAX", 1)
    monkeypatch.setattr(exact, "CONTINUATION_HALVINGS", 0)
    with pytest.raises(ConvergenceError, match="contact set"):
        solve_exact_grip(CFG, centred(radius, RETURN), RETURN, hold_pose=True)


def _pieces(seed=1, columns=12):
    """Random free-piece starts (5, B), forces (2, B) and lengths (B,), nondimensional."""
    rng = np.random.default_rng(seed)
    X = np.zeros((5, columns))
    X[2], X[3] = rng.uniform(-3.0, 3.0, columns), rng.uniform(-20.0, 20.0, columns)
    return X, rng.uniform(-60.0, 60.0, (2, columns)), rng.uniform(-1.0, 1.0, columns)


def test_a_free_piece_without_force_is_a_circular_arc():
    """Q = 0: theta = theta_0 + M_0 s / EI, x = x_0 + (sin theta - sin theta_0) EI / M_0, and the
    energy M_0^2 s / (2 EI)."""
    X, _, ell = _pieces()
    EI = 2.5
    end, _ = exact._integrate(X, np.zeros((2, X.shape[1])), EI, ell)
    th = X[2] + X[3] * ell / EI
    want = [
        (np.sin(th) - np.sin(X[2])) * EI / X[3],
        -(np.cos(th) - np.cos(X[2])) * EI / X[3],
        th,
        X[3],
        0.5 * X[3] ** 2 * ell / EI,
    ]
    np.testing.assert_allclose(end, np.array(want), rtol=0.0, atol=tol.EXACT_PIECE_ABS)


def test_a_free_piece_keeps_its_first_integral_and_its_refinement():
    """M^2 / (2 EI) + Qx cos(theta) + Qy sin(theta) is constant along a free piece, and the end state
    matches one computed with 40 nodes, parts turning 1/32 as far and the iteration run to 1e-15."""
    X, Q, ell = _pieces()
    end, rec = exact._integrate(X, Q, 1.0, ell, record=50)

    def first_integral(S):
        return 0.5 * S[3] ** 2 + Q[0] * np.cos(S[2]) + Q[1] * np.sin(S[2])

    scale = 1.0 + np.abs(first_integral(X))
    for S in rec:
        np.testing.assert_allclose(first_integral(S) / scale, first_integral(X) / scale, atol=tol.EXACT_PIECE_ABS)
    np.testing.assert_allclose(rec[-1], end, rtol=0.0, atol=tol.EXACT_PIECE_ABS)
    ref = _refined(X, Q, ell)
    np.testing.assert_allclose(end, ref, rtol=tol.EXACT_PIECE_ABS, atol=tol.EXACT_PIECE_ABS)


def _refined(X, Q, ell):
    names = ("SPECTRAL_NODES", "SPECTRAL_REACH", "SPECTRAL_PARTS_MAX", "SPECTRAL_TOL")
    saved = [getattr(exact, n) for n in names]
    try:
        for n, v in zip(names, (40, saved[1] / 32, saved[2] * 32, 1e-15)):
            setattr(exact, n, v)
        return exact._integrate(X, Q, 1.0, ell)[0]
    finally:
        for n, v in zip(names, saved):
            setattr(exact, n, v)


def test_a_wild_free_piece_comes_back_nan_not_wrong():
    """A piece that would turn by more than the parts allow (a wild Newton iterate) is NaN."""
    X, Q, ell = _pieces(columns=3)
    Q[:, 1] = 1e9
    end, _ = exact._integrate(X, Q, 1.0, ell)
    assert np.all(np.isnan(end))


def test_the_compiled_free_piece_is_the_piecewise_integration():
    """``integrate_free`` (a finger's free piece through its stiffness pieces in one compiled call,
    the path of every Newton residual and Jacobian) ends where ``_integrate`` piece by piece does
    (the recorded path), through a reinforced middle and with pieces starting and ending inside it;
    a wild iterate comes back NaN there too."""
    from leafgrip.analytic.compiled import integrate_free

    X, Q, _ = _pieces()
    B = X.shape[1]
    rng = np.random.default_rng(3)
    s0, s1 = rng.uniform(0.0, 0.5, B), rng.uniform(0.5, 1.0, B)
    edges = np.array([0.0, 0.3, 0.6, 1.0])
    stiff = np.array([1.0, 20.0, 1.5])
    tau, S, P, _ = exact._spectral_tools(exact.SPECTRAL_NODES)

    def compiled(X, Q):
        state = X.copy()
        integrate_free(
            state,
            Q[0].copy(),
            Q[1].copy(),
            s0,
            s1,
            edges[:-1],
            edges[1:],
            stiff,
            exact.SPECTRAL_REACH,
            exact.SPECTRAL_PARTS_MAX,
            tau,
            S,
            P,
            exact.SPECTRAL_TOL,
            exact.SPECTRAL_NEWTON_MAX,
        )
        return state

    want = X.copy()
    for a, b, z in zip(edges[:-1], edges[1:], stiff):
        lo, hi = np.clip(a, s0, s1), np.clip(b, s0, s1)
        if np.max(hi - lo) > 0.0:
            want = exact._integrate(want, Q, z, hi - lo)[0]
    np.testing.assert_allclose(compiled(X, Q), want, rtol=0.0, atol=tol.EXACT_PIECE_ABS)
    Q[:, 1] = 1e9
    assert np.all(np.isnan(compiled(X, Q)))


def test_the_compiled_samples_are_the_piecewise_recording():
    """``compiled.sample_free`` (one column's free piece sampled through its stiffness pieces, the
    path of every recorded chain) gives the samples, piece by piece, and the end state of
    ``_integrate`` with ``record`` piece by piece (the numpy path, which a batch of two columns
    takes), through a reinforced middle, starting and ending inside pieces; a wild iterate's samples
    and end come back NaN."""
    X, Q, _ = _pieces(columns=2)
    X[:, 1], Q[:, 1] = X[:, 0], Q[:, 0]
    finger = Finger(1.0, 1.0, reinforcements=(Reinforcement(0.3, 0.6, 20.0),))
    bend = bend_lines(GripperConfig("clamped-clamped", 0.1, 0.15, finger, phi0=0.3))[0]
    fm = exact._FingerModel(bend, 1.0, 1.0, 1.0)
    s0, s1 = np.full(2, 0.17), np.full(2, 0.83)
    end, pieces = fm.free(X[:, :1], Q[:, :1], s0[:1], s1[:1], record=1000)
    want_end, want = fm.free(X, Q, s0, s1, record=1000)
    assert len(pieces) == len(want) == 3
    np.testing.assert_allclose(end[:, 0], want_end[:, 0], rtol=0.0, atol=tol.EXACT_PIECE_ABS)
    for (s, x), (s_want, x_want) in zip(pieces, want):
        np.testing.assert_allclose(s, s_want, rtol=0.0, atol=1e-15)
        np.testing.assert_allclose(x, x_want, rtol=0.0, atol=tol.EXACT_PIECE_ABS)
    Q[:, 0] = 1e9
    end, pieces = fm.free(X[:, :1], Q[:, :1], s0[:1], s1[:1], record=1000)
    assert np.all(np.isnan(end)) and all(np.all(np.isnan(x)) for _, x in pieces)


def test_the_compiled_ellipse_distance_is_the_vectorised_one():
    """Scalar semi-axes take the compiled loop, arrays of them numpy's: the same distances
    (points on and off the axes, inside and out, both orientations); a circle's is |p| - r."""
    from leafgrip.analytic.contact import ellipse_signed_distance

    rng = np.random.default_rng(1)
    u, v = 2.0 * rng.normal(size=4000), 2.0 * rng.normal(size=4000)
    v[:40], u[40:60] = 0.0, 0.0
    u[:20] = rng.uniform(-0.5, 0.5, 20)
    for a, b in ((1.5, 0.7), (0.6, 1.3)):
        got = ellipse_signed_distance(u, v, a, b)
        want = ellipse_signed_distance(u, v, np.full_like(u, a), np.full_like(u, b))
        assert np.all(np.isfinite(got))
        np.testing.assert_allclose(got, want, rtol=0.0, atol=tol.DISTANCE)
    np.testing.assert_allclose(ellipse_signed_distance(u, v, 1.2, 1.2), np.hypot(u, v) - 1.2, atol=tol.DISTANCE)


@pytest.fixture(scope="module")
def default_circle():
    """The default gripper (SI) and its ideal circle, gripped at the return stroke 0.005 L."""
    from leafgrip.analytic import bend_lines, fit_ellipse
    from leafgrip.analytic.catalogue import default_gripper

    cfg = default_gripper()
    fit = fit_ellipse(*bend_lines(cfg), shape="circle")
    return cfg, Ellipse(fit.center, fit.semi_axes), -0.005 * cfg.finger.length


def test_the_default_circle_is_an_admissible_equilibrium(default_circle):
    """The free circle of the default gripper: in balance (the finger forces' resultant on it
    vanishes), every contact pressing, nothing penetrating, and dU/dd = -F_drive."""
    cfg, circle, preload = default_circle
    g = solve_exact_grip(cfg, circle, preload)
    force, moment = g.object_resultant()
    assert np.max(np.abs(force)) < tol.EXACT_CONTACT_REL * g.normal_force_total
    assert g.admissibility.min_point_force > 0 and g.admissibility.min_gap >= -exact.GAP_TOL * cfg.finger.length
    assert g.loaded and all(f.contacts for f in g.fingers)
    assert g.admissibility.stable and all(k < 0 for k in g.admissibility.pose_stiffness)
    h = 2e-6 * cfg.finger.length

    def dU(step):
        up = solve_exact_grip(cfg, circle, preload + step).strain_energy
        down = solve_exact_grip(cfg, circle, preload - step).strain_energy
        return (up - down) / (2 * step)

    slope = (4 * dU(h / 2) - dU(h)) / 3
    assert slope == pytest.approx(-g.drive_force, rel=tol.EXACT_CONTACT_ENERGY_REL)


@pytest.mark.slow
def test_the_discrete_grip_closes_in_on_the_default_circle(default_circle):
    """The discrete grip at 80 and 160 elements, extrapolated at order 2, against the exact one:
    within EXACT_CONTACT_DISCRETE_REL in N_total, drive force and contact length, each closer at
    160 than at 80."""
    from leafgrip.analytic.grip import GripSettings, solve_grip

    cfg, circle, preload = default_circle
    g = solve_exact_grip(cfg, circle, preload)
    coarse, fine = (
        solve_grip(cfg, circle, preload, settings=GripSettings(elements=n), method="discrete") for n in (80, 160)
    )
    pairs = {
        "N_total": (coarse.normal_force_total, fine.normal_force_total, g.normal_force_total),
        "drive force": (coarse.drive_force, fine.drive_force, g.drive_force),
        "contact length": (coarse.contact_lengths[0], fine.contact_lengths[0], g.contact_lengths[0]),
    }
    for name, (a, b, target) in pairs.items():
        assert abs(b - target) < abs(a - target), name
        assert b + (b - a) / 3 == pytest.approx(target, rel=tol.EXACT_CONTACT_DISCRETE_REL), name


@pytest.mark.slow
def test_the_discrete_grip_closes_in_on_the_triangle():
    """Fig. 5.8's held triangle, whose sides touch the fingers at points between nodes: the discrete
    grip at 160 and 320 elements, extrapolated at order 2, against the exact one within
    EXACT_POLYGON_DISCRETE_REL in N_total, drive force and both contact lengths, each closer at 320
    than at 160 (with node rows on the sides it was 8.74, 9.09 N against the exact 9.18 N)."""
    from leafgrip.analytic import bend_lines
    from leafgrip.analytic.grip import GripSettings, solve_grip
    from leafgrip.validation.run import ideal_shape
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.name == "fig5.8-triangle")
    _, triangle = ideal_shape(case, *bend_lines(case.config))
    preload = case.preloads[0]
    g = solve_exact_grip(case.config, triangle, preload, hold_pose=True)
    coarse, fine = (
        solve_grip(
            case.config,
            triangle,
            preload,
            settings=GripSettings(elements=n, max_iter=3000),
            hold_pose=True,
            method="discrete",
        )
        for n in (160, 320)
    )
    pairs = {
        "N_total": (coarse.normal_force_total, fine.normal_force_total, g.normal_force_total),
        "drive force": (coarse.drive_force, fine.drive_force, g.drive_force),
        "upper contact length": (coarse.contact_lengths[0], fine.contact_lengths[0], g.contact_lengths[0]),
        "lower contact length": (coarse.contact_lengths[1], fine.contact_lengths[1], g.contact_lengths[1]),
    }
    for name, (a, b, target) in pairs.items():
        assert abs(b - target) < abs(a - target), name
        assert b + (b - a) / 3 == pytest.approx(target, rel=tol.EXACT_POLYGON_DISCRETE_REL), name


def test_a_held_triangle_is_gripped_at_its_sides():
    """Fig. 5.8's triangle (two element-D fingers, custom arrangement), held: point contacts on its
    sides, pressing, clear of every vertex, the holder's force the resultant's opposite."""
    from leafgrip.analytic import bend_lines
    from leafgrip.validation.run import ideal_shape
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.name == "fig5.8-triangle")
    _, triangle = ideal_shape(case, *bend_lines(case.config))
    g = solve_exact_grip(case.config, triangle, case.preloads[0], hold_pose=True)
    assert g.loaded and all(f.contacts for f in g.fingers)
    assert all(
        c.kind in ("point", "corner") and c.feature.startswith(("side", "corner"))
        for f in g.fingers
        for c in f.contacts
    )
    assert g.admissibility.min_point_force > 0
    assert g.admissibility.min_gap >= -exact.GAP_TOL * case.config.finger.length
    force, moment = g.holder_force
    assert np.max(np.abs(force)) > 0  # a wedge this blunt needs its holder (docs/validation.md)


@pytest.mark.slow
def test_the_upright_ellipse_turns_into_a_stable_state():
    """The default gripper's max-contact ellipse, started turned by 0.02 rad: the symmetric
    equilibrium at angle 0 is unstable (a positive turning stiffness), so the exact grip follows
    the unstable mode to a stable state (every pose stiffness negative): turned to about 0.44 rad,
    in balance, held at two pressing points per finger (docs/validation.md)."""
    from leafgrip.analytic import bend_lines, fit_ellipse
    from leafgrip.analytic.catalogue import default_gripper

    cfg = default_gripper()
    fit = fit_ellipse(*bend_lines(cfg), shape="ellipse")
    g = solve_exact_grip(cfg, Ellipse(fit.center, fit.semi_axes, fit.angle + 0.02), -0.005 * cfg.finger.length)
    force, moment = g.object_resultant()
    assert np.max(np.abs(force)) < tol.EXACT_CONTACT_REL * g.normal_force_total
    assert abs(moment) < tol.EXACT_CONTACT_REL * g.normal_force_total * cfg.finger.length
    assert g.admissibility.stable and max(g.admissibility.pose_stiffness) < 0
    assert 0.3 < fit.angle + 0.02 + g.object_pose[2] < 0.6
    assert g.admissibility.min_point_force > 0
    assert g.admissibility.min_gap >= -exact.GAP_TOL * cfg.finger.length


def test_the_transposed_arrangement_grips_the_centred_circle_alike(radius):
    """At y0 = 0, phi0 = 0 the transposed lower finger (base on the right at the carriage, drive at
    the origin) has the mirrored one's shape: the same grip as the construction, the carriage force
    read from that finger's base."""
    from dataclasses import replace

    ref = centred_circle_grip(CFG, radius, RETURN)
    got = solve_exact_grip(replace(CFG, arrangement="transposed"), centred(radius, RETURN), RETURN)
    assert got.normal_force_total == pytest.approx(ref.normal_force_total, rel=tol.EXACT_CONTACT_REL)
    assert got.drive_force == pytest.approx(ref.drive_force, rel=tol.EXACT_CONTACT_REL)
    lower = got.fingers[1]
    assert lower.contacts[0].s_start == pytest.approx(ref.contact_start, abs=tol.EXACT_CONTACT_REL)


@pytest.fixture(scope="module")
def rectangle():
    """The default study's element-D rectangle (fitted flush on the stiff middle segments), held."""
    from leafgrip.analytic import bend_lines
    from leafgrip.validation.run import ideal_shape
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.shape == "rectangle")
    _, shape = ideal_shape(case, *bend_lines(case.config))
    return case.config, shape, case.preloads[0]


def test_a_stiff_segment_over_a_flat_side_touches_its_corners(rectangle):
    """The stiff middle segment bends less than the side is long: each finger presses on the
    side's two corners only (the segment arches clear between them), mirrored between the fingers
    (y0 = 0, symmetric arrangement), nothing penetrating."""
    cfg, shape, preload = rectangle
    g = solve_exact_grip(cfg, shape, preload, hold_pose=True)
    assert [[c.kind for c in f.contacts] for f in g.fingers] == [["corner", "corner"]] * 2
    upper, lower = ([c.force for c in f.contacts] for f in g.fingers)
    np.testing.assert_allclose(upper, lower, rtol=tol.EXACT_CONTACT_REL)
    assert g.admissibility.min_point_force > 0
    assert g.admissibility.min_gap >= -exact.GAP_TOL * cfg.finger.length
    force, _ = g.object_resultant()
    assert abs(force[1]) < tol.EXACT_CONTACT_REL * g.normal_force_total


@pytest.mark.slow
def test_the_rectangle_grip_is_the_stroke_derivative_of_its_energy(rectangle):
    """dU/dd = -F_drive on the corner contacts too (central differences, Richardson over h, h/2)."""
    cfg, shape, preload = rectangle
    L = cfg.finger.length
    g = solve_exact_grip(cfg, shape, preload, hold_pose=True)

    def dU(h):
        up = solve_exact_grip(cfg, shape, preload + h, hold_pose=True).strain_energy
        down = solve_exact_grip(cfg, shape, preload - h, hold_pose=True).strain_energy
        return (up - down) / (2 * h)

    h = 2e-4 * L
    slope = (4 * dU(h / 2) - dU(h)) / 3
    assert slope == pytest.approx(-g.drive_force, rel=tol.EXACT_CONTACT_ENERGY_REL)


def test_solve_grip_is_the_exact_grip_unless_told_otherwise(radius):
    """solve_grip's default method is the exact grip; the discrete solver's options without
    method="discrete" are refused by name rather than silently dropped."""
    from leafgrip.analytic import GripSettings, solve_grip

    shape = centred(radius, RETURN)
    g = solve_grip(CFG, shape, RETURN, hold_pose=True)
    assert g.method == "exact"
    assert g.normal_force_total == solve_exact_grip(CFG, shape, RETURN, hold_pose=True).normal_force_total
    with pytest.raises(ParameterError, match="settings"):
        solve_grip(CFG, shape, RETURN, settings=GripSettings(elements=40))
    d = solve_grip(CFG, shape, RETURN, settings=GripSettings(elements=40), hold_pose=True, method="discrete")
    assert d.normal_force_total > 0


def test_friction_on_a_circular_arc_is_the_capstan_law():
    """On a circle's offset curve (radius R_c) the tension with sliding friction mu obeys
    T = T_a exp(-/+ mu s / R_c), p = T / R_c; the normal load and the friction force follow in
    closed form (the friction's sense along the rod from the object's slip along x)."""
    outline = exact._Outline(Ellipse((0.5, -0.1), (0.2, 0.2)), 1.0)
    h, EI, side, mu, T_a = 0.0015, 1.0, 1.0, 0.4, 3.0
    R = 0.2 + h
    sa, sb = np.array([1.9]), np.array([1.2])  # on the upper half, s runs along +x (sigma falls)
    T, p, friction, load = exact._arc_tension(
        outline, ("ellipse",), sa, sb, np.zeros((3, 1)), h, EI, side, np.array([T_a]), -mu
    )
    ell = R * float(sa[0] - sb[0])
    c = outline.curve(("ellipse",), np.array([1.55]), np.zeros((3, 1)), h)[1][0] + np.pi
    sense = np.sign(-np.cos(c))  # friction on the finger along the object's slip (-x)
    want = T_a * np.exp(-mu * sense * ell / R)
    assert T[-1, 0] == pytest.approx(want, rel=tol.EXACT_CONTACT_REL)
    np.testing.assert_allclose(p[:, 0], T[:, 0] / R, rtol=tol.EXACT_CONTACT_REL)
    total = T_a * (1.0 - np.exp(-mu * sense * ell / R)) / (mu * sense)
    assert load[0] == pytest.approx(total, rel=tol.EXACT_CONTACT_REL)
    assert np.hypot(*friction[:, 0]) <= mu * load[0] * (1 + tol.EXACT_CONTACT_REL)


def test_sliding_friction_keeps_the_object_in_balance(default_circle):
    """The exact grip with the object's x prescribed and sliding along -x against mu: frictionless
    it is the grip itself; with friction every point contact's friction is mu times its force, the
    free coordinates (y) in balance, and the friction lowers N (fed back into the fingers)."""
    from leafgrip.analytic.exact_grip import exact_slides

    cfg, circle, preload = default_circle
    free = solve_exact_grip(cfg, circle, preload)
    ((g0, _),) = exact_slides(cfg, circle, preload, 0.0, [0.0], [-1.0])
    assert g0.normal_force_total == pytest.approx(free.normal_force_total, rel=tol.EXACT_CONTACT_REL)
    ((g, restarted),) = exact_slides(cfg, circle, preload, 0.5, [0.0], [-1.0])
    assert not restarted and g.normal_force_total < free.normal_force_total
    for f in g.fingers:
        for c in f.contacts:
            assert np.hypot(*c.friction_force) == pytest.approx(0.5 * c.force, rel=tol.EXACT_CONTACT_REL)
    force, moment = g.object_resultant()
    assert abs(force[1]) < tol.EXACT_CONTACT_REL * g.normal_force_total


def test_the_frictionless_exact_pullout_is_reversible(default_circle):
    """mu = 0: out along -x and back along the same steps, the same forces at the same places."""
    from leafgrip.analytic.pullout import pullout

    cfg, circle, preload = default_circle
    c = pullout(cfg, circle, preload, 0.0, steps=4, path=0.004, back=True, method="exact")
    assert c.outcome.value == "path end" and len(c.displacement) == 9
    np.testing.assert_allclose(c.force[:5], c.force[::-1][:5], rtol=tol.EXACT_CONTACT_TOL_REL, atol=1e-9)


class _NumpyOnly:
    """A ``_System`` seen through the numpy path (its compiled system and its exact derivatives
    switched off)."""

    def __init__(self, system):
        self._system = system

    def __getattr__(self, name):
        return getattr(self._system, name)

    def _compiled(self):
        return False

    def tangent_applies(self, k, items):  # (the finite differences, as the compiled system's)
        return False

    def chain(self, k, items, u, pose, record=False, near_first=False):
        return self._system.chain_numpy(k, items, u, pose, record)


@pytest.mark.parametrize(
    "case_name",
    ["model1-y0.1-circle", "model2-y0.1-ellipse", "model2-y0-elementD-rectangle", "fig5.8-triangle"],
)
def test_the_compiled_chain_is_the_numpy_chain(case_name, monkeypatch):
    """Every contact set the default study's grips solve (arcs on a circle, points on a turned
    ellipse, a reinforced finger's corners, a point on a triangle's side) and iterates around each
    solution (random perturbations, 8 columns): the compiled finger chain's residuals, force and
    moment are the numpy chain's, and the compiled system's residual and finite-difference Jacobian
    the numpy system's (the Jacobian to its differencing's round-off)."""
    from leafgrip.analytic import bend_lines
    from leafgrip.validation.phases import ideal_shape
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study("default").cases if c.name == case_name)
    _, shape = ideal_shape(case, *bend_lines(case.config))
    seen = []
    newton = exact._System.newton

    def recording(self, items, u, monotone=False):
        out = newton(self, items, u, monotone)
        seen.append((self, [list(its) for its in items], out[0].copy()))
        return out

    monkeypatch.setattr(exact._System, "newton", recording)
    solve_exact_grip(case.config, shape, case.preloads[0], hold_pose=case.pose == "held")
    assert seen
    rng = np.random.default_rng(7)
    kinds = set()
    for system, items, u in seen:
        sizes, _ = system.layout(items)
        start = 0
        for k in range(2):
            u_k = u[start : start + sizes[k]]
            start += sizes[k]
            U = u_k[:, None] * (1.0 + 1e-3 * rng.standard_normal((u_k.size, 8))) + 1e-4 * rng.standard_normal(
                (u_k.size, 8)
            )
            U[:, 0] = u_k
            pose = np.repeat(system.pose0[:, None], 8, axis=1) + 1e-4 * rng.standard_normal((3, 8))
            got = system.chain(k, items[k], U, pose)
            want = system.chain_numpy(k, items[k], U, pose)
            for g, w in zip(got[:3], want[:3]):
                scale = 1.0 + np.max(np.abs(w))
                np.testing.assert_allclose(g / scale, w / scale, rtol=0.0, atol=tol.EXACT_PIECE_ABS)
            kinds |= {it.kind for it in items[k]}
        R, J = system.jacobian(items, u)
        R_numpy, J_numpy = exact._System.jacobian(_NumpyOnly(system), items, u)
        np.testing.assert_allclose(R, R_numpy, rtol=0.0, atol=tol.EXACT_PIECE_ABS * (1.0 + np.max(np.abs(R_numpy))))
        scale = 1.0 + np.max(np.abs(J_numpy))
        np.testing.assert_allclose(J / scale, J_numpy / scale, rtol=0.0, atol=tol.EXACT_JACOBIAN_REL)
        r1 = system.residual(items, u[:, None])
        np.testing.assert_allclose(r1[:, 0], R, rtol=0.0, atol=tol.EXACT_PIECE_ABS * (1.0 + np.max(np.abs(R))))
    assert kinds


@pytest.mark.parametrize("case_name", ["model2-y0.1-circle", "model2-y0-elementD-rectangle", "fig5.8-triangle"])
@pytest.mark.parametrize("mu, slip", [(0.0, 0.0), (0.5, -1.0), (0.5, 1.0)])
def test_the_chain_tangent_is_the_chain_derivative(case_name, mu, slip):
    """Points on a circle, a reinforced finger's corners and a point on a triangle's side, at the
    solved grip and at a perturbed iterate, frictionless and sliding either way: the chain's exact
    derivatives (``chain_tangent``, used by ``jacobian`` where the chain slides) are its central
    differences (in the finger's unknowns and the object's pose), and its values the numpy chain's."""
    from leafgrip.analytic import bend_lines
    from leafgrip.validation.phases import ideal_shape
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study("default").cases if c.name == case_name)
    _, shape = ideal_shape(case, *bend_lines(case.config))
    grip = exact._Grip(case.config, shape, case.preloads[0], case.pose == "held", False)
    solved = grip.solve()
    system, items = grip.system, grip.items
    system.mu, system.slip = mu, slip
    rng = np.random.default_rng(3)
    sizes, _ = system.layout(items)
    for u in (solved.u, solved.u * (1.0 + 1e-4 * rng.standard_normal(solved.u.size))):
        start = 0
        for k in range(2):
            assert system.tangent_applies(k, items[k])
            u_k = u[start : start + sizes[k]]
            start += sizes[k]
            pose = solved.pose + 1e-5 * rng.standard_normal(3)
            r, dr, f, df, m, dm = system.chain_tangent(k, items[k], u_k, pose)
            r0, f0, m0, _ = system.chain_numpy(k, items[k], u_k[:, None], pose[:, None])
            values = np.concatenate([r, f, [m]])
            want = np.concatenate([r0[:, 0], f0[:, 0], m0])
            np.testing.assert_allclose(values, want, rtol=0.0, atol=tol.EXACT_PIECE_ABS * (1.0 + np.max(np.abs(want))))
            columns = []
            for c in range(u_k.size + 3):
                step = 1e-6 * (1.0 + (abs(u_k[c]) if c < u_k.size else 0.0))
                sides = []
                for sign in (1.0, -1.0):
                    U, P = u_k.copy(), pose.copy()
                    if c < u_k.size:
                        U[c] += sign * step
                    else:
                        P[c - u_k.size] += sign * step
                    rr, ff, mm, _ = system.chain_numpy(k, items[k], U[:, None], P[:, None])
                    sides.append(np.concatenate([rr[:, 0], ff[:, 0], mm]))
                columns.append((sides[0] - sides[1]) / (2.0 * step))
            numeric = np.stack(columns, axis=1)
            exact_d = np.vstack([dr, df, dm[None]])
            scale = np.max(np.abs(numeric))
            np.testing.assert_allclose(exact_d / scale, numeric / scale, rtol=0.0, atol=tol.EXACT_TANGENT_REL)
