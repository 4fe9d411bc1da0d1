"""The simulated load condition against the analytic bend lines (issue 4): accuracy at 40 elements,
second-order convergence, and a static answer that speed-up options and the start do not move."""

import numpy as np
import pytest
import tolerances as tol
from simcases import L, config, custom_config

from leafgrip.analytic import bend_lines
from leafgrip.sim import SimSettings, simulate_grip
from leafgrip.sim.report import carriage_force, centerline_error

pytestmark = pytest.mark.slow  # every test runs MuJoCo to a settled load condition (5-10 s each)


def _errors(cfg, settings=SimSettings()):
    result = simulate_grip(cfg, settings=settings)
    upper, lower = bend_lines(cfg)
    shape = max(centerline_error(result, upper, lower)) / L
    force = result.drive_force / carriage_force(cfg, upper, lower) - 1.0
    return result, shape, force


# Every model at every offset and stroke; the element alternates so that each (stroke, element) and
# (offset, element) pair occurs (12 runs; the full product of 24 took 220 s of the slow tier).
LOAD_CASES = [
    (y0, stroke, element)
    for y0, elements in ((0.0, "ABA"), (0.1, "BAB"))
    for stroke, element in zip((0.05, 0.15, 0.25), elements)
]


@pytest.mark.parametrize("y0, stroke, element", LOAD_CASES)
@pytest.mark.parametrize("model", ["clamped-pinned", "clamped-clamped"])
def test_load_condition_matches_analytic(model, y0, stroke, element):
    result, shape, force = _errors(config(model, y0, stroke, element=element))
    assert shape <= tol.SIM_SHAPE_L
    assert abs(force) <= tol.SIM_DRIVE_FORCE_REL
    d = result.diagnostics
    assert d["max_penetration"] == 0.0
    assert max(d["upper_edge_strain"], d["lower_edge_strain"]) < SimSettings().max_edge_strain


@pytest.mark.parametrize(
    "cfg",
    [
        config("clamped-clamped", 0.1, 0.15, 23.0),
        config("clamped-pinned", 0.1, 0.2),
        config("clamped-clamped", 0.1, 0.15, 10.0, arrangement="transposed"),
        custom_config(),
    ],
    ids=["model2-phi23", "model1", "transposed", "custom"],
)
def test_arrangements_match_analytic(cfg):
    _, shape, force = _errors(cfg)
    assert shape <= tol.SIM_SHAPE_L
    assert abs(force) <= tol.SIM_DRIVE_FORCE_REL


@pytest.mark.slow
@pytest.mark.parametrize(
    "cfg",
    [config("clamped-pinned", 0.0, 0.15), config("clamped-clamped", 0.1, 0.15, 23.0, "B")],
    ids=["model1-A-y0=0", "model2-B-y0=0.1"],
)
def test_refinement_converges_at_second_order(cfg):
    elements = [10, 20, 40, 80, 160]
    shape, force = [], []
    for n in elements:
        _, e, f = _errors(cfg, SimSettings(elements=n))
        shape.append(e)
        force.append(abs(f))
    order = np.log2(np.array(shape[:-1]) / np.array(shape[1:]))
    assert np.all(np.diff(shape) < 0), shape
    assert np.all(order >= tol.SIM_CONVERGENCE_ORDER), order
    assert np.all(np.diff(force) < 0), force


@pytest.fixture(scope="module")
def reference():
    cfg = config("clamped-clamped", 0.1, 0.15, 23.0)
    return cfg, simulate_grip(cfg)


@pytest.mark.parametrize(
    "option",
    [
        {"mass_scale": 1e4},
        {"drag": 5.0},
        {"drag": 30.0},
        {"timestep": 5e-4},
        {"start_fraction": 0.2},
        {"start_fraction": 0.9},
        {"settle_speed_L": 1e-6},
    ],
    ids=lambda o: "-".join(f"{k}={v:g}" for k, v in o.items()),
)
def test_static_answer_does_not_depend_on_speedups_or_start(reference, option):
    cfg, ref = reference
    other = simulate_grip(cfg, settings=SimSettings(**option))
    moved = max(np.max(np.hypot(*(a - b).T)) for a, b in zip(other.centerlines, ref.centerlines)) / L
    assert moved <= tol.SIM_STATIC_SHAPE_L
    assert abs(other.drive_force / ref.drive_force - 1.0) <= tol.SIM_STATIC_FORCE_REL


def test_deterministic(reference):
    cfg, ref = reference
    again = simulate_grip(cfg)
    for a, b in zip(again.centerlines, ref.centerlines):
        np.testing.assert_array_equal(a, b)
    assert again.drive_force == ref.drive_force


def test_symmetric_fingers_are_mirror_images(reference):
    _, ref = reference
    upper, lower = ref.centerlines
    np.testing.assert_allclose(lower * [1, -1], upper, rtol=0, atol=tol.SIM_MIRROR_L * L)


def test_centerline_runs_from_base_to_drive(reference):
    cfg, ref = reference
    upper, _ = ref.centerlines
    s = ref.arc_lengths[0]
    assert s[0] == 0.0 and s[-1] == pytest.approx(L, rel=1e-12)
    np.testing.assert_allclose(upper[0], [0.0, cfg.y0], atol=1e-9)
    np.testing.assert_allclose(upper[-1], [L - cfg.stroke, 0.0], atol=1e-9)
    assert ref.stroke == pytest.approx(cfg.stroke, abs=1e-9)
