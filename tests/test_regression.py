"""CI regression (issue 5): golden numbers of both sides, and the analytic-simulated agreement of the
default gripper's circle grip at the simulation's converged resolution."""

import json
from pathlib import Path

import pytest
import tolerances as tol

from leafgrip.analytic import bend_lines, fit_ellipse
from leafgrip.analytic.catalogue import default_gripper
from leafgrip.analytic.grip import GripSettings, solve_grip
from leafgrip.sim import GraspObject, SimSettings, simulate_grip
from leafgrip.validation.golden import compare, golden_numbers

GOLDEN = Path(__file__).parent / "data" / "golden.json"


@pytest.mark.slow
def test_golden_numbers_have_not_drifted():
    changes = compare(golden_numbers(), json.loads(GOLDEN.read_text()), rel=tol.GOLDEN_REL)
    assert not changes, "\n".join(["drift (python scripts/regenerate_golden.py rewrites the file):"] + changes)


@pytest.mark.slow
def test_converged_simulation_agrees_with_the_analytic_grip():
    """160 elements in MuJoCo against the analytic grip extrapolated from 80 and 160 elements
    (second order): total normal force, contact length, object pose, drive force."""
    cfg = default_gripper()
    L = cfg.finger.length
    circle = fit_ellipse(*bend_lines(cfg), shape="circle").ellipse
    preload = -0.005 * L
    coarse, fine = (solve_grip(cfg, circle, preload, settings=GripSettings(elements=n)) for n in (80, 160))
    n_analytic = fine.normal_force_total + (fine.normal_force_total - coarse.normal_force_total) / 3
    contact = [f + (f - c) / 3 for c, f in zip(coarse.contact_lengths, fine.contact_lengths)]
    sim = simulate_grip(cfg, GraspObject(circle), SimSettings(elements=160), preload=preload, pulls=False)
    assert sim.normal_force_total == pytest.approx(n_analytic, rel=tol.AGREE_FORCE_REL)
    for k in (0, 1):
        assert sim.contact_lengths[k] == pytest.approx(contact[k], rel=tol.AGREE_CONTACT_REL)
    assert sim.object_pose[0] == pytest.approx(fine.object_pose[0], abs=tol.AGREE_POSE_L * L)
    assert sim.drive_force == pytest.approx(fine.drive_force, rel=tol.AGREE_DRIVE_REL)


@pytest.mark.slow
def test_converged_simulation_agrees_with_the_analytic_box_grip():
    """A box whose corners press on the lens: MuJoCo at 160 elements against the analytic grip
    extrapolated from 80 and 160 elements (measured +1.7%; object x within 2e-5 L)."""
    from test_sim_grip import _touching

    cfg = default_gripper()
    L = cfg.finger.length
    box = _touching(cfg, [[0.25, -0.1], [0.45, -0.1], [0.45, 0.1], [0.25, 0.1]])
    coarse, fine = (solve_grip(cfg, box, -0.005 * L, settings=GripSettings(elements=n)) for n in (80, 160))
    n_analytic = fine.normal_force_total + (fine.normal_force_total - coarse.normal_force_total) / 3
    sim = simulate_grip(cfg, GraspObject(box), SimSettings(elements=160), preload=-0.005 * L, pulls=False)
    assert sim.normal_force_total == pytest.approx(n_analytic, rel=tol.AGREE_FORCE_REL)
    assert sim.object_pose[0] == pytest.approx(fine.object_pose[0], abs=tol.AGREE_POSE_L * L)
    assert sim.drive_force == pytest.approx(fine.drive_force, rel=tol.AGREE_DRIVE_REL)
