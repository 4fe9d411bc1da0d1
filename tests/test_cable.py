"""Cable fingers (issue 17): the gripper on mujoco 3.17's elasticity plugin, a second discretisation
of the same rods. The load condition against the analytic bend line and its convergence order, the
default circle's grip against the exact grip and against the flex fingers (tests/data/flex_reference.json,
``scripts/regenerate_golden.py``), a clip rendered (every generated cable model compiling and
stepping without warnings: tests/test_sim_smoke.py). They run in the mujoco 3.17 environment that .ci/run builds; under
mujoco >= 4 only the refusal of the cable fingers is tested (and, under 3.17, that of the flex ones)."""

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
import tolerances as tol
from simcases import CABLE_MUJOCO as CABLE
from simcases import L, cable_only, config, custom_config

from leafgrip.analytic import ParameterError, bend_lines
from leafgrip.analytic.catalogue import default_gripper
from leafgrip.analytic.grip import solve_grip
from leafgrip.sim import SimSettings, simulate_grip
from leafgrip.sim.model import build_model
from leafgrip.sim.report import carriage_force, centerline_error, ideal_object

FLEX_REFERENCE = Path(__file__).parent / "data" / "flex_reference.json"
PRELOAD = -0.005 * L


def cable(elements=40, **kw):
    return SimSettings(elements=elements, fingers="cable", **kw)


def test_the_backend_this_mujoco_lacks_is_refused_by_name():
    cfg = default_gripper()
    if CABLE:
        with pytest.raises(ParameterError, match=r"fingers.*mujoco >= 4\.0"):
            build_model(cfg, settings=SimSettings())
    else:
        with pytest.raises(ParameterError, match=r"fingers.*mujoco 3\.17.*mujoco==3\.17\.0"):
            build_model(cfg, settings=cable())


def test_validate_refuses_a_finger_model_this_mujoco_lacks_before_it_runs(tmp_path, capsys):
    from leafgrip.cli import main

    other = "flex" if CABLE else "cable"
    assert main(["validate", "--fingers", other, "--quick", "--out", str(tmp_path / "r")]) == 2
    assert "fingers" in capsys.readouterr().err and not (tmp_path / "r").exists()


def test_cable_settings_are_checked():
    with pytest.raises(ParameterError, match="fingers"):
        SimSettings(fingers="rope")
    with pytest.raises(ParameterError, match="mesh"):
        SimSettings(fingers="cable", mesh="graded")


def _load_errors(cfg, settings):
    result = simulate_grip(cfg, settings=settings)
    upper, lower = bend_lines(cfg)
    shape = max(centerline_error(result, upper, lower)) / L
    return result, shape, result.drive_force / carriage_force(cfg, upper, lower) - 1.0


@cable_only
@pytest.mark.slow
def test_load_condition_matches_analytic_and_converges_at_second_order():
    cfg = config("clamped-clamped", 0.05, 0.2, 17.0)
    # dt = 4 ms: the equilibrium does not depend on it (at 10-80 segments the errors agree with 1 ms's
    # to 0.5% of themselves, the settle's tolerance), and 160 segments take 2 min instead of 7
    errors = {n: _load_errors(cfg, cable(n, timestep=4e-3))[1] for n in (10, 20, 40, 80, 160)}
    assert errors[40] <= tol.CABLE_SHAPE_L
    ns = sorted(errors)
    orders = [math.log2(errors[a] / errors[b]) for a, b in zip(ns, ns[1:])]
    assert min(orders) >= tol.CABLE_CONVERGENCE_ORDER, (errors, orders)


@cable_only
@pytest.mark.slow
@pytest.mark.parametrize(
    "cfg",
    [
        config("clamped-pinned", 0.1, 0.2),
        config("clamped-clamped", 0.1, 0.15, 10.0, arrangement="transposed"),
        custom_config(),
        config("clamped-clamped", 0.0, 0.15, element="B"),
    ],
    ids=["model1", "transposed", "custom", "reinforced"],
)
def test_arrangements_and_reinforcements_match_analytic(cfg):
    _, shape, force = _load_errors(cfg, cable(40))
    assert shape <= tol.CABLE_SHAPE_L
    assert abs(force) <= tol.SIM_DRIVE_FORCE_REL


@pytest.fixture(scope="module")
def circle_grips():
    cfg = default_gripper()
    obj, _ = ideal_object(cfg, "circle")
    grips = {n: simulate_grip(cfg, obj, cable(n), preload=PRELOAD, pulls=False) for n in (40, 80)}
    return cfg, obj, grips


@cable_only
@pytest.mark.slow
def test_circle_grip_agrees_with_the_flex_fingers(circle_grips):
    flex = json.loads(FLEX_REFERENCE.read_text())
    for n, r in circle_grips[2].items():
        ref = flex[f"default-circle-{n}"]
        assert abs(r.normal_force_total / ref["normal_force_total"] - 1.0) <= tol.CABLE_FLEX_FORCE_REL
        for got, key in zip(r.contact_lengths, ("contact_length_upper", "contact_length_lower")):
            assert abs(got / ref[key] - 1.0) <= tol.CABLE_FLEX_CONTACT_REL


@cable_only
@pytest.mark.slow
def test_circle_grip_converges_to_the_exact_grip(circle_grips):
    cfg, obj, grips = circle_grips
    exact = solve_grip(cfg, obj.shape, PRELOAD, obj.friction)
    errors = {n: r.normal_force_total / exact.normal_force_total - 1.0 for n, r in grips.items()}
    assert abs(errors[80]) <= tol.CABLE_EXACT_FORCE_REL
    assert abs(errors[80]) < abs(errors[40]) / 3.0  # falls with the resolution (measured 26.8% -> 3.9%)
    for got, want in zip(grips[80].contact_lengths, exact.contact_lengths):
        assert abs(got / want - 1.0) <= tol.CABLE_EXACT_CONTACT_REL
    d = grips[80].diagnostics
    assert d["upper_drive_weld_error"] < SimSettings().max_support_error_L


@cable_only
@pytest.mark.slow
def test_cable_clip_is_rendered(tmp_path):
    render = pytest.importorskip("leafgrip.sim.render")
    from leafgrip.analytic.errors import EnvironmentProblem

    rec = render.ClipRecorder(width=320, height=180, frame_time=0.5)
    try:
        simulate_grip(default_gripper(), settings=cable(20), recorder=rec)
    except EnvironmentProblem as err:
        pytest.skip(f"no offscreen OpenGL here ({os.environ.get('MUJOCO_GL')}): {err}")
    try:
        finger = np.all(np.abs(rec.frames[-1].astype(float) - np.array([0.10, 0.12, 0.16]) * 255) < 40, axis=2)
        assert len(rec.frames) >= 3 and finger.sum() > 100
        paths = rec.write(mp4=tmp_path / "cable.mp4", png=tmp_path / "cable.png")
        assert all(p.stat().st_size > 1000 for p in paths)
    finally:
        rec.close()


@cable_only
@pytest.mark.slow
def test_validate_runs_a_study_on_cable_fingers_beside_a_flex_report(tmp_path, capsys):
    """``leafgrip validate --fingers cable``: the report says which finger model made it; with
    ``--beside`` a flex report (here one written from the flex reference's numbers) its runs are set
    beside the cable ones."""
    from leafgrip.cli import main

    out = tmp_path / "cable"
    code = main(["validate", "--fingers", "cable", "--quick", "--case", "model2-y0.1-circle", "--out", str(out)])
    assert code in (0, 1)  # a quick look may miss its targets; it must not fail
    report = json.loads((out / "report.json").read_text())
    assert report["settings"]["fingers"] == "cable"
    run = report["results"][0]
    assert run["simulation"]["elements"] == [40] and "error" not in run
    flex = json.loads(json.dumps(report))
    flex["settings"]["fingers"] = "flex"
    ref = json.loads(FLEX_REFERENCE.read_text())["default-circle-40"]
    flex["results"][0]["simulation"]["normal_force_total"] = [ref["normal_force_total"]]
    (tmp_path / "flex.json").write_text(json.dumps(flex))
    capsys.readouterr()
    code = main(
        [
            "validate",
            "--fingers",
            "cable",
            "--quick",
            "--case",
            "model2-y0.1-circle",
            "--out",
            str(out),
            "--beside",
            str(tmp_path / "flex.json"),
        ]
    )
    printed = capsys.readouterr().out
    assert "cable fingers (this report) beside flex fingers" in printed
    n = run["simulation"]["normal_force_total"][0]
    assert f"{100 * (n / ref['normal_force_total'] - 1):+.2f}%" in printed
    assert "## Finger models side by side" in (out / "summary.md").read_text()
