"""CI regression (issue 5): golden numbers of both sides, and the analytic-simulated agreement of the
default gripper's circle grip at the simulation's converged resolution."""

import json
from pathlib import Path

import pytest
import tolerances as tol

from leafgrip.analytic import bend_lines, fit_ellipse
from leafgrip.analytic.catalogue import default_gripper
from leafgrip.analytic.grip import solve_grip
from leafgrip.sim import GraspObject, SimSettings, simulate_grip
from leafgrip.validation.golden import compare, golden_numbers

GOLDEN = Path(__file__).parent / "data" / "golden.json"


@pytest.mark.slow
def test_golden_numbers_have_not_drifted():
    changes = compare(golden_numbers(), json.loads(GOLDEN.read_text()), rel=tol.GOLDEN_REL)
    assert not changes, "\n".join(["drift (python scripts/regenerate_golden.py rewrites the file):"] + changes)


@pytest.mark.slow
def test_converged_simulation_agrees_with_the_analytic_grip():
    """160 elements in MuJoCo against the exact grip: total normal force, contact length, object
    pose, drive force."""
    cfg = default_gripper()
    L = cfg.finger.length
    circle = fit_ellipse(*bend_lines(cfg), shape="circle").ellipse
    preload = -0.005 * L
    exact = solve_grip(cfg, circle, preload, method="exact")
    sim = simulate_grip(cfg, GraspObject(circle), SimSettings(elements=160), preload=preload, pulls=False)
    assert sim.normal_force_total == pytest.approx(exact.normal_force_total, rel=tol.AGREE_FORCE_REL)
    for k in (0, 1):
        assert sim.contact_lengths[k] == pytest.approx(exact.contact_lengths[k], rel=tol.AGREE_CONTACT_REL)
    assert sim.object_pose[0] == pytest.approx(exact.object_pose[0], abs=tol.AGREE_POSE_L * L)
    assert sim.drive_force == pytest.approx(exact.drive_force, rel=tol.AGREE_DRIVE_REL)


@pytest.mark.slow
def test_converged_simulation_agrees_with_the_analytic_box_grip():
    """A box whose corners press on the lens: MuJoCo at 160 elements against the exact grip."""
    from test_sim_grip import _touching

    cfg = default_gripper()
    L = cfg.finger.length
    box = _touching(cfg, [[0.25, -0.1], [0.45, -0.1], [0.45, 0.1], [0.25, 0.1]])
    exact = solve_grip(cfg, box, -0.005 * L, method="exact")
    sim = simulate_grip(cfg, GraspObject(box), SimSettings(elements=160), preload=-0.005 * L, pulls=False)
    assert sim.normal_force_total == pytest.approx(exact.normal_force_total, rel=tol.AGREE_FORCE_REL)
    assert sim.object_pose[0] == pytest.approx(exact.object_pose[0], abs=tol.AGREE_POSE_L * L)
    assert sim.drive_force == pytest.approx(exact.drive_force, rel=tol.AGREE_DRIVE_REL)
