"""The exact grip of a centred circle (issue 12's closed construction): two point contacts at small
return strokes, an arc at larger ones; admissible, its forces the stroke derivative of its energy,
independent of the rod tolerance, the load condition at zero preload, and the limit the discrete
grip converges to."""

import numpy as np
import pytest
import tolerances as tol

from leafgrip.analytic import ConvergenceError, Ellipse, Finger, GripperConfig, ParameterError
from leafgrip.analytic.centred_circle import centred_circle_grip, largest_centred_radius
from leafgrip.analytic.grip import GripSettings, solve_grip

CFG = GripperConfig("clamped-clamped", 0.0, 0.15, Finger(1.0, 1.0, thickness=0.003))
RETURN = -0.01  # the return stroke of issue 12's case, in L: an arc
SMALL_RETURN = -0.002  # two point contacts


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
    assert grip.kind == "arc"
    assert grip.pressure > 0 and grip.point_force >= 0 and grip.tension > 0
    assert grip.min_gap >= 0 and grip.contact.min_clearance >= -tol.EXACT_GRIP_GAP_L
    assert 0 < grip.contact_start < 0.5 and grip.arc_length == pytest.approx(1.0 - 2 * grip.contact_start)
    # the arc is in contact, and the geometric contact length (within delta_c) is longer than it
    assert grip.contact_lengths[0] > grip.arc_length * radius / (radius + 0.0015)
    assert grip.contact_lengths[0] == grip.contact_lengths[1]
    # the moment is continuous at the arc's start: the free piece ends with the arc's curvature
    rc = radius + 0.0015
    assert grip.pieces[0].drive_moment == pytest.approx(-1.0 / rc, rel=tol.EXACT_GRIP_REL)


@pytest.mark.parametrize("preload", [RETURN, SMALL_RETURN], ids=["arc", "points"])
def test_the_drive_force_is_the_stroke_derivative_of_the_energy(radius, preload):
    """dU/dd = -F_drive, by a Richardson-extrapolated central difference (error O(h^4))."""
    grip = centred_circle_grip(CFG, radius, preload)

    def dU(h):
        up = centred_circle_grip(CFG, radius, preload + h, contact=grip.kind)
        down = centred_circle_grip(CFG, radius, preload - h, contact=grip.kind)
        return (up.strain_energy - down.strain_energy) / (2 * h)

    h = 1e-4
    derivative = (4 * dU(h / 2) - dU(h)) / 3
    assert derivative == pytest.approx(-grip.drive_force, rel=tol.EXACT_GRIP_ENERGY_REL)


def test_a_small_return_stroke_holds_the_circle_at_two_points(radius):
    """At 0.002 L an arc's pressure would pull (said so when asked for an arc): the finger holds the
    circle at two points, tangent to it, with the middle of the finger clear of it."""
    with pytest.raises(ConvergenceError, match="tensile contact pressure"):
        centred_circle_grip(CFG, radius, SMALL_RETURN, contact="arc")
    grip = centred_circle_grip(CFG, radius, SMALL_RETURN)
    assert grip.kind == "points" and grip.arc_length == 0.0 and grip.point_force > 0
    assert grip.normal_force_total == pytest.approx(4 * grip.point_force)
    assert grip.min_gap >= 0 and grip.contact.min_clearance >= -tol.EXACT_GRIP_GAP_L
    first, second = grip.pieces
    assert first.finger.length + second.finger.length == pytest.approx(0.5)
    assert first.drive_moment == pytest.approx(float(second.at(0.0).M), abs=tol.EXACT_GRIP_REL)


def test_at_zero_preload_the_fingers_are_the_load_condition(radius):
    """The largest centred circle touches the load condition without force: the exact grip at
    preload 0 is the load condition (positions to 1e-9 L, drive force, no contact force)."""
    from leafgrip.analytic import bend_lines

    upper, lower = bend_lines(CFG)
    grip = centred_circle_grip(CFG, radius, 0.0)
    assert grip.kind == "points"
    assert abs(grip.normal_force_total) <= tol.EXACT_GRIP_ZERO_FORCE * abs(upper.drive_force[0])
    assert grip.drive_force == pytest.approx(upper.drive_force[0] + lower.drive_force[0], rel=tol.EXACT_GRIP_REL)
    offset = 0.0
    for piece in grip.pieces:
        s = np.linspace(0.0, piece.finger.length, 101)
        mine, load = piece.at(s), upper.at(s + offset)
        assert np.max(np.hypot(mine.x - load.x, mine.y - load.y)) <= tol.EXACT_GRIP_SHAPE_L
        offset += piece.finger.length


def test_halving_the_rod_tolerance_changes_nothing(grip, radius):
    finer = centred_circle_grip(CFG, radius, RETURN, tol=5e-11)
    assert finer.normal_force_total == pytest.approx(grip.normal_force_total, rel=tol.EXACT_GRIP_REL)
    assert finer.drive_force == pytest.approx(grip.drive_force, rel=tol.EXACT_GRIP_REL)


def test_bad_input_is_named(radius):
    with pytest.raises(ParameterError, match="config"):
        centred_circle_grip(GripperConfig("clamped-pinned", 0.0, 0.15, Finger(1.0, 1.0)), radius, RETURN)
    with pytest.raises(ParameterError, match="config"):
        centred_circle_grip(GripperConfig("clamped-clamped", 0.1, 0.15, Finger(1.0, 1.0)), radius, RETURN)
    with pytest.raises(ParameterError, match="radius"):
        centred_circle_grip(CFG, -1.0, RETURN)
    with pytest.raises(ParameterError, match="preload"):
        centred_circle_grip(CFG, radius, float("nan"))
    with pytest.raises(ParameterError, match="contact"):
        centred_circle_grip(CFG, radius, RETURN, contact="line")


@pytest.mark.slow
def test_the_discrete_grip_converges_to_it(grip, radius):
    """solve_grip at 40 and 80 elements closes in on the exact grip at second order: the Richardson
    estimate from both lies within EXACT_GRIP_DISCRETE_REL of it (measured: 240.37 N against
    241.58 N; the discrete values 203.89, 231.25 N)."""
    circle = Ellipse((0.5 * CFG.span, 0.0), (radius, radius))
    n = [solve_grip(CFG, circle, RETURN, settings=GripSettings(elements=k), method="discrete") for k in (40, 80)]
    for name in ("normal_force_total", "strain_energy"):
        coarse, fine = (getattr(g, name) for g in n)
        exact = getattr(grip, name)
        assert abs(fine - exact) < abs(coarse - exact), name
        assert fine + (fine - coarse) / 3 == pytest.approx(exact, rel=tol.EXACT_GRIP_DISCRETE_REL), name
    assert abs(n[1].drive_force - grip.drive_force) < abs(n[0].drive_force - grip.drive_force)
    assert n[1].contact_lengths[0] == pytest.approx(grip.contact_lengths[0], rel=tol.EXACT_GRIP_DISCRETE_REL)


@pytest.mark.slow
def test_the_contact_spreads_from_two_points_into_an_arc(radius):
    """Pressed on, the two point contacts become an arc where the arc's tension passes zero
    (between 0.0071 and 0.0072 L here): along the return stroke exactly one kind is admissible,
    first points then the arc, and N grows without a jump."""
    preloads = np.linspace(0.0, RETURN, 11)
    grips = [centred_circle_grip(CFG, radius, p) for p in preloads]
    kinds = [g.kind for g in grips]
    switch = kinds.index("arc")
    assert set(kinds[:switch]) == {"points"} and set(kinds[switch:]) == {"arc"}
    n = np.array([g.normal_force_total for g in grips])
    assert np.all(np.diff(n) > 0)
    slope = np.diff(n) / -np.diff(preloads)
    assert slope[switch - 1] <= slope[switch] * (1 + tol.EXACT_GRIP_KINK)  # no jump where the kind changes
    assert grips[switch].tension < 0.3 * grips[-1].tension  # the arc starts with little tension
