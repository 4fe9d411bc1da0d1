"""The analytic pull-out (the discrete grip's in the slow tier; its own file so that the slow tier's
two workers, a file each, share the load): reversible without friction, Coulomb sliding friction fed
back into the grip, a circle wider than the base opening jamming; and, on the exact grip in the fast
tier, a small circle released under load and the shipped circle wedged until it jams."""

import numpy as np
import pytest
import tolerances as tol

from leafgrip.analytic import bend_lines, fit_ellipse
from leafgrip.analytic.catalogue import default_gripper
from leafgrip.analytic.grip import GripSettings, solve_grip

CFG = default_gripper()
L = CFG.finger.length
PRELOAD = -0.005 * L


@pytest.fixture(scope="module")
def circle():
    upper, lower = bend_lines(CFG)
    return fit_ellipse(upper, lower, shape="circle").ellipse


@pytest.mark.slow
def test_frictionless_pullout_is_reversible(circle):
    from leafgrip.analytic.pullout import pullout

    # 20 elements (40 took 56 s): reversibility is a property of the discrete grip at any resolution
    curve = pullout(CFG, circle, PRELOAD, mu=0.0, settings=GripSettings(elements=20), steps=6, path=0.02 * L, back=True)
    assert curve.outcome == "path end" and len(curve.displacement) == 13
    forward, backward = curve.force[:7], curve.force[6:][::-1]
    np.testing.assert_allclose(backward, forward, rtol=tol.GRIP_REVERSIBLE, atol=tol.GRIP_REVERSIBLE * forward.max())
    assert np.all(np.diff(forward) > 0)  # the lens resists the circle's way out
    assert np.all(curve.friction_force == 0.0)


@pytest.mark.slow
def test_pullout_friction_is_coulomb_sliding_and_fed_back(circle):
    """One pull-out step with mu = 0.5: the friction loads are mu times the contact pressure,
    tangential, opposing the object's slip along -x; the object (y free, x prescribed) balances
    in y with them; the fingers' shapes and N change against the frictionless step."""
    from leafgrip.analytic.pullout import FRICTION_TOL, _pull_forces, _sliding_grip

    s = GripSettings(elements=40)
    shift = -0.005 * L
    g = _sliding_grip(CFG, circle, PRELOAD, 0.5, s, shift, None, False, -1.0)
    dry = solve_grip(CFG, circle, PRELOAD, 0.5, s, object_shift_x=shift, method="discrete")
    assert g.loaded and g.kkt_residual <= s.kkt_tol
    for f in g.fingers:
        pressure = np.hypot(*f.contact_force.T)
        on = pressure > 0
        friction = np.hypot(*f.surface_load.T)
        assert friction[on] == pytest.approx(0.5 * pressure[on], rel=FRICTION_TOL * 10, abs=1e-9 * pressure.max())
        assert np.all(friction[~on] <= FRICTION_TOL * g.normal_force_total)
        cos = np.sum(f.surface_load[on] * f.contact_force[on], axis=1) / (friction[on] * pressure[on])
        assert np.all(np.abs(cos) <= 10 * FRICTION_TOL)  # tangential (to the fixed point's tolerance)
        assert np.all(-f.surface_load[on, 0] >= 0)  # on the object: along +x, against the pull
    force, _ = g.object_resultant()
    assert abs(force[1]) <= tol.GRIP_BALANCE * g.normal_force_total
    form, friction_x = _pull_forces(g)
    assert force[0] == pytest.approx(form + friction_x)
    assert friction_x > 0.1 * g.normal_force_total
    assert abs(g.normal_force_total / dry.normal_force_total - 1.0) > 0.01  # friction feeds back


@pytest.mark.slow
def test_pullout_of_a_circle_wider_than_the_opening_says_it_jams(circle):
    """The ideal circle (diameter 53 mm) cannot leave through the 20 mm base opening: the force
    climbs steeply and the curve ends as jammed, with the reason, once it passes JAM_FORCE times the
    grip's N_total (at 5 mm, in 6 s at 20 elements), instead of extrapolating. Ten steps over the path
    at 20 elements (before the jam force stopped it, the path went on to a jump after the force rose
    478-fold, in 62 s; 481-fold at 40 elements in 6 steps)."""
    from leafgrip.analytic.pullout import JAM_FORCE, pullout

    curve = pullout(CFG, circle, PRELOAD, mu=0.5, settings=GripSettings(elements=20), steps=10, path=0.1 * L)
    assert curve.outcome.jammed and curve.reason
    assert curve.peak == curve.force[-1] > JAM_FORCE * curve.normal_force[0]
    assert np.all(curve.force[:-1] <= JAM_FORCE * curve.normal_force[0])
    assert np.all(curve.friction_force > 0)


def test_a_small_circle_near_the_drive_end_is_released_under_load():
    """The default study's small circle (on the axis at 0.76 L, held, further stroke): pulled along
    -x it needs force (friction beats the fingers' push) that falls to nothing as the lens widens,
    and it is released well before its path ends; the curve records the fingers' largest curvature,
    the grip's at its first step when frictionless."""
    from leafgrip.analytic import axis_circle
    from leafgrip.analytic.pullout import PulloutOutcome, pullout

    shape = axis_circle(*bend_lines(CFG), 0.76 * L)
    pre = 0.005 * L
    curve = pullout(CFG, shape, pre, 0.5, steps=10, hold_pose=True, method="exact")
    assert curve.method == "exact" and curve.outcome is PulloutOutcome.RELEASED
    assert curve.peak == curve.force[0] > 0.05 * 0.5 * curve.normal_force[0]
    assert np.all(np.diff(curve.force) < 0) and curve.displacement[-1] < 0.5 * 2 * shape.semi_axes[0]
    free = pullout(CFG, shape, pre, 0.0, steps=10, hold_pose=True, method="exact")
    grip = solve_grip(CFG, shape, pre, 0.0, hold_pose=True, method="exact")
    kappa = max(float(np.max(np.abs(f.M / CFG.finger.stiffness_at(f.s)))) for f in grip.fingers)
    assert free.max_curvature.shape == free.displacement.shape
    assert free.max_curvature[0] == pytest.approx(kappa, rel=tol.PULLOUT_CURVATURE_REL)
    assert free.force[0] == pytest.approx(grip.object_resultant()[0][0], rel=tol.PULLOUT_CURVATURE_REL)
    assert free.yield_index(kappa * (1 - 1e-6)) == 0 and free.yield_index(np.inf) is None


def test_an_exact_pull_out_that_wedges_the_object_stops_as_jammed():
    """The shipped model2-y0-circle (free, mu = 0.5) pulled along -x wedges towards the base: the
    force needed doubles every 2.3 mm step, and the path stops inside its fourth step, at the
    substep whose force first passes JAM_FORCE times the grip's N_total (the simulation's held pull
    stops alike), as a jam with its reason, not as a solver failure (its Newton stalls a few
    hundredths of a millimetre further on)."""
    from leafgrip.analytic.pullout import JAM_FORCE, PulloutOutcome, pullout
    from leafgrip.validation.run import ideal_shape
    from leafgrip.validation.study import load_study

    study = load_study("model2-y0-circle")
    (case,) = study.cases
    _, shape = ideal_shape(case, *bend_lines(case.config))
    curve = pullout(case.config, shape, case.preloads[0], case.friction, steps=study.pullout_steps, method="exact")
    assert curve.outcome is PulloutOutcome.JAMMED and curve.outcome.jammed and "passed" in curve.reason
    jam = JAM_FORCE * curve.normal_force[0]
    assert curve.force[-1] > jam and np.all(curve.force[:-1] <= jam)
    step = curve.displacement[1] - curve.displacement[0]
    assert curve.displacement[-2] < curve.displacement[-1] < curve.displacement[-2] + step


@pytest.mark.parametrize("jam_force", [0.0, -1.0, float("nan"), "10"])
def test_exact_slides_refuses_a_jam_force_that_is_not_positive(circle, jam_force):
    from leafgrip.analytic.errors import ParameterError
    from leafgrip.analytic.exact_grip import exact_slides

    with pytest.raises(ParameterError, match="jam_force"):
        next(exact_slides(CFG, circle, PRELOAD, 0.5, [0.0], [-1.0], jam_force=jam_force))


def test_an_arc_that_pulls_all_along_splits_into_its_ends():
    """The default study's polyester circle (Model 1, y0 = 0, 1 mm strip, mu = 0.4) pulled 2.2 mm
    along -x: the strip wraps the circle; a short arc seeded where the rod curved into the object
    pulled all along (compressed) with pressing end forces, became a point that curved into it
    again, and the contact sets cycled. Split into its two end points instead, the active set finds
    an admissible grip: no penetration, no pull anywhere, in balance to round-off. Its arcs slide
    with Coulomb's friction on their end forces too: mu N in all along the arc's tangents, so the
    friction force lies between mu N cos(the arc's turn) and mu N (the end forces alone are 97% of
    N here)."""
    from leafgrip.analytic.catalogue import STRIPS, element
    from leafgrip.analytic.exact_grip import exact_slides
    from leafgrip.analytic.gripper import GripperConfig

    cfg = GripperConfig("clamped-pinned", 0.0, 0.015, STRIPS["polyester"].finger(element("A")))
    circle = fit_ellipse(*bend_lines(cfg), shape="circle").ellipse
    (first, _), (pulled, _) = exact_slides(cfg, circle, -0.0005, 0.4, [0.0, -0.0022], [-1.0, -1.0])
    a = pulled.admissibility
    assert a.min_gap >= -tol.EXACT_GRIP_GAP_L and a.min_pressure >= 0 and a.min_point_force >= 0
    assert a.newton_residual < tol.EXACT_GRIP_REL
    assert pulled.normal_force_total > 3 * first.normal_force_total  # it jams: N rises steeply
    arcs = [(f, c) for f in pulled.fingers for c in f.contacts if c.kind == "arc"]
    assert arcs
    for f, c in arcs:
        turn = abs(float(np.diff(np.interp([c.s_start, c.s_end], f.s, np.unwrap(f.theta)))[0]))
        friction = float(np.hypot(*c.friction_force))
        assert 0.4 * c.normal_force * np.cos(turn) <= friction <= 0.4 * c.normal_force * (1 + tol.FORCE_REL)


def test_a_continuation_refuses_a_jump_to_another_equilibrium():
    """``_continued`` (the exact pull-out's steps in x and its friction switched on in mu) halves the
    rest of the way where a substep's pose leaps far ahead of the path, and gives up where every
    substep does; a solver on a smooth path is followed in the steps asked for."""
    from types import SimpleNamespace

    from leafgrip.analytic.errors import ConvergenceError
    from leafgrip.analytic.exact_grip import JUMP_RATE, _continued

    def path(longest, beyond=0.0):
        """The path's pose is the value; a step longer than ``longest`` to a value past ``beyond``
        lands on another equilibrium, 10 away (JUMP_RATE times 0.25 of the path's pace)."""
        calls = []

        def solve(state, at):
            calls.append(at)
            leap = 10.0 if at > beyond and at - state > longest else 0.0
            return SimpleNamespace(pose=np.array([at + leap, 0.0, 0.0])), at

        return solve, calls

    assert 10.0 / 0.25 > JUMP_RATE
    smooth, calls = path(np.inf)
    solved, state = _continued(smooth, 0.0, 0.0, 1.0, parts=8, pose=np.zeros(3))
    assert solved.pose[0] == pytest.approx(1.0) and len(calls) == 8
    jumpy, calls = path(0.2, beyond=0.3)  # quarter steps past 0.3 jump; eighths do not
    solved, state = _continued(jumpy, 0.0, 0.0, 1.0, parts=4, pose=np.zeros(3))
    assert solved.pose[0] == pytest.approx(1.0) and state == pytest.approx(1.0)
    assert len(calls) > 4
    leaping, _ = path(-1.0, beyond=0.3)  # every step past 0.3 jumps
    with pytest.raises(ConvergenceError, match="jumps"):
        _continued(leaping, 0.0, 0.0, 1.0, parts=4, pose=np.zeros(3))


def test_the_friction_turns_the_free_ellipse_along_its_own_branch():
    """The default study's ellipse (free, started 0.02 rad turned; its frictionless grip turns it a
    further 0.42 rad; ``object_pose`` turns the shape given): the friction switched on in one Newton
    solve, mu = 0.5 found the mirror image of the sliding grip (-0.22 rad against +0.22 from the
    axis, the same N). Switched on in steps, with jumps refused, it turns back part of the way in
    the same sense, and the grip it slides from is admissible."""
    from leafgrip.analytic.contact import Ellipse
    from leafgrip.analytic.exact_grip import exact_slides

    fit = fit_ellipse(*bend_lines(CFG), shape="ellipse")
    ellipse = Ellipse(fit.center, fit.semi_axes, fit.angle + 0.02)
    still = solve_grip(CFG, ellipse, PRELOAD, 0.5, method="exact")
    ((sliding, _),) = list(exact_slides(CFG, ellipse, PRELOAD, 0.5, [0.0], [-1.0]))
    turn = still.object_pose[2]
    assert turn > 0.3
    assert 0.0 < sliding.object_pose[2] < turn
    a = sliding.admissibility
    assert a.min_gap >= -tol.EXACT_GRIP_GAP_L and a.min_pressure >= 0 and a.min_point_force >= 0
