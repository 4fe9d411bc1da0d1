"""A study's runs as phase tasks (issue 15): the analytic phase and each simulation of a run are
tasks of their own; what a run reports does not depend on how its phases were run. Here with the
phases replaced by stand-ins (the orchestration, in this process: ``jobs=1`` of ``sweep``); the real
phases through worker processes and a Dask cluster are in test_validate.py."""

from dataclasses import replace
from types import SimpleNamespace

import pytest

import leafgrip.validation.phases as phases
import leafgrip.validation.run as validate
from leafgrip.analytic.errors import ConvergenceError
from leafgrip.sim.errors import SimulationError
from leafgrip.validation.results import CaseResult
from leafgrip.validation.study import load_study, makespan


@pytest.fixture
def study():
    s = load_study().only(["model2-y0.1-circle", "fig5.8-triangle"]).without_clips()
    return replace(s, cases=tuple(replace(c, preloads=c.preloads[:1]) for c in s.cases))


class Record:
    """Stand-in phases that record what they were asked and fail where told."""

    def __init__(self, monkeypatch, fail_analytic=(), fail_simulation=(), slow=()):
        self.calls = []
        self.slow = set(slow)  # cases whose N_total converges as 1 + 100 / n^2 (4% off at 160)
        self.fail_analytic, self.fail_simulation = set(fail_analytic), set(fail_simulation)
        for module in (validate, phases):  # the tasks' and run_case's
            monkeypatch.setattr(module, "analytic_phase", self.analytic)
            monkeypatch.setattr(module, "simulation_phase", self.simulate)
            monkeypatch.setattr(module, "compare_phases", self.compare)
        monkeypatch.setattr(validate, "AnalyticPhase", Phase)

    def analytic(self, case, preload, study, say=None):
        self.calls.append(("analytic", case.name))
        if case.name in self.fail_analytic:
            raise ConvergenceError("stand-in analytic", 1.0)
        return Phase(grading=f"grading of {case.name}")

    def simulate(self, case, preload, study, run, shape, grading, out_dir, say=None, detail=False):
        self.calls.append(("simulation", case.name, run.elements, grading, run.pulls))
        if (case.name, run.elements) in self.fail_simulation:
            raise SimulationError(f"stand-in simulation at {run.elements}", "finger", "none")
        force = 1.0 + (1000.0 / run.elements**2 if case.name in self.slow else 0.0)
        return SimpleNamespace(settings=SimpleNamespace(elements=run.elements), normal_force_total=force), []

    def compare(self, case, preload, study, an, conv, files, out_dir, wall_s, say=None, refinement_failure=""):
        sims = [r.settings.elements for r in conv]
        return CaseResult(
            case.name, preload, "x", shape=case.shape, object={"sims": sims, "failed": refinement_failure}
        )


class Phase:
    def __init__(self, grading):
        self.grading = grading
        self.shape = None


def run(study):
    runs = [(c, p) for c in study.cases for p in c.preloads]
    return validate._in_tasks(runs, study, None, 1, None, None)


def test_every_phase_of_every_run_is_a_task_and_the_runs_compare_them_in_order(study, monkeypatch):
    rec = Record(monkeypatch)
    results = run(study)
    plan = [r.elements for r in study.simulation_runs(study.cases[0])]
    assert plan == [40, 80, 160]
    assert sorted(c for c in rec.calls if c[0] == "analytic") == sorted(("analytic", c.name) for c in study.cases)
    assert len([c for c in rec.calls if c[0] == "simulation"]) == len(study.cases) * len(plan)
    assert [r.object["sims"] for r in results] == [plan] * len(study.cases)
    assert all(r.error is None for r in results)
    assert [r.folder for r in results] == [validate.run_folder(c.name, c.preloads[0]) for c in study.cases]


def test_a_failed_phase_fails_its_run_only_with_the_first_failure_a_run_meets(study, monkeypatch):
    circle, triangle = (c.name for c in study.cases)
    Record(monkeypatch, fail_analytic=[circle], fail_simulation=[(circle, 80), (triangle, 160), (triangle, 80)])
    results = run(study)
    assert results[0].error == "ConvergenceError: " + str(ConvergenceError("stand-in analytic", 1.0))
    assert results[1].error.startswith("SimulationError: stand-in simulation at 80")  # before the 160's
    assert all(r.folder == validate.run_folder(r.case, r.preload) for r in results)


def test_graded_meshes_simulate_after_their_analytic_phase_with_its_densities(study, monkeypatch):
    graded = replace(study, simulation=replace(study.simulation, mesh="graded"))
    rec = Record(monkeypatch, fail_analytic=[study.cases[1].name])
    results = run(graded)
    sims = [c for c in rec.calls if c[0] == "simulation"]
    assert sims and all(c[1] == study.cases[0].name and c[3] == f"grading of {c[1]}" for c in sims)
    assert rec.calls.index(sims[0]) > max(i for i, c in enumerate(rec.calls) if c[0] == "analytic")
    assert results[0].error is None and results[1].error.startswith("ConvergenceError")


def test_a_run_not_converged_enough_simulates_once_more_at_twice_its_finest(study, monkeypatch):
    """N_total 1 + 1000 / n^2: 3.9% above its limit at 160 elements, against refine_error 2%: one
    more run at 320 with both pulls (then 1.0% off), and no further (max_elements 320); the
    converged case none."""
    slow = study.cases[1].name
    rec = Record(monkeypatch, slow=[slow])
    results = run(study)
    assert (study.refine_error, study.max_elements) == (0.02, 320)
    assert [r.object["sims"] for r in results] == [[40, 80, 160], [40, 80, 160, 320]]
    assert [c for c in rec.calls if c[0] == "simulation" and c[2] == 320] == [("simulation", slow, 320, None, True)]
    one_by_one = phases.run_case(study.cases[1], study.cases[1].preloads[0], study, None)  # the same
    assert one_by_one.object["sims"] == [40, 80, 160, 320]


def test_a_failed_refinement_is_reported_and_the_run_compared_on_what_it_has(study, monkeypatch):
    slow = study.cases[1].name
    Record(monkeypatch, slow=[slow], fail_simulation=[(slow, 320)])
    results = run(study)
    one_by_one = phases.run_case(study.cases[1], study.cases[1].preloads[0], study, None)
    for r in (results[1], one_by_one):
        assert r.error is None and r.object["sims"] == [40, 80, 160]
        assert r.object["failed"].startswith("at 320 elements: SimulationError: stand-in simulation at 320")
    assert results[1].object == one_by_one.object


def test_makespan_hands_the_longest_out_first():
    tasks = [3.0, 3.0, 2.0, 2.0, 2.0]
    assert makespan(tasks, 1) == sum(tasks)
    assert makespan(tasks, 10) == max(tasks)
    assert makespan(tasks, 2) == 7.0  # longest first: 3+2+2 and 3+2 (the best split, 6, is not its)


def test_the_phase_estimates_add_up_to_the_run_estimate(study):
    for case in study.cases:
        phases = study.phase_estimates(case)
        assert len(phases) == 1 + len(study.simulation_runs(case))
        assert sum(phases) == pytest.approx(study.run_estimate(case)) and min(phases) > 0


@pytest.mark.parametrize("discrete", ["followed", "fails", "strays"])
def test_the_discrete_pull_out_replaces_a_failed_exact_one_only_where_it_is_followed_further(
    study, monkeypatch, discrete
):
    """The real analytic phase (the default circle, the discrete cross-check at 20 elements) with
    the pull-outs replaced: the exact one's solver gives up, so the discrete one is tried; where
    that fails too, or where its force strays from the exact path's by more than the F_x target
    where both were followed (a coarse grip's path), the exact curve (the more accurate) is the one
    compared and the phase says where and why the discrete one was not used."""
    import numpy as np

    from leafgrip.analytic.pullout import PulloutCurve, PulloutOutcome

    def curve(method, outcome, reason, scale=1.0):
        steps = np.array([0.0, 1e-3, 2e-3])
        return PulloutCurve(steps, scale * (steps + 1.0), steps, steps + 9.0, 0.5, outcome, reason, method, None)

    def pullout(*args, method="discrete", **kwargs):
        if method == "exact":
            return curve("exact", PulloutOutcome.SOLVER, "the exact one stalls")
        if discrete == "fails":
            return curve("discrete", PulloutOutcome.SOLVER, "the discrete one stalls")
        return curve("discrete", PulloutOutcome.JAMMED, "", 1.2 if discrete == "strays" else 1.0)

    monkeypatch.setattr(phases, "pullout", pullout)
    case = study.cases[0]
    an = phases.analytic_phase(case, case.preloads[0], replace(study, analytic_elements=(20,)))
    assert an.pull_exact.method == "exact"
    if discrete == "fails":
        assert an.pullout is an.pull_exact
        assert an.pull_discrete_failure == "after 2 mm: the discrete one stalls"
    elif discrete == "strays":
        assert an.pullout is an.pull_exact
        assert an.pull_discrete_failure.startswith("its force is +20% off the exact path's at 1 mm")
        assert "not trusted" in an.pull_discrete_failure
    else:
        assert an.pullout.method == "discrete" and an.pull_discrete_failure == ""


def test_an_out_of_plane_feedback_without_fixed_point_still_reports_the_twist_only_mechanism(monkeypatch):
    """Where holding_force_z with the shortening raises ConvergenceError, the report keeps the error
    (the metric then compares with the planar mu N) and the same pull with the twist's moment alone,
    in words marked "not compared"; where that fails too, both errors."""
    from leafgrip.validation.views import out_of_plane_line

    summary = SimpleNamespace(
        force_z=38.5,
        planar_force_z=33.5,
        rise=0.149,
        normal_force_slip=77.1,
        feedback_iterations=11,
        z_slip=1.4e-3,
        stiffness_z=2.0e6,
        max_twist=(0.084, 0.084),
        slips=[SimpleNamespace(finger=0, s=0.02, normal_force=10.0, z=1e-4, force_z=2.0)],
        section=SimpleNamespace(torsion="saint-venant", poisson=0.3),
    )
    calls = []

    def stand_in(grip, mu, shortening=True):
        calls.append(shortening)
        if shortening:
            raise ConvergenceError("the out-of-plane feedback runs away", 24.8)
        return summary

    monkeypatch.setattr(phases, "holding_force_z", stand_in)
    grip = SimpleNamespace(loaded=True)
    o = phases._out_of_plane(grip, 0.5)
    assert calls == [True, False] and "runs away" in o["error"] and "force_z" not in o
    assert o["twist_only"]["force_z"] == 38.5 and o["twist_only"]["slips"][0]["finger"] == "upper"
    line = out_of_plane_line(SimpleNamespace(out_of_plane=o))
    assert line.startswith("Out of plane: not solved (ConvergenceError: the out-of-plane feedback runs away")
    assert "Out of plane, not compared (saint-venant torsion, the twist's moment alone fed back in 11" in line

    def neither(grip, mu, shortening=True):
        raise ConvergenceError("no fixed point" if shortening else "Newton stalled", 1.0)

    monkeypatch.setattr(phases, "holding_force_z", neither)
    o = phases._out_of_plane(grip, 0.5)
    assert "twist_only" not in o and "Newton stalled" in o["twist_only_error"]
    assert "not solved either (ConvergenceError: Newton stalled" in out_of_plane_line(SimpleNamespace(out_of_plane=o))


@pytest.mark.slow  # the exact grip and two out-of-plane feedbacks: about 20 s here
def test_the_element_d_rectangle_runs_away_with_the_shortening_and_settles_on_the_twist_alone():
    """The default study's element-D rectangle (docs/validation.md): the linear feedback with the
    shortening grows without bound (each iteration raises N), with the twist's moment alone it
    settles above the planar mu N, both fingers twisting alike (the grip is symmetric)."""
    from leafgrip.analytic.grip import solve_grip
    from leafgrip.analytic.gripper import bend_lines
    from leafgrip.validation.run import ideal_shape

    case = next(c for c in load_study().cases if c.name == "model2-y0-elementD-rectangle")
    _, shape = ideal_shape(case, *bend_lines(case.config))
    grip = solve_grip(case.config, shape, case.preloads[0], case.friction, hold_pose=True, method="exact")
    o = phases._out_of_plane(grip, case.friction)
    assert "runs away" in o["error"] and "force_z" not in o
    ns = [float(v) for v in o["error"].split("N_total ")[1].split(";")[0].split(" -> ")]
    assert len(ns) >= 3 and all(b > a for a, b in zip(ns, ns[1:]))
    twist = o["twist_only"]
    assert twist["force_z"] > twist["planar_force_z"] and twist["rise"] > 0.05
    assert twist["max_twist"][0] == pytest.approx(twist["max_twist"][1], rel=1e-6)
