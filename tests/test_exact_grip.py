"""The exact grip of a centred circle (issue 12's closed construction): admissible, its forces the
stroke derivative of its energy, independent of the rod tolerance, and the limit the discrete
grip converges to."""

import pytest
import tolerances as tol

from leafgrip.analytic import ConvergenceError, Ellipse, Finger, GripperConfig, ParameterError
from leafgrip.analytic.exact_grip import centred_circle_grip, largest_centred_radius
from leafgrip.analytic.grip import GripSettings, solve_grip

CFG = GripperConfig("clamped-clamped", 0.0, 0.15, Finger(1.0, 1.0, thickness=0.003))
RETURN = -0.01  # the return stroke of issue 12's case, in L


@pytest.fixture(scope="module")
def radius():
    return largest_centred_radius(CFG)


@pytest.fixture(scope="module")
def grip(radius):
    return centred_circle_grip(CFG, radius, RETURN)


def test_the_largest_centred_circle_touches_the_load_condition_without_penetrating(radius):
    """Its radius is the least distance from the span's middle to the finger surface: a circle
    that much larger would cut into it, and the ideal-circle fit finds the same circle."""
    from leafgrip.analytic import bend_lines, fit_ellipse

    fit = fit_ellipse(*bend_lines(CFG), shape="circle")
    assert fit.semi_axes[0] <= radius * (1 + 1e-9)
    assert fit.semi_axes[0] == pytest.approx(radius, rel=1e-4)  # the fit's search grid, not the geometry
    assert fit.center[0] == pytest.approx(0.5 * CFG.span, abs=1e-4)


def test_the_grip_is_admissible(grip, radius):
    assert grip.pressure > 0 and grip.point_force >= 0 and grip.tension > 0
    assert grip.min_gap >= 0 and grip.contact.min_clearance >= -tol.EXACT_GRIP_GAP_L
    assert 0 < grip.arc_start < 0.5 and grip.arc_length == pytest.approx(1.0 - 2 * grip.arc_start)
    # the arc is in contact, and the geometric contact length (within delta_c) is longer than it
    assert grip.contact_lengths[0] > grip.arc_length * radius / (radius + 0.0015)
    assert grip.contact_lengths[0] == grip.contact_lengths[1]
    # the moment is continuous at the arc's start: the free piece ends with the arc's curvature
    rc = radius + 0.0015
    assert grip.free_piece.drive_moment == pytest.approx(-1.0 / rc, rel=tol.EXACT_GRIP_REL)


def test_the_drive_force_is_the_stroke_derivative_of_the_energy(grip, radius):
    """dU/dd = -F_drive, by a Richardson-extrapolated central difference (error O(h^4))."""

    def dU(h):
        up, down = centred_circle_grip(CFG, radius, RETURN + h), centred_circle_grip(CFG, radius, RETURN - h)
        return (up.strain_energy - down.strain_energy) / (2 * h)

    h = 1e-4
    derivative = (4 * dU(h / 2) - dU(h)) / 3
    assert derivative == pytest.approx(-grip.drive_force, rel=tol.EXACT_GRIP_ENERGY_REL)


def test_halving_the_rod_tolerance_changes_nothing(grip, radius):
    finer = centred_circle_grip(CFG, radius, RETURN, tol=5e-11)
    assert finer.normal_force_total == pytest.approx(grip.normal_force_total, rel=tol.EXACT_GRIP_REL)
    assert finer.drive_force == pytest.approx(grip.drive_force, rel=tol.EXACT_GRIP_REL)


def test_a_small_return_stroke_is_no_arc_and_says_so(radius):
    """At 0.002 L the arc's pressure would pull: the finger holds the circle at two points there,
    which this construction does not cover; it says which condition fails, never returns it."""
    with pytest.raises(ConvergenceError, match="tensile contact pressure"):
        centred_circle_grip(CFG, radius, -0.002)


def test_bad_input_is_named(radius):
    with pytest.raises(ParameterError, match="config"):
        centred_circle_grip(GripperConfig("clamped-pinned", 0.0, 0.15, Finger(1.0, 1.0)), radius, RETURN)
    with pytest.raises(ParameterError, match="config"):
        centred_circle_grip(GripperConfig("clamped-clamped", 0.1, 0.15, Finger(1.0, 1.0)), radius, RETURN)
    with pytest.raises(ParameterError, match="radius"):
        centred_circle_grip(CFG, -1.0, RETURN)
    with pytest.raises(ParameterError, match="preload"):
        centred_circle_grip(CFG, radius, float("nan"))


@pytest.mark.slow
def test_the_discrete_grip_converges_to_it(grip, radius):
    """solve_grip at 40 and 80 elements closes in on the exact grip at second order: the Richardson
    estimate from both lies within EXACT_GRIP_DISCRETE_REL of it (measured: 240.45 N against
    241.58 N; the discrete values 204.10, 231.36 N)."""
    circle = Ellipse((0.5 * CFG.span, 0.0), (radius, radius))
    n = [solve_grip(CFG, circle, RETURN, settings=GripSettings(elements=k)) for k in (40, 80)]
    for name in ("normal_force_total", "strain_energy"):
        coarse, fine = (getattr(g, name) for g in n)
        exact = getattr(grip, name)
        assert abs(fine - exact) < abs(coarse - exact), name
        assert fine + (fine - coarse) / 3 == pytest.approx(exact, rel=tol.EXACT_GRIP_DISCRETE_REL), name
    assert abs(n[1].drive_force - grip.drive_force) < abs(n[0].drive_force - grip.drive_force)
    assert n[1].contact_lengths[0] == pytest.approx(grip.contact_lengths[0], rel=tol.EXACT_GRIP_DISCRETE_REL)
