"""The non-rollover condition (thesis eq. 32-34) on force distributions with known answers."""

import numpy as np
import pytest

from leafgrip.analytic import ParameterError
from leafgrip.analytic.rollover import ContactLoad, non_rollover, triangle_centroid

# Base from (0, 0) to (3, 0), apex (0, 3): G = (1, 1), lever h / 3 = 1.
TRIANGLE = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]])


def uniform(a, b, total, n=301):
    """A uniform normal load of ``total`` force along the segment a -> b, pressing to its right
    (into a triangle whose vertices run counter-clockwise)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    t = (np.arange(n) + 0.5) / n
    pts = a + t[:, None] * (b - a)
    d = (b - a) / np.hypot(*(b - a))
    normal = np.array([d[1], -d[0]])  # right of the direction of travel
    return ContactLoad(pts, np.tile(-normal * total / n, (n, 1)))


def test_centroid_is_eq_32():
    assert triangle_centroid(TRIANGLE) == pytest.approx([1.0, 1.0])


def test_forces_through_the_centroid_need_no_friction():
    """Equal and opposite pushes along a line through G: no moment, the whole friction is margin."""
    base = ContactLoad([[1.0, 0.0]], [[0.0, 10.0]])  # up through G = (1, 1)
    top = ContactLoad([[1.0, 2.0]], [[0.0, -10.0]])  # down through G
    r = non_rollover(TRIANGLE, [base, top], base_load=0, mu=0.3)
    assert r.moment_about_G == pytest.approx(0.0, abs=1e-12) and r.friction_needed == pytest.approx(0.0, abs=1e-12)
    assert r.friction_available == pytest.approx(3.0) and r.margin == pytest.approx(3.0) and r.holds
    assert r.moment_balance == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("mu, holds", [(0.4, False), (0.6, True)])
def test_an_off_centre_push_needs_friction_moment_over_lever(mu, holds):
    """A uniform upward load of 10 on the base (centre of pressure x = 1.5 by eq. 34) against a point
    push of 10 down through G: the moment about G = (1, 1) is 10 * (1.5 - 1) = 5, the lever is 1, so
    a friction force of 5 is needed against 10 mu available: mu_crit = 0.5."""
    base = uniform([0.0, 0.0], [3.0, 0.0], 10.0)  # pushes up, into the triangle
    top = ContactLoad([[1.0, 2.0]], [[0.0, -10.0]])
    r = non_rollover(TRIANGLE, [base, top], base_load=0, mu=mu)
    assert r.centres_of_pressure[0] == pytest.approx([1.5, 0.0], abs=1e-12)
    assert r.moment_about_G == pytest.approx(5.0, rel=1e-12)
    assert r.lever == pytest.approx(1.0) and abs(r.friction_needed) == pytest.approx(5.0, rel=1e-12)
    assert r.friction_available == pytest.approx(10 * mu)
    assert r.holds is holds and r.margin == pytest.approx(10 * mu - 5.0, abs=1e-9)
    assert abs(r.moment_balance) == pytest.approx(max(0.0, 5.0 - 10 * mu), abs=1e-9)


def test_rollover_inputs_are_named():
    load = ContactLoad([[1.0, 0.0]], [[0.0, 1.0]])
    for kwargs, parameter in ((dict(mu=-0.1), "mu"), (dict(base_load=3), "base_load")):
        args = dict(vertices=TRIANGLE, loads=[load], base_load=0, mu=0.3) | kwargs
        with pytest.raises(ParameterError) as info:
            non_rollover(**args)
        assert info.value.parameter == parameter
    with pytest.raises(ParameterError):
        non_rollover([[0, 0], [1, 0], [2, 0]], [load], 0, 0.3)
    with pytest.raises(ParameterError):
        ContactLoad([[0.0, 0.0]], [[1.0, 2.0], [3.0, 4.0]])
