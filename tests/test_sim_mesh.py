"""MuJoCo's rods on graded meshes (issue 15): the load condition on unequal edges converges to the
analytic bend lines at second order, and a grip whose error sits at its contacts (the element-D
rectangle on its corners) is far closer to the fine uniform answer at 40 graded elements than at
40 uniform ones."""

import numpy as np
import pytest
import tolerances as tol
from simcases import L, config

from leafgrip.analytic import bend_lines
from leafgrip.analytic.grip import solve_grip
from leafgrip.sim import SimSettings, simulate_grip
from leafgrip.sim.mesh import grip_grading
from leafgrip.sim.objects import GraspObject
from leafgrip.sim.report import centerline_error
from leafgrip.validation.run import ideal_shape
from leafgrip.validation.study import load_study

pytestmark = pytest.mark.slow


@pytest.mark.parametrize(
    "cfg",
    [config("clamped-pinned", 0.0, 0.15), config("clamped-clamped", 0.1, 0.15, 23.0, "B")],
    ids=["model1-A-y0=0", "model2-B-y0=0.1"],
)
def test_the_graded_load_condition_converges_at_second_order(cfg):
    upper, lower = bend_lines(cfg)
    errors = []
    for n in (15, 30, 60):
        result = simulate_grip(cfg, settings=SimSettings(elements=n, mesh="graded"))
        errors.append(max(centerline_error(result, upper, lower)) / L)
    order = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(order >= tol.SIM_CONVERGENCE_ORDER), (errors, order)
    assert errors[-1] <= tol.SIM_SHAPE_L


def test_a_graded_mesh_resolves_the_rectangle_s_corners():
    study = load_study(None)
    case = next(c for c in study.cases if c.shape == "rectangle")
    preload = case.preloads[0]
    cfg = case.config
    _, shape = ideal_shape(case, *bend_lines(cfg))
    exact = solve_grip(cfg, shape, preload, case.friction, hold_pose=True, method="exact")
    obj = GraspObject(shape, density=case.object_density, friction=case.friction)
    base = study.simulation_of(case)

    def normal_force(n, mesh):
        settings = SimSettings(**{**base.__dict__, "elements": n, "mesh": mesh})
        grading = grip_grading(exact) if mesh == "graded" else None
        r = simulate_grip(cfg, obj, settings, preload=preload, pulls=False, hold_pose=True, grading=grading)
        return r.normal_force_total

    fine = normal_force(160, "uniform")
    coarse, graded = normal_force(40, "uniform"), normal_force(40, "graded")
    assert abs(graded - fine) <= tol.GRADED_GAIN * abs(coarse - fine), (coarse, graded, fine)
