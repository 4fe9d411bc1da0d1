"""Bad input raises a ParameterError (a ValueError) naming the parameter and the bound it broke."""

import math

import numpy as np
import pytest

from leafgrip.analytic import (
    ConvergenceError,
    Finger,
    GripperConfig,
    LowerFinger,
    ParameterError,
    Reinforcement,
    Support,
    bend_lines,
    exact,
    solve_finger,
)


def raises(parameter, bound_part, fn, *args, **kw):
    with pytest.raises(ParameterError) as info:
        fn(*args, **kw)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.parameter == parameter
    assert bound_part in err.bound
    assert parameter in str(err)
    return err


@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf])
def test_length_must_be_positive_and_finite(value):
    with pytest.raises(ParameterError) as info:
        Finger(value, 1.0)
    assert info.value.parameter == "length"


@pytest.mark.parametrize("value", [0.0, -2.0])
def test_EI_must_be_positive(value):
    raises("EI", "> 0", Finger, 1.0, value)


def test_strip_parameters_are_named():
    raises("thickness", "> 0", Finger.from_strip, 0.1, 0.01, 0.0, 210e9)
    raises("youngs_modulus", "> 0", Finger.from_strip, 0.1, 0.01, 3e-4, -1.0)
    f = Finger.from_strip(0.1, 0.01, 3e-4, 210e9)
    assert f.EI == pytest.approx(210e9 * 0.01 * 3e-4**3 / 12)


def test_reinforcement_bounds():
    raises("Reinforcement.factor", "> 0", Reinforcement, 0.1, 0.2, 0.0)
    raises("Reinforcement.start", "[0, 1)", Reinforcement, -0.1, 0.2, 2.0)
    raises("Reinforcement.end", "(0, 1]", Reinforcement, 0.1, 1.2, 2.0)
    raises("Reinforcement.end", "> start", Reinforcement, 0.5, 0.4, 2.0)


def test_overlapping_segments_are_rejected():
    err = raises(
        "reinforcements", "disjoint", Finger, 1.0, 1.0, (Reinforcement(0.1, 0.5, 2.0), Reinforcement(0.4, 0.6, 3.0))
    )
    assert "overlaps" in str(err)


def test_supports_farther_apart_than_the_length():
    raises(
        "drive",
        "closer to the base than the finger length",
        solve_finger,
        Finger(1.0, 1.0),
        Support(0, 0, 0),
        Support(1.0, 0, 0),
    )
    raises("drive", "closer to the base", solve_finger, Finger(1.0, 1.0), Support(0, 0.5, 0), Support(0.9, 0, 0))


def test_stroke_bounds():
    f = Finger(1.0, 1.0)
    raises("stroke", "< finger length", GripperConfig, "clamped-clamped", 0.0, 1.0, f)
    raises("stroke", "> 0", GripperConfig, "clamped-clamped", 0.0, 0.0, f)
    # y0 = 0.1 needs d > 1 - sqrt(0.99) = 0.005 for the supports to be closer than L.
    err = raises(
        "stroke", "supports are closer than the finger length", GripperConfig, "clamped-clamped", 0.1, 0.004, f
    )
    assert "0.00501" in str(err)
    GripperConfig("clamped-clamped", 0.1, 0.006, f)


def test_model_and_arrangement_names():
    f = Finger(1.0, 1.0)
    raises("model", "one of", GripperConfig, "clamped", 0.0, 0.1, f)
    raises("arrangement", "one of", GripperConfig, "clamped-clamped", 0.0, 0.1, f, arrangement="inverted")
    raises("phi0", "None for the clamped-pinned", GripperConfig, "clamped-pinned", 0.0, 0.1, f, phi0=0.2)
    raises("phi0", "(-pi/2, pi/2)", GripperConfig, "clamped-clamped", 0.0, 0.1, f, phi0=2.0)
    raises("lower", "LowerFinger", GripperConfig, "clamped-clamped", 0.0, 0.1, f, arrangement="custom")
    raises("branch", "+1 or -1", GripperConfig, "clamped-clamped", 0.0, 0.1, f, branch=0)
    raises("y0", ">= 0", GripperConfig, "clamped-clamped", -0.1, 0.1, f)
    raises("lower.model", "one of", LowerFinger, f, "free", 0.0)


def test_solver_arguments():
    f = Finger(1.0, 1.0)
    raises("tol", "[1e-14, 1e-2]", solve_finger, f, Support(0, 0, 0), Support(0.9, 0, 0), tol=0.5)
    raises("branch", "+1 or -1", solve_finger, f, Support(0, 0, 0), Support(0.9, 0, 0), branch=2)
    raises("s", "in [0, L", solve_finger(f, Support(0, 0, 0), Support(0.9, 0, 0)).at, 1.5)
    raises("stroke", "< length", exact.clamped_clamped, 1.0)


def test_non_convergence_raises_with_its_residual():
    """Close to full extension with the drive clamp across the chord, no equilibrium bows to the left
    of the chord: the solver says so instead of returning the other branch or a NaN."""
    cfg = GripperConfig("clamped-pinned", 0.185, 0.0176, Finger(1.0, 1.0))
    with pytest.raises(ConvergenceError) as info:
        bend_lines(cfg)
    assert np.isfinite(info.value.residual)
    assert "branch +1" in str(info.value)


def test_results_are_read_only():
    bend = solve_finger(Finger(1.0, 1.0), Support(0, 0, 0), Support(0.9, 0, 0))
    with pytest.raises(ValueError):
        bend.x[0] = 1.0
    with pytest.raises(AttributeError):
        GripperConfig("clamped-clamped", 0.0, 0.1, Finger(1.0, 1.0)).stroke = 0.2


def test_pieces_shorter_than_the_solver_resolves_are_rejected():
    raises(
        "reinforcements",
        "either 0 or >=",
        Finger,
        1.0,
        1.0,
        (Reinforcement(0.1, 0.3, 2.0), Reinforcement(0.3 + 1e-9, 0.5, 3.0)),
    )
    raises("reinforcements", "either 0 or >=", Finger, 1.0, 1.0, (Reinforcement(1e-8, 0.3, 2.0),))
    Finger(1.0, 1.0, (Reinforcement(0.0, 0.3, 2.0), Reinforcement(0.3, 1.0, 3.0)))  # touching is fine
