"""MuJoCo's rod out of the plane against the analytic curved strip (issue 13): a quarter circle of
radius 30 mm of the default steel strip, clamped, under a tip z force."""

import pytest
import tolerances as tol

from leafgrip.analytic import ParameterError
from leafgrip.sim.strip_check import curved_strip_check


@pytest.mark.slow  # three static solves of 40, 80 and 160 elements: about 90 s here
def test_the_curved_strip_converges_to_the_analytic_compliance():
    """Too stiff at coarse spacing (the finger's 2.5 mm at 40 elements gives about half the
    compliance), converging towards second order as the spacing halves."""
    checks = [curved_strip_check(n) for n in (40, 80, 160)]
    errors = [1.0 - c.ratio for c in checks]
    assert all(e > 0 for e in errors)  # from the stiff side
    assert errors[0] / errors[1] >= tol.SIM_OUT_OF_PLANE_HALVING
    assert errors[1] / errors[2] >= tol.SIM_OUT_OF_PLANE_HALVING
    assert errors[2] <= tol.SIM_OUT_OF_PLANE_FINE


def test_bad_input_is_named():
    for kw, name in ((dict(elements=1), "elements"), (dict(elements=10, radius=-1.0), "radius")):
        with pytest.raises(ParameterError) as err:
            curved_strip_check(**kw)
        assert err.value.parameter == name
