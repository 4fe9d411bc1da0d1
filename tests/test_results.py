"""Typed results: frozen, read-only arrays, enums, and report.json as a documented view of one typed
case result (every key it writes is in docs/report-schema.md)."""

import dataclasses
import json
import pickle
import re
from pathlib import Path

import numpy as np
import pytest

from leafgrip.analytic import (
    Arrangement,
    GripperConfig,
    Model,
    ParameterError,
    PulloutCurve,
    PulloutOutcome,
    bend_lines,
    fit_ellipse,
    solve_grip,
)
from leafgrip.analytic.catalogue import default_finger, default_gripper
from leafgrip.analytic.grip import GripSettings
from leafgrip.analytic.rollover import RolloverCheck
from leafgrip.analytic.strength import bend_line_strength
from leafgrip.sim.results import Contacts, GripResult, PullOutcome, PullTest
from leafgrip.sim.settings import SimSettings
from leafgrip.validation.results import (
    METRICS,
    REPORT_SCHEMA,
    AnalyticSide,
    CaseResult,
    DiscreteSide,
    HolderForce,
    Metric,
    SimulationSide,
    StudyReport,
)
from leafgrip.validation.views import load_beside, markdown, report_json, side_by_side, table

SCHEMA_DOC = (Path(__file__).resolve().parents[1] / "docs" / "report-schema.md").read_text()


def _pull(direction, outcome):
    t = np.linspace(0.0, 1.0, 5)
    return PullTest(
        direction,
        t,
        2.0 * t,
        1e-3 * t,
        2.0,
        outcome,
        "test",
        1.0,
        np.full(5, 4.0) if direction == "+z" else None,
        4.0 if direction == "+z" else None,
    )


def _case_result() -> CaseResult:
    curve = PulloutCurve(
        np.array([0.0, 1e-3]),
        np.array([1.0, 2.0]),
        np.zeros(2),
        np.full(2, 4.0),
        0.5,
        PulloutOutcome.BASE,
        "the object reached the base supports",
    )
    side = dict(
        normal_force_total=(4.0, 4.1),
        normal_force_extrapolated=4.13,
        order=2.0,
        contact_lengths=((0.01, 0.01), (0.011, 0.011)),
        contact_lengths_extrapolated=(0.0113, 0.0113),
        drive_force=(-30.0, -30.1),
        object_pose=((0.04, 0.0, 0.0), (0.04, 0.0, 0.0)),
        holding_force_z=2.06,
    )
    cfg = default_gripper()
    upper, _ = bend_lines(cfg)
    metric = Metric(0.01, 0.05, True, "sim 40 vs analytic 40", details={"sim": 1.0, "analytic": 0.99})
    return CaseResult(
        case="synthetic",
        preload=-5e-4,
        folder="synthetic/preload-m0.5000mm",
        shape="triangle",
        pose="held",
        friction=0.5,
        strip="steel",
        object={"fit_contact_length": 0.02, "vertices": [[0, 0], [1, 0], [0, 1]]},
        analytic=AnalyticSide(
            out_of_plane={
                "force_z": 2.1012,
                "planar_force_z": 2.06,
                "rise": 0.02,
                "normal_force_slip": 4.2024,
                "feedback_iterations": 3,
                "z_slip": 5e-5,
                "stiffness_z": 2e5,
                "max_twist": [0.007, 0.007],
                "slips": [{"finger": "upper", "s": 0.03, "normal_force": 2.1, "z": 1e-5, "force_z": 1.0}],
                "torsion": "saint-venant",
                "poisson": 0.3,
            },
            normal_force_total=4.12,
            contact_lengths=(0.0112, 0.0112),
            drive_force=-30.05,
            object_pose=(0.04, 0.0, 0.0),
            holding_force_z=2.06,
            contacts=(
                {
                    "finger": "upper",
                    "kind": "arc",
                    "feature": "ellipse",
                    "s_start": 0.03,
                    "s_end": 0.04,
                    "normal_force": 2.1,
                },
                {
                    "finger": "lower",
                    "kind": "point",
                    "feature": "side 1",
                    "s_start": 0.03,
                    "s_end": 0.03,
                    "normal_force": 2.0,
                },
            ),
            admissibility={"min_gap": 0.0, "newton_residual": 1e-13, "contact_sets": 3, "stable": True},
            discrete=DiscreteSide(elements=(40, 80), **side, kkt_residual=(1e-9, 1e-9)),
            reference="exact",
            pullout=curve,
        ),
        simulation=SimulationSide(
            elements=(40, 80),
            **side,
            reported_elements=40,
            holding_force_z_reported=2.0,
            pullout_force_x=2.0,
            pull_z=_pull("+z", PullOutcome.SLID),
            pull_x=_pull("-x", PullOutcome.STILL_HELD),
            diagnostics={"steps": 10},
        ),
        drive_force_cross_check={"analytic": -30.0, "simulation": -30.1, "rel": 0.003},
        strength={"load_upper": bend_line_strength(upper, 2e9)},
        metrics={name: metric for name in METRICS},
        holder=HolderForce((1.0, 0.0, 0.0), (1.1, 0.0, 0.0), 0.25, 0.27),
        rollover=(RolloverCheck(np.zeros(2), 0.0, 0.01, 0.2, 1.2, 1.0, 0.0, [], True), None),
        files=("grip.png",),
        wall_s=1.0,
    )


def _json_keys(value, prefix=""):
    """Every key of a JSON object, recursively (lists of objects looked into)."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield k
            yield from _json_keys(v)
    elif isinstance(value, list):
        for v in value:
            yield from _json_keys(v)


def test_every_key_report_json_writes_is_documented():
    report = StudyReport(
        {"source": "synthetic", "targets": {}, "cases": []},
        {"python": "3"},
        {"elements": 40},
        (_case_result(), CaseResult("broken", -5e-4, "broken/x", error="ConvergenceError: no")),
    )
    data = json.loads(report_json(report))
    assert data["schema"] == REPORT_SCHEMA and data["pass"] is False
    documented = set(re.findall(r"`([a-z_A-Z0-9]+)`", SCHEMA_DOC))
    skip = {"steps", "python", "elements", "source", "targets", "cases", "fit_contact_length"}  # the test's inputs
    missing = {k for k in _json_keys(data) if k not in documented} - skip
    assert not missing, f"report.json keys not in docs/report-schema.md: {sorted(missing)}"


def test_table_summary_and_json_are_views_of_the_same_result():
    r = _case_result()
    report = StudyReport({"source": "synthetic"}, {}, {}, (r,))
    rows = table(report.results)
    assert rows[2].startswith("synthetic") and rows[2].rstrip().endswith("yes")
    assert "non-rollover (thesis eq. 33): analytic margin +1 N (holds)" in "\n".join(rows)
    md = markdown(report)
    assert "| holding_force_z | +1.00% | 5% | yes |" in md and "grip.png" in md
    data = json.loads(report_json(report))["results"][0]
    assert data["metrics"]["holding_force_z"] == {
        "value": 0.01,
        "target": 0.05,
        "pass": True,
        "at": "sim 40 vs analytic 40",
        "sim": 1.0,
        "analytic": 0.99,
    }
    assert data["simulation"]["pull_x"]["outcome"] == "still held" and data["analytic"]["pullout"]["outcome"] == "base"


def test_a_pull_out_compared_after_both_analytic_pull_outs_stopped_says_so():
    r = _case_result()
    analytic = dataclasses.replace(r.analytic, pullout_discrete_failure="after 3 mm: the LSQ subproblem")
    notices = dataclasses.replace(r, analytic=analytic).notices
    assert any("was not used" in n and "after 3 mm: the LSQ subproblem" in n for n in notices)
    assert not any("was not used" in n for n in r.notices)


def test_another_finger_model_s_report_is_set_beside_this_one(tmp_path):
    """``--beside``: the runs of both reports at their finest common resolution, this / other - 1."""
    r = _case_result()
    failed = CaseResult("only-here", -5e-4, "x", error="e")
    cable = StudyReport({"source": "synthetic"}, {}, {"fingers": "cable"}, (r, failed))
    flex = json.loads(report_json(StudyReport({"source": "flex study"}, {}, {"fingers": "flex"}, (r,))))
    sim = flex["results"][0]["simulation"]
    sim["normal_force_total"] = [v / 1.02 for v in sim["normal_force_total"]]  # so cable reads +2.00%
    sim["contact_lengths"][1] = [v / 0.99 for v in sim["contact_lengths"][1]]
    (tmp_path / "report.json").write_text(json.dumps(flex))
    rows = side_by_side(cable, load_beside(tmp_path))
    assert rows[0] == "cable fingers (this report) beside flex fingers (flex study)"
    row = next(line for line in rows if line.startswith(r.case))
    assert row.split()[2:9] == ["80", "4.1", "4.02", "+2.00%", "-1.00%", "-1.00%", "+0.00%"]
    assert any(line.startswith("only-here") and "not in both" in line for line in rows)
    assert "## Finger models side by side" in markdown(cable, load_beside(tmp_path / "report.json"))
    for bad, match in ((tmp_path / "none", "report folder"), (tmp_path / "report.json", "schema")):
        if bad.name == "report.json":
            bad.write_text(json.dumps({"schema": "other/0"}))
        with pytest.raises(ParameterError, match=f"--beside.*{match}"):
            load_beside(bad)


def test_results_are_frozen_and_their_arrays_read_only():
    r = _case_result()
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.preload = 0.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        r.metrics["shape_L"] = None  # type: ignore[index]
    with pytest.raises(ValueError, match="read-only"):
        r.simulation.pull_z.force[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        r.analytic.pullout.displacement[0] = 1.0
    c = Contacts(
        np.zeros(1, dtype=int), np.zeros(1), np.zeros((1, 3)), np.zeros((1, 3)), np.ones(1), np.zeros(1), np.zeros(1)
    )
    line = np.zeros((3, 2))
    g = GripResult(
        default_gripper(),
        SimSettings(),
        0.0,
        0.015,
        (line, line),
        (np.zeros(3), np.zeros(3)),
        -30.0,
        c,
        diagnostics={"steps": 1},
    )
    with pytest.raises(ValueError, match="read-only"):
        g.centerlines[0][0, 0] = 1.0
    line[0, 0] = 1.0  # whoever made the array keeps a writeable one
    with pytest.raises(TypeError):
        g.diagnostics["steps"] = 2  # type: ignore[index]
    assert g.contact_length == 0.0 and g.holding_force_z is None  # no object, no contact, no pull
    back = pickle.loads(pickle.dumps(r))  # as a result comes back from a worker (leafgrip.sweep)
    with pytest.raises(ValueError, match="read-only"):
        back.simulation.pull_z.force[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        back.analytic.pullout.displacement[0] = 1.0
    with pytest.raises(TypeError):
        pickle.loads(pickle.dumps(g)).diagnostics["steps"] = 2  # type: ignore[index]
    assert np.array_equal(back.simulation.pull_z.force, r.simulation.pull_z.force)


def test_analytic_results_hold_their_contact_measure_and_are_frozen():
    cfg = default_gripper()
    upper, lower = bend_lines(cfg)
    fit = fit_ellipse(upper, lower, shape="circle")
    assert fit.contact_length == fit.contact.contact_length and fit.delta_c == fit.contact.delta_c
    grip = solve_grip(cfg, fit.ellipse, -5e-4, settings=GripSettings(elements=20), method="discrete")
    assert grip.contact_lengths == grip.contact.contact_lengths
    with pytest.raises(ValueError, match="read-only"):
        grip.fingers[0].points[0, 0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        grip.normal_force_total = 0.0  # type: ignore[misc]


def test_models_and_arrangements_are_enums_that_read_as_their_text():
    cfg = GripperConfig("clamped-pinned", 0.01, 0.015, default_finger())
    assert cfg.model is Model.CLAMPED_PINNED and cfg.model == "clamped-pinned" and f"{cfg.model}" == "clamped-pinned"
    assert cfg.arrangement is Arrangement.SYMMETRIC and json.dumps(cfg.arrangement) == '"symmetric"'
    with pytest.raises(ParameterError, match="arrangement.*one of \\('symmetric', 'transposed', 'custom'\\)"):
        GripperConfig("clamped-pinned", 0.01, 0.015, default_finger(), arrangement="mirrored")
    with pytest.raises(ParameterError, match="model"):
        GripperConfig("pinned", 0.01, 0.015, default_finger())


def test_outcomes_say_whether_the_object_left():
    assert {o for o in PullOutcome if o.left_grip} == {
        PullOutcome.SLID,
        PullOutcome.STICK_SLIP,
        PullOutcome.PASSED_BASE,
        PullOutcome.RELEASED,
    }
    assert {o for o in PulloutOutcome if o.came_out} == {PulloutOutcome.PATH_END, PulloutOutcome.RELEASED}
    assert {o for o in PulloutOutcome if o.jammed} == {PulloutOutcome.BASE, PulloutOutcome.JUMP, PulloutOutcome.JAMMED}
    with pytest.raises(ValueError):
        PulloutCurve(np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1), 0.5, "gave up")


def test_pull_out_peaks_are_compared_before_the_strip_yields():
    """A released object whose analytic path reaches the yield curvature at its third step: the
    peaks and the curves are compared only before that displacement, and the metric says where."""
    from types import SimpleNamespace

    from leafgrip.analytic.pullout import PulloutCurve
    from leafgrip.sim.results import PullOutcome
    from leafgrip.validation.metrics import pullout_metric
    from leafgrip.validation.study import Targets

    u = np.array([0.0, 1e-4, 2e-4, 3e-4, 4e-4])
    curve = PulloutCurve(
        u, np.array([1.0, 0.9, 5.0, 0.5, 0.0]), np.zeros(5), np.full(5, 10.0), 0.5, "released",
        max_curvature=np.array([1.0, 2.0, 3.0, 2.0, 1.0]),
    )  # fmt: skip
    sim = SimpleNamespace(
        pull_x=SimpleNamespace(
            left_grip=True,
            criterion="peak (released)",
            outcome=PullOutcome.RELEASED,
            displacement=u,
            force=np.array([1.05, 0.99, 9.0, 0.4, 0.0]),
        ),
        pullout_force_x=9.0,
    )
    m = pullout_metric(sim, curve, 5.0, Targets(), "sim vs exact", yield_curvature=3.0)
    assert m.details["yield_displacement"] == pytest.approx(2e-4)
    assert (m.details["sim"], m.details["analytic"]) == (1.05, 1.0)  # not the 9 and 5 past yield
    assert m.value == pytest.approx(0.05) and m.passed
    assert m.details["curves"]["displacement"] == [1e-4]
    whole = pullout_metric(sim, curve, 5.0, Targets(), "sim vs exact")  # no yield: the whole path
    assert whole.value == pytest.approx(9.0 / 5.0 - 1.0) and not whole.passed


def test_an_analytic_jam_agrees_with_a_simulation_that_keeps_the_object():
    """An analytic pull-out that jammed (its force passed JAM_FORCE N_total) agrees in kind with a
    simulated pull that still holds the object at its end, with no F_x to compare and the curves
    at equal displacement in the note; it disagrees with one that lets the object out."""
    from types import SimpleNamespace

    from leafgrip.analytic.pullout import PulloutCurve, PulloutOutcome
    from leafgrip.sim.results import PullOutcome
    from leafgrip.validation.metrics import pullout_metric
    from leafgrip.validation.study import Targets

    u = np.array([0.0, 1e-3, 2e-3, 2.5e-3])
    curve = PulloutCurve(
        u, np.array([1.0, 2.0, 5.0, 10.5]), np.zeros(4), np.full(4, 1.0), 0.5, PulloutOutcome.JAMMED, "jammed",
    )  # fmt: skip

    def simulated(outcome):
        return SimpleNamespace(
            pull_x=SimpleNamespace(
                left_grip=outcome.left_grip,
                criterion=str(outcome),
                outcome=outcome,
                displacement=np.linspace(0.0, 3e-3, 7),
                force=np.linspace(0.0, 12.0, 7),
            ),
            pullout_force_x=12.0,
        )

    held = pullout_metric(simulated(PullOutcome.STILL_HELD), curve, 1.0, Targets(), "x")
    assert held.passed and held.value is None and "the analytic pull jams" in held.note
    assert held.details["curves"]["displacement"] == [1e-3, 2e-3, 2.5e-3]
    assert held.details["curves"]["rel"][-1] == pytest.approx(10.0 / 10.5 - 1.0)
    out = pullout_metric(simulated(PullOutcome.RELEASED), curve, 1.0, Targets(), "x")
    assert not out.passed and "one solver lets the object out" in out.note


def test_a_solver_failure_past_the_yield_step_is_outside_the_compared_range():
    """An analytic path whose solver gave up only after it bent the strip to its yield strength was
    followed over the whole compared range: it agrees with a simulation that keeps the object up to
    that displacement, and disagrees with one that lets it out before; the same failure before the
    yield step is a miss whatever the simulation does. A path past yield from its first step (the
    sliding friction building up at the grip's pose) has nothing to compare where the grip itself
    is within the strength, and is compared whole, as an elastic strip, where the grip is not."""
    from types import SimpleNamespace

    from leafgrip.analytic.pullout import PulloutCurve
    from leafgrip.sim.results import PullOutcome
    from leafgrip.validation.metrics import pullout_metric
    from leafgrip.validation.study import Targets

    u = np.array([0.0, 1e-4, 2e-4])

    def analytic(curvature):
        return PulloutCurve(
            u, np.array([1.0, 2.0, 4.0]), np.zeros(3), np.full(3, 10.0), 0.5, "solver", "Newton stalled",
            max_curvature=np.array(curvature),
        )  # fmt: skip

    def simulated(outcome, until):
        return SimpleNamespace(
            pull_x=SimpleNamespace(
                left_grip=outcome.left_grip,
                criterion=str(outcome),
                outcome=outcome,
                displacement=np.linspace(0.0, until, 5),
                force=np.linspace(1.0, 3.0, 5),
            ),
            pullout_force_x=3.0,
        )

    yields = analytic([1.0, 3.0, 4.0])  # the strip yields at the second step, 1e-4
    held = pullout_metric(simulated(PullOutcome.STILL_HELD, 5e-3), yields, 5.0, Targets(), "x", yield_curvature=3.0)
    assert held.passed and held.value is None and "bounded by the strip's strength" in held.note
    late = pullout_metric(simulated(PullOutcome.RELEASED, 5e-3), yields, 5.0, Targets(), "x", yield_curvature=3.0)
    assert late.passed  # it comes out only past the yield displacement
    early = pullout_metric(simulated(PullOutcome.RELEASED, 5e-5), yields, 5.0, Targets(), "x", yield_curvature=3.0)
    assert not early.passed and "comes out before the strip yields" in early.note
    elastic = analytic([1.0, 2.0, 2.5])  # the solver gave up before any yield: a miss
    failed = pullout_metric(simulated(PullOutcome.STILL_HELD, 5e-3), elastic, 5.0, Targets(), "x", yield_curvature=3.0)
    assert not failed.passed and "the analytic pull-out failed" in failed.note
    at_once = analytic([3.5, 4.0, 5.0])  # past yield from the first step, the friction on at the grip's pose
    held = simulated(PullOutcome.STILL_HELD, 5e-3)
    building = pullout_metric(held, at_once, 5.0, Targets(), "x", yield_curvature=3.0)
    assert building.passed and building.value is None and "before the object moves" in building.note
    assert building.details["yield_displacement"] == 0.0
    whole = pullout_metric(held, at_once, 5.0, Targets(), "x", yield_curvature=3.0, grip_yields=True)
    assert not whole.passed and "the grip itself bends the strip past its yield strength" in whole.note
    # a grip past yield is compared whole even where the pulled path (a coarse discrete grip, whose
    # curvature at a clamp is lower) reaches the yield curvature only later
    later = pullout_metric(held, yields, 5.0, Targets(), "x", yield_curvature=3.0, grip_yields=True)
    assert not later.passed and later.details["yield_displacement"] is None
