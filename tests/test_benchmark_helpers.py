"""The helpers behind the documented cross-check tables (``validation.benchmarks``): their input
checks and, on one case at coarse resolutions, that the discrete grip's extrapolation is the one
``metrics.limit`` gives and lands nearer the exact grip than its finest resolution."""

import pytest

from leafgrip.analytic.errors import ParameterError
from leafgrip.validation.benchmarks import discrete_convergence_cases, out_of_plane_profiles
from leafgrip.validation.metrics import limit


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(elements=()), "elements"),
        (dict(elements=(80, 40)), "elements"),
        (dict(elements=(40, 40)), "elements"),
        (dict(elements=(4, 40)), "elements"),
        (dict(elements=(40, 80.5)), "elements"),
        (dict(cases=("no-such-case",)), "cases"),
    ],
)
def test_discrete_convergence_cases_refuses_bad_input(kwargs, name):
    with pytest.raises(ParameterError) as err:
        discrete_convergence_cases(**kwargs)
    assert err.value.parameter == name


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(elements=(640,)), "elements"),
        (dict(pull_z_rate=-1.0), "pull_z_rate"),
        (dict(pull_z_time_limit=0.0), "pull_z_time_limit"),
        (dict(shortening="no"), "shortening"),
        (dict(case_name="no-such-case"), "case_name"),
    ],
)
def test_out_of_plane_profiles_refuses_bad_input_before_any_solve(kwargs, name):
    with pytest.raises(ParameterError) as err:
        out_of_plane_profiles(**kwargs)
    assert err.value.parameter == name


def test_discrete_convergence_extrapolates_towards_the_exact_grip():
    """The Model 1 circle at 40, 80, 160 elements (measured: N 34.51, 37.42, 38.18 N, the errors
    falling 3.86 and 3.92 times a halving; limit 38.440 N at order 1.97 against the exact 38.4407 N;
    at 20 elements, 25.78 N, the discrete grip is not yet in its asymptotic range)."""
    (row,) = discrete_convergence_cases(
        studies=("default",), elements=(40, 80, 160), jobs=1, cases=("model1-y0.1-circle",)
    )
    assert row["case"] == "model1-y0.1-circle" and row["elements"] == (40, 80, 160)
    ns = [r["N_total"] for r in row["runs"]]
    exact = row["exact"]["N_total"]
    assert ns[0] < ns[1] < ns[2] < exact  # straight elements press over less of the arc: N rises to the exact one
    value, order, steady = limit(ns, [40, 80, 160])
    assert row["N_total"] == {"limit": value, "order": order, "monotone": steady}
    assert abs(value - exact) < abs(ns[-1] - exact) / 5
