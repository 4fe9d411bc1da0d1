"""Contact surfaces of real strips: offsets of polyline centrelines, and the trimming where strips of
thickness t that share a support overlap (both fingers end at the drive point)."""

import math

import numpy as np
import pytest

from leafgrip.analytic import GripperConfig, ParameterError, bend_lines, fit_ellipse
from leafgrip.analytic.contact import Surface, finger_surfaces, trim_at_crossings
from leafgrip.analytic.finger import Finger


def test_centerline_offset_towards_the_other_finger():
    x = np.linspace(0.0, 1.0, 11)
    pts = np.column_stack([x, np.zeros_like(x)])
    other = np.column_stack([x, -np.ones_like(x)])
    surf = Surface.from_centerline(pts, x, other, thickness=0.02, refine=4)
    assert len(surf.points) == 10 * 4 + 1
    np.testing.assert_allclose(surf.points[:, 1], -0.01, atol=1e-15)
    np.testing.assert_allclose(surf.s, surf.points[:, 0], atol=1e-15)
    assert surf.arc[-1] == pytest.approx(1.0, rel=1e-12)
    with pytest.raises(ParameterError):
        Surface.from_centerline(pts, x[::-1], other, 0.02)


def test_crossing_surfaces_are_trimmed_at_the_crossings():
    x = np.linspace(0.0, 1.0, 2001)
    up = Surface.from_points(np.column_stack([x, 0.2 * np.sin(np.pi * x) - 0.005]), "upper")
    lo = Surface.from_points(np.column_stack([x, -0.2 * np.sin(np.pi * x) + 0.005]), "lower")
    tu, tl = trim_at_crossings(up, lo)
    x0 = math.asin(0.025) / math.pi
    for s in (tu, tl):
        assert s.points[0, 0] == pytest.approx(x0, abs=1e-7)
        assert s.points[-1, 0] == pytest.approx(1.0 - x0, abs=1e-7)
    np.testing.assert_allclose(tu.points[[0, -1]], tl.points[[0, -1]], atol=1e-12)
    assert np.all(tu.points[1:-1, 1] > tl.points[1:-1, 1])
    assert trim_at_crossings(tu, tl)[0].points.shape == tu.points.shape  # nothing left to trim


def test_real_strip_zone_closes_where_the_strips_meet():
    """A 0.3 mm strip pair (y0 = 0): the surfaces offset by t/2 cross near both supports; the fit
    works on the trimmed zone."""
    f = Finger.from_strip(0.1, 0.01, 0.3e-3, 2e11)
    upper, lower = bend_lines(GripperConfig("clamped-clamped", 0.0, 0.015, f))
    su, sl = finger_surfaces(upper, lower)
    assert 0.0 < su.s[0] < 0.01 and 0.09 < su.s[-1] < 0.1
    np.testing.assert_allclose(su.points[[0, -1]], sl.points[[0, -1]], atol=1e-12)
    fit = fit_ellipse(upper, lower, shape="circle")
    assert fit.contact_length > 0 and fit.min_clearance >= -fit.delta_p
