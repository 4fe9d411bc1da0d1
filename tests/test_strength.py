"""The strength check: E t kappa / 2 against closed forms and the yield warning."""

import math
import warnings

import numpy as np
import pytest

from leafgrip.analytic import Finger, GripperConfig, ParameterError, bend_lines
from leafgrip.analytic.strength import YieldWarning, bend_line_strength, strength_check


def test_uniform_bend_closed_form():
    f = Finger.from_strip(0.1, 0.01, 0.3e-3, 200e9)
    R = 0.05
    check = strength_check(f, [0.0, 0.1], [1 / R, 1 / R], 1.6e9)
    assert check.max_stress == pytest.approx(200e9 * 0.3e-3 / (2 * R))  # 0.6 GPa
    assert check.margin == pytest.approx(1.6e9 / 0.6e9)
    assert not check.exceeded


def test_clamp_moment_gives_the_peak_stress():
    """Clamped-clamped elastica: |M| peaks equally at the clamps and the middle; sigma = 6 M / (w t^2)
    (1.50 GPa for the 100 x 10 x 0.3 mm steel pair at d = 0.15 L, as issue 5 measured)."""
    f = Finger.from_strip(0.1, 0.01, 0.3e-3, 200e9)
    upper, _ = bend_lines(GripperConfig("clamped-clamped", 0.0, 0.015, f))
    with pytest.warns(YieldWarning, match="upper"):
        check = bend_line_strength(upper, 1.0e9, "upper")
    M = abs(upper.base_moment)
    assert check.max_stress == pytest.approx(6 * M / (0.01 * 0.3e-3**2), rel=1e-6)
    assert check.exceeded and min(abs(check.s_max - s) for s in (0.0, 0.05, 0.1)) < 1e-12
    assert check.max_stress == pytest.approx(1.50e9, rel=0.01)


def test_no_strip_no_stress():
    with pytest.raises(ParameterError, match="finger"):
        strength_check(Finger(1.0, 1.0), [0.0], [1.0], 1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        strength_check(Finger.from_strip(0.1, 0.01, 3e-4, 2e11), [0.0], [0.0], 1e9)
    with pytest.raises(ParameterError, match="yield_strength"):
        strength_check(Finger.from_strip(0.1, 0.01, 3e-4, 2e11), [0.0], [1.0], -1)
    assert math.isinf(strength_check(Finger.from_strip(0.1, 0.01, 3e-4, 2e11), np.zeros(2), np.zeros(2), 1e9).margin)
