"""Tier 1: the rod solver against the closed-form elastica (analytic.exact), strokes 1e-3 L to 0.6 L."""

import numpy as np
import pytest
import tolerances as tol

from leafgrip.analytic import Finger, Support, exact, solve_finger

STROKES = np.geomspace(1e-3, 0.6, 9)
CASES = {  # closed form -> (base angle, drive angle); None = pinned
    "pinned-pinned": (None, None),
    "clamped-clamped": (0.0, 0.0),
    "clamped-pinned": (None, 0.0),
}


def solve(kind, d, length=1.0, EI=1.0):
    base_angle, drive_angle = CASES[kind]
    finger = Finger(length, EI)
    return solve_finger(finger, Support(0.0, 0.0, base_angle), Support(length - d, 0.0, drive_angle))


@pytest.mark.parametrize("kind", CASES)
@pytest.mark.parametrize("d", STROKES)
def test_shape_and_forces_match_closed_form(kind, d):
    ref = exact.SOLUTIONS[kind](d)
    bend = solve(kind, d)
    s = np.linspace(0.0, 1.0, 1001)
    x, y, theta = ref.shape(s)
    st = bend.at(s)
    assert np.max(np.hypot(st.x - x, st.y - y)) < tol.POSITION
    assert np.max(np.abs(bend.drive_force - ref.drive_force)) < tol.FORCE_REL * ref.load
    assert abs(bend.max_deflection - ref.max_deflection) < tol.POSITION
    assert abs(bend.drive_moment - ref.drive_moment) < tol.MOMENT_REL * ref.load
    assert abs(bend.base_moment - ref.base_moment) < tol.MOMENT_REL * ref.load
    # The sampled arrays are the same solution as the evaluator.
    x_s, y_s, _ = ref.shape(bend.s)
    assert np.max(np.hypot(bend.x - x_s, bend.y - y_s)) < tol.POSITION


@pytest.mark.parametrize("kind", CASES)
def test_dimensional_scaling(kind):
    """Lengths scale with L, forces with EI / L^2 (a 100 mm steel strip)."""
    L, EI, d = 0.1, 210e9 * 0.01 * 0.0003**3 / 12, 0.15
    ref = exact.SOLUTIONS[kind](d * L, length=L, EI=EI)
    bend = solve(kind, d * L, length=L, EI=EI)
    assert abs(bend.max_deflection - ref.max_deflection) < tol.POSITION * L
    assert np.max(np.abs(bend.drive_force - ref.drive_force)) < tol.FORCE_REL * ref.load


@pytest.mark.parametrize(
    "kind, critical",
    [("pinned-pinned", np.pi**2), ("clamped-clamped", 4 * np.pi**2), ("clamped-pinned", 4.493409457909064**2)],
)
def test_closed_forms_approach_the_critical_load(kind, critical):
    """Small shortening: P / P_cr = 1 + O(d) and the lateral deflection ~ sqrt(d) (references.md)."""
    loads = np.array([exact.SOLUTIONS[kind](d).load for d in (1e-6, 1e-5)])
    assert np.all(np.abs(loads / critical - 1.0) < 20 * np.array([1e-6, 1e-5]))
    y1, y2 = (exact.SOLUTIONS[kind](d).max_deflection for d in (1e-6, 4e-6))
    assert y2 / y1 == pytest.approx(2.0, rel=1e-3)


def test_pinned_pinned_small_shortening_law():
    """P / P_cr ~ 1 + d/2 and y_max ~ (2/pi) sqrt(d) for the pinned-pinned elastica."""
    d = 1e-4
    ref = exact.pinned_pinned(d)
    assert ref.load / np.pi**2 - 1.0 == pytest.approx(d / 2, rel=1e-2)
    assert ref.max_deflection == pytest.approx(2 / np.pi * np.sqrt(d), rel=1e-3)


@pytest.mark.parametrize("kind", CASES)
def test_closed_form_meets_its_supports(kind):
    d = 0.3
    ref = exact.SOLUTIONS[kind](d)
    x, y, theta = ref.shape(np.array([0.0, 1.0]))
    assert abs(x[0]) < 1e-14 and abs(y[0]) < 1e-14
    assert abs(x[1] - (1 - d)) < 1e-12 and abs(y[1]) < 1e-12
    base_angle, drive_angle = CASES[kind]
    if drive_angle is not None:
        assert abs(theta[1] - drive_angle) < 1e-12
    if base_angle is not None:
        assert abs(theta[0] - base_angle) < 1e-12


def test_clamped_pinned_has_a_lateral_reaction():
    ref = exact.clamped_pinned(0.15)
    assert ref.lateral_reaction < -0.05 * ref.load
    assert exact.clamped_clamped(0.15).lateral_reaction == 0.0


def test_carlson_incomplete_integrals_match_quadrature():
    """The Carlson-form F and E (used because scipy 1.17.1's ellipeinc fails at isolated amplitudes)."""
    from scipy.integrate import quad

    m = 0.546431942622192
    for phi in (0.3, 1.8963787042515918, 5.0, -2.0):
        F = quad(lambda t: 1 / np.sqrt(1 - m * np.sin(t) ** 2), 0, phi, epsabs=1e-12, epsrel=1e-12)[0]
        E = quad(lambda t: np.sqrt(1 - m * np.sin(t) ** 2), 0, phi, epsabs=1e-12, epsrel=1e-12)[0]
        assert exact.ellipkinc(phi, m) == pytest.approx(F, abs=1e-11)
        assert exact.ellipeinc(phi, m) == pytest.approx(E, abs=1e-11)
