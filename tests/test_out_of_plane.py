"""The fingers' out-of-plane response (``analytic.out_of_plane``, issue 13): the curved strip against
Castigliano's closed forms, Maxwell's reciprocity and the balance of z forces; the holding force's
stick-slip sequence on exact grips of the default gripper."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
import tolerances as tol

from leafgrip.analytic import Ellipse, Finger, GripperConfig, ParameterError, bend_lines, solve_grip
from leafgrip.analytic.catalogue import default_gripper
from leafgrip.analytic.out_of_plane import CurvedStrip, StripSection, holding_force_z

R, EI_N, GJ = 0.03, 2.0, 0.7  # a quarter circle of radius 30 mm, any consistent stiffnesses
QUARTER = 0.5 * math.pi * R


@pytest.fixture(scope="module")
def quarter():
    """Clamped at s = 0, free at its tip, turning counter-clockwise (kappa = +1/R)."""
    return CurvedStrip(np.linspace(0.0, QUARTER, 3), 1.0 / R, EI_N, GJ, ends=("clamped", "free"))


def test_a_quarter_circle_deflects_as_castigliano_says(quarter):
    """Tip force P along z: w = P R^3 (pi / 4 EI_n + (3 pi / 4 - 2) / GJ); the tip twists by the
    cross compliance R^2 ((1 - pi / 4) / GJ - pi / (4 EI_n)) per unit force (from the strain energy
    of T = P R (1 - cos a) and B = P R sin a, a measured from the tip)."""
    r = quarter.response([QUARTER], [1.0], [0.0], samples=[QUARTER])
    w = R**3 * (math.pi / (4 * EI_N) + (0.75 * math.pi - 2.0) / GJ)
    cross = R**2 * ((1.0 - 0.25 * math.pi) / GJ - 0.25 * math.pi / EI_N)
    assert r.w[0] == pytest.approx(w, rel=tol.OUT_OF_PLANE_CLOSED_REL)
    assert r.surface_z[0] == pytest.approx(w, rel=tol.OUT_OF_PLANE_CLOSED_REL)
    assert r.phi[0] == pytest.approx(cross, rel=tol.OUT_OF_PLANE_CLOSED_REL)


def test_a_force_on_the_surface_also_twists_the_strip(quarter):
    """A force on the surface a off the centreline adds the torque a P about the tangent: the surface
    point moves by w + 2 a cross + a^2 R pi / 4 (1 / GJ + 1 / EI_n) per unit force."""
    a = 1e-3
    r = quarter.response([QUARTER], [1.0], [a], samples=[QUARTER])
    w = R**3 * (math.pi / (4 * EI_N) + (0.75 * math.pi - 2.0) / GJ)
    cross = R**2 * ((1.0 - 0.25 * math.pi) / GJ - 0.25 * math.pi / EI_N)
    twist = R * 0.25 * math.pi * (1.0 / GJ + 1.0 / EI_N)
    assert r.surface_z[0] == pytest.approx(w + 2 * a * cross + a * a * twist, rel=tol.OUT_OF_PLANE_CLOSED_REL)


def test_a_straight_clamped_strip_bends_and_twists_apart():
    """Straight, clamped at both ends: a central force gives P L^3 / 192 EI_n, a torque T at x gives
    the twist T x (L - x) / (GJ L), and nothing couples them."""
    strip = CurvedStrip(np.linspace(0.0, 1.0, 5), 0.0, EI_N, GJ)
    r = strip.response([0.5], [1.0], [0.0], samples=[0.5])
    assert r.w[0] == pytest.approx(1.0 / (192 * EI_N), rel=tol.OUT_OF_PLANE_CLOSED_REL)
    assert abs(r.phi[0]) < 1e-15
    a = 0.01
    r = strip.response([0.3], [1.0], [a], samples=[0.3])
    assert r.phi[0] == pytest.approx(a * 0.3 * 0.7 / GJ, rel=tol.OUT_OF_PLANE_CLOSED_REL)


@pytest.mark.parametrize("P", [3.0, -3.0], ids=["tension", "compression"])
def test_a_straight_cantilever_under_axial_force_is_a_beam_column(P):
    """The prestress force turned with the tilted tangent (B' = V - kappa T + Q_t psi_n): a
    cantilever under the axial dead load P and a tip force F deflects by (F / P) (L - tanh(kL) / k)
    in tension and (F / |P|) (tan(kL) / k - L) in compression, k = sqrt(|P| / EI_n)."""
    L = 1.0
    strip = CurvedStrip(np.linspace(0.0, L, 3), 0.0, EI_N, GJ, ends=("clamped", "free"), force_t=P)
    w = strip.response([L], [1.0], [0.0], samples=[L]).w[0]
    k = math.sqrt(abs(P) / EI_N)
    ref = (L - math.tanh(k * L) / k) / P if P > 0 else (math.tan(k * L) / k - L) / abs(P)
    assert w == pytest.approx(ref, rel=tol.OUT_OF_PLANE_CLOSED_REL)


@pytest.mark.parametrize("model", ["clamped-clamped", "clamped-pinned"])
def test_a_prestressed_finger_is_reciprocal(model):
    """The fingers are straight at rest and held bent: their moment and force turned with the
    section change the compliance (by up to 15% here) and keep it symmetric (a sign slip in one
    prestress term gives an asymmetry of 3.5e-3)."""
    import dataclasses

    from leafgrip.analytic.out_of_plane import finger_strip

    base = default_gripper()
    cfg = GripperConfig(model, base.y0, base.stroke, base.finger)
    g = solve_grip(cfg, _ideal_circle(cfg), -0.005 * cfg.finger.length)
    at = np.linspace(0.1, 0.9, 5) * cfg.finger.length
    C = {}
    for prestressed in (False, True):
        section = dataclasses.replace(StripSection.of(cfg.finger), prestressed=prestressed)
        C[prestressed] = finger_strip(cfg.finger, g.fingers[0], section).surface_compliance(at, np.full(5, 1e-4))
    asym = np.max(np.abs(C[True] - C[True].T)) / np.max(np.abs(C[True]))
    assert asym < tol.OUT_OF_PLANE_PRESTRESS_SYMMETRY
    assert np.max(np.abs(C[True] / C[False] - 1.0)) > 0.01  # it matters


def test_the_bent_strip_is_reciprocal_and_in_balance():
    """A finger-like strip of varying curvature and a stiff segment: its surface compliance matrix is
    symmetric (Maxwell) and positive definite, and the clamps' shear forces carry the loads."""
    s = np.concatenate([np.linspace(0.0, 0.4, 200), np.linspace(0.4, 1.0, 300)])
    kappa = 3.0 * np.sin(4.0 * s) + 1.0
    EI = np.where(np.arange(s.size) >= 200, 5.0, 1.0)
    strip = CurvedStrip(s, kappa, 100.0 * EI, 0.8 * EI)
    at, lever = np.array([0.2, 0.45, 0.7, 0.9]), np.array([0.002, -0.002, 0.002, 0.002])
    C = strip.surface_compliance(at, lever)
    assert np.max(np.abs(C - C.T)) <= tol.OUT_OF_PLANE_SYMMETRY * np.max(np.abs(C))
    assert np.all(np.linalg.eigvalsh(0.5 * (C + C.T)) > 0)
    f = np.array([1.0, 2.0, -0.5, 0.7])
    r = strip.response(at, f, lever, samples=[0.0, 1.0])
    assert r.V[0] - r.V[1] == pytest.approx(f.sum(), rel=1e-12)
    assert np.all(np.abs(np.concatenate([r.w, r.phi, r.psi])) < 1e-15)


@pytest.fixture(scope="module")
def default_circle():
    cfg = default_gripper()
    return cfg, solve_grip(cfg, _ideal_circle(cfg), -0.005 * cfg.finger.length)


def _ideal_circle(cfg):
    from leafgrip.analytic.fit import fit_ellipse
    from leafgrip.analytic.gripper import bend_lines

    fit = fit_ellipse(*bend_lines(cfg), shape="circle")
    return Ellipse(fit.center, fit.semi_axes)


def test_the_grip_slides_when_every_contact_slides(default_circle):
    """Pulled along z, the contacts slip one after another; the pull then is mu N_total (the planar
    holding force, first order), each slip raises it, and the symmetric grip's fingers twist alike."""
    cfg, g = default_circle
    h = holding_force_z(g, 0.5, feedback=False)
    assert h.force_z == pytest.approx(0.5 * g.normal_force_total, rel=1e-12)
    assert h.feedback_iterations == 0 and h.grip_slip is None and h.rise == pytest.approx(0.0, abs=1e-12)
    assert h.planar_force_z == pytest.approx(h.force_z, rel=1e-12)
    pulls = [e.force_z for e in h.slips]
    assert np.all(np.diff(pulls) >= -1e-12 * h.force_z) and pulls[-1] == pytest.approx(h.force_z, rel=1e-12)
    assert h.z_slip > 0 and h.stiffness_z > 0
    assert h.max_twist[0] == pytest.approx(h.max_twist[1], rel=1e-6)
    with pytest.raises(ValueError, match="read-only"):
        h.fingers[0].phi[0] = 1.0
    surface = np.concatenate([f.surface_z for f in h.fingers])  # every contact slides forward
    assert np.all(surface <= h.z_slip * (1 + 1e-9)) and np.max(surface) == pytest.approx(h.z_slip, rel=1e-9)


def test_mirror_image_fingers_respond_alike():
    """The Model 1 circle's grip is symmetric about the x axis: both fingers deflect alike along z
    and twist opposite ways, and their contacts slip in pairs. (Its upper finger's angle jumps by
    2 pi at an arc's end; differenced without unwrapping, it gave that finger a tension 40 N too high
    and 6% less z deflection.)"""
    from leafgrip.validation.run import ideal_shape
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.name == "model1-y0.1-circle")
    _, circle = ideal_shape(case, *bend_lines(case.config))
    g = solve_grip(case.config, circle, case.preloads[0], case.friction)
    h = holding_force_z(g, case.friction, feedback=False)
    upper, lower = h.fingers
    scale = float(np.max(np.abs(upper.w)))
    assert np.max(np.abs(upper.w - lower.w)) <= tol.OUT_OF_PLANE_MIRROR * scale
    assert np.max(np.abs(upper.phi + lower.phi)) <= tol.OUT_OF_PLANE_MIRROR * float(np.max(np.abs(upper.phi)))
    last = ({}, {})  # each finger's contact nodes and the pull at their last slip (ties may re-slip)
    for e in h.slips:
        last[e.finger][round(e.s / case.config.finger.length, 9)] = e.force_z
    assert last[0].keys() == last[1].keys()
    for at, pull in last[0].items():
        assert last[1][at] == pytest.approx(pull, rel=tol.OUT_OF_PLANE_MIRROR)


def _held_unit_circle(preload):
    """A unit clamped-clamped strip (w / t = 10) holding its largest centred circle, held in place."""
    from leafgrip.analytic.centred_circle import largest_centred_radius

    cfg = GripperConfig("clamped-clamped", 0.0, 0.15, Finger(1.0, 1.0, thickness=0.003, width=0.03))
    r = largest_centred_radius(cfg)
    return cfg, solve_grip(cfg, Ellipse((0.5 * (cfg.span - preload), 0.0), (r, r)), preload, hold_pose=True)


def test_the_feedback_settles_on_its_own_natural_moment():
    """At the fixed point the grip at slip carries m0 = -B phi (1 - EI / EI_n) of its own
    out-of-plane state at full slip, F_z = mu N there, and that grip is admissible (the arc case:
    the twist raises N by 2.5% at mu = 0.1)."""
    from leafgrip.analytic.out_of_plane import FEEDBACK_TOL

    cfg, g = _held_unit_circle(-0.01)
    h = holding_force_z(g, 0.1)
    assert h.feedback_iterations >= 2 and h.rise > 0.01
    assert h.force_z == pytest.approx(0.1 * h.normal_force_slip, rel=1e-12)
    assert h.planar_force_z == pytest.approx(0.1 * g.normal_force_total, rel=1e-12)
    assert h.grip_slip.normal_force_total == pytest.approx(h.normal_force_slip, rel=FEEDBACK_TOL)
    lateral = StripSection.of(cfg.finger).lateral_ratio
    for r, m0 in zip(h.fingers, h.grip_slip.natural_moment):
        own = np.interp(m0.s, r.s, -r.B * r.phi * (1.0 - 1.0 / lateral))
        assert np.max(np.abs(own - m0.moment)) < tol.OUT_OF_PLANE_FIXED_POINT * np.max(np.abs(own))
    a = h.grip_slip.admissibility
    assert a.min_gap >= -1e-12 and a.min_pressure > 0 and a.min_point_force > 0


def test_the_rise_is_second_order_in_the_pull():
    """m0 grows with B phi, the square of the friction: halving mu quarters the rise."""
    _, g = _held_unit_circle(-0.002)
    rise = [holding_force_z(g, mu).rise for mu in (0.1, 0.05)]
    assert rise[0] > 0 and rise[0] / rise[1] == pytest.approx(4.0, rel=tol.OUT_OF_PLANE_ORDER)


def test_arc_friction_nodes_converge():
    """The Model 1 circle is held on arcs: its z displacement at full slip with 4 and 8 friction
    nodes per arc agrees."""
    base = default_gripper()
    cfg = GripperConfig("clamped-pinned", base.y0, base.stroke, base.finger)
    g = solve_grip(cfg, _ideal_circle(cfg), -0.005 * cfg.finger.length)
    assert any(c.kind == "arc" for c in g.fingers[0].contacts)
    z = [holding_force_z(g, 0.5, arc_nodes=n, feedback=False).z_slip for n in (4, 8)]
    assert z[0] == pytest.approx(z[1], rel=tol.OUT_OF_PLANE_ARC_NODES_REL)


def test_bad_input_is_named(default_circle):
    cfg, g = default_circle
    for kw, name in (
        (dict(mu=0.0), "mu"),
        (dict(mu=0.5, arc_nodes=0), "arc_nodes"),
        (dict(mu=0.5, torsion="x"), "torsion"),
    ):
        with pytest.raises(ParameterError) as err:
            holding_force_z(g, **kw)
        assert err.value.parameter == name
    with pytest.raises(ParameterError, match="exact grip"):
        holding_force_z(SimpleNamespace(method="discrete"), 0.5)
    with pytest.raises(ParameterError, match="planar"):
        holding_force_z(SimpleNamespace(method="exact", natural_moment=(None, None)), 0.5)
    with pytest.raises(ParameterError) as err:
        StripSection.of(Finger(1.0, 1.0, thickness=0.01), 0.3)
    assert err.value.parameter == "finger.width"
    with pytest.raises(ParameterError) as err:
        StripSection(0.01, 0.02)
    assert err.value.parameter == "thickness"
    with pytest.raises(ParameterError) as err:
        CurvedStrip([0.0, 1.0], 0.0, 1.0, 1.0, ends=("free", "free"))
    assert err.value.parameter == "ends"


def test_a_reinforced_finger_keeps_its_stiffness_jump_at_the_edges():
    """A finger's segment edge is two samples: the plain stiffness up to it, the reinforced one after
    (the curvature M / EI jumps there, M does not)."""
    from dataclasses import replace

    from leafgrip.analytic import Reinforcement
    from leafgrip.analytic.out_of_plane import finger_strip

    finger = Finger(1.0, 1.0, (Reinforcement(0.25, 0.5, 10.0),), thickness=0.003, width=0.03)
    s = np.linspace(0.0, 1.0, 101)
    strip = finger_strip(
        finger, SimpleNamespace(s=s, M=np.ones_like(s)), replace(StripSection.of(finger), prestressed=False)
    )
    for edge, (left, right) in ((0.25, (1.0, 10.0)), (0.5, (10.0, 1.0))):  # edges on samples too
        at = np.flatnonzero(np.isclose(strip.s, edge, rtol=0, atol=1e-12))
        assert len(at) >= 2
        assert strip.kappa[at[0]] == pytest.approx(1.0 / left) and strip.kappa[at[-1]] == pytest.approx(1.0 / right)
        assert strip.EI_n[at[0]] == pytest.approx(left * 100.0) and strip.EI_n[at[-1]] == pytest.approx(right * 100.0)
        assert strip.kappa[at[0] - 1] == pytest.approx(1.0 / left) and strip.kappa[at[-1] + 1] == pytest.approx(
            1.0 / right
        )
    plain = finger_strip(
        finger,
        SimpleNamespace(s=s, M=np.ones_like(s)),
        replace(StripSection.of(finger, reinforced="in-plane"), prestressed=False),
    )  # the simulated rod's reinforcement: in-plane only
    assert np.allclose(plain.EI_n, 100.0) and np.allclose(plain.kappa, strip.kappa)
