"""``leafgrip validate``: for each case of a study, the bend lines, the ideal object, the analytic
grip (and pull-out), the MuJoCo grip with both pull tests and a convergence study over elements,
compared against the study's targets (``validation.metrics``) into a typed ``CaseResult``; the
report folder (report.json, summary.md: ``validation.views``; plots: ``validation.plots``)
written whole or not at all (``validation.reportdir``)."""

from __future__ import annotations

import math
import os
import platform
import tempfile
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from ..analytic.errors import ConvergenceError, ParameterError
from ..analytic.strength import YieldWarning
from ..analytic.sweep import SweepState, scheduler_address, sweep
from ..sim.errors import SimulationError
from .phases import (
    AnalyticPhase,
    analytic_phase,
    compare_phases,
    failure_text,
    ideal_shape,
    refinement,
    refinement_failure,
    run_case,
    simulation_phase,
)
from .reportdir import ReportFolder
from .results import CaseResult, StudyReport
from .study import Case, SimulationRun, Study, duration_text, phase_seconds, run_folder
from .views import html_report, markdown, report_json, summary_json


def _versions() -> dict:
    import matplotlib
    import mujoco
    import scipy

    return {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "matplotlib": matplotlib.__version__,
        "mujoco": mujoco.__version__,
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
    }


def run_study(
    study: Study,
    out: str | Path | None,
    progress=None,
    force: bool = False,
    jobs: int | None = 1,
    scheduler: str | None = None,
) -> StudyReport:
    """Run every case and preload of ``study``; write the report folder ``out`` (None: no files).

    The runs are independent tasks (``analytic.sweep``): ``jobs`` worker processes on this machine
    (None: its cores; 1, the default: one after another in this process, with each run's phases
    in the progress), or the Dask cluster at ``scheduler`` (or $DASK_SCHEDULER_ADDRESS). Each task
    builds its own models and returns its result and its files, which are written here; the
    numbers do not depend on where a run ran. A run that fails (``run_one``) is recorded as failed,
    one whose worker died twice as lost; any other exception stops the study.

    Nothing is lost (``ReportFolder``): ``out`` must be new, empty or an earlier report
    (``force``: any folder or file but the current folder and those above it), checked and locked
    before anything runs; the report is built beside it and swapped in whole only when complete,
    so a failed, interrupted or killed run leaves the earlier report as it was."""
    folder = None
    if out is not None:
        if any(study.clips_of(c) for c in study.cases):
            from ..sim.render import check_renderer

            check_renderer()
        folder = ReportFolder(out, force)
        for note in folder.open():
            if progress is not None:
                progress(note)
    try:
        runs = [(case, preload) for case in study.cases for preload in case.preloads]
        if jobs == 1 and scheduler_address(scheduler) is None:
            estimates = [study.run_estimate(case) for case, _ in runs]
            results = _serial(runs, estimates, study, folder, progress)
        else:
            results = _in_tasks(runs, study, folder, jobs, scheduler, progress)
        report = StudyReport(
            study={
                "source": study.source,
                "elements": study.elements,
                "convergence_elements": list(study.convergence_elements),
                "analytic_elements": list(study.analytic_elements),
                "pullout_steps": study.pullout_steps,
                "refine_error": study.refine_error,
                "max_elements": study.max_elements,
                "quick": study.quick_look,
                "pulls": study.pulls,
                "targets": dict(study.targets.__dict__),
                "cases": [_case_inputs(c, study.clips_of(c)) for c in study.cases],
            },
            versions=_versions(),
            settings=dict(study.simulation.__dict__),
            results=tuple(results),
        )
        if folder is not None:
            (folder.build / "report.json").write_text(report_json(report))
            (folder.build / "summary.md").write_text(markdown(report))
            (folder.build / "summary.json").write_text(summary_json(report))
            build = folder.build
            (build / "report.html").write_text(
                html_report(report, lambda rel: (build / rel).read_bytes() if (build / rel).is_file() else None)
            )
            folder.commit()
        return report
    finally:
        if folder is not None:
            folder.close()


def _serial(runs, estimates, study: Study, folder, progress) -> list[CaseResult]:
    """The runs one after another in this process, each run's phases in the progress."""
    results = []
    started = time.perf_counter()
    for i, (case, preload) in enumerate(runs):
        step = None
        if progress is not None:
            done = sum(estimates[:i])
            pace = (time.perf_counter() - started) / done if i else 1.0
            left = duration_text(pace * sum(estimates[i:]))
            step = _prefixed(progress, f"[run {i + 1} of {len(runs)}, about {left} left] ")
        case_dir = None
        if folder is not None:
            case_dir = folder.build / run_folder(case.name, preload)
            case_dir.mkdir(parents=True)
        results.append(run_one(case, preload, study, case_dir, step))
    return results


def run_one(case: Case, preload: float, study: Study, out_dir: Path | None, progress=None) -> CaseResult:
    """``run_case``, its failure (a SimulationError, with the settings' hint; a ConvergenceError or
    ParameterError) recorded as a failed run rather than raised: one run's failure does not stop
    the study. Anything else is a bug or the machine's problem and stops the study (its exit status
    says which), leaving the earlier report as it was."""
    name = run_folder(case.name, preload)
    r = _recorded(lambda: run_case(case, preload, study, out_dir, progress))
    if isinstance(r, PhaseFailure):
        r = CaseResult(case.name, preload, name, error=r.error)
    return replace(r, folder=name)


@dataclass(frozen=True)
class PhaseFailure:
    """A phase that failed the way a run may fail (``run_one``): its error as the report gives it."""

    error: str


def _recorded(call: Callable[[], Any]) -> Any:
    """``call()`` at one BLAS thread, as in every worker of a sweep (the numbers do not depend on
    --jobs), its YieldWarnings silenced (they are the run's notices); a SimulationError (with the
    settings' hint), ConvergenceError or ParameterError returned as a ``PhaseFailure``."""
    try:
        with warnings.catch_warnings(), threadpool_limits(limits=1):
            warnings.simplefilter("ignore", YieldWarning)
            return call()
    except (SimulationError, ConvergenceError, ParameterError) as err:
        return PhaseFailure(failure_text(err))


@dataclass(frozen=True)
class PhaseTask:
    """One phase of a run as a task for a worker: the analytic phase (``simulation`` None) or one
    simulation (``simulation``, with the graded mesh's densities ``grading`` where the case's mesh
    is graded), of ``case`` at ``preload`` (m) in ``study``; ``files``: make its files (the clip)."""

    case: Case
    preload: float
    study: Study
    simulation: SimulationRun | None = None
    grading: Any = None
    files: bool = False


@dataclass(frozen=True)
class PhaseOutput:
    """What a phase task returns: its ``value`` (an ``AnalyticPhase``, a simulation's ``GripResult``
    or a ``PhaseFailure``), its files (name: bytes) and its wall seconds."""

    value: Any
    files: dict[str, bytes]
    wall_s: float


def _phase_task(task: PhaseTask) -> PhaseOutput:
    """A phase in a worker: the analytic phase, or a simulation of the object the analytic phase
    grips (its ideal object, found again here from the bend lines: a millisecond's work, the same
    numbers) whose files are made in a temporary folder of the worker's own (a worker on another
    host cannot write the report) and returned."""
    t0 = time.perf_counter()
    case, preload, study = task.case, task.preload, task.study
    if task.simulation is None:
        return PhaseOutput(_recorded(lambda: analytic_phase(case, preload, study)), {}, time.perf_counter() - t0)
    with tempfile.TemporaryDirectory(prefix="leafgrip-run-") as tmp:
        out_dir = Path(tmp) if task.files else None

        def simulate():
            from ..analytic.gripper import bend_lines

            _, shape = ideal_shape(case, *bend_lines(case.config))
            return simulation_phase(case, preload, study, task.simulation, shape, task.grading, out_dir)

        value = _recorded(simulate)
        files = {}
        if not isinstance(value, PhaseFailure):
            value, names = value
            files = {name: (out_dir / name).read_bytes() for name in names} if out_dir is not None else {}
    return PhaseOutput(value, files, time.perf_counter() - t0)


def _lost(task: PhaseTask, reason: str) -> PhaseOutput:
    return PhaseOutput(PhaseFailure(f"WorkerLost: {reason}"), {}, 0.0)


def _in_tasks(runs, study: Study, folder, jobs, scheduler, progress) -> list[CaseResult]:
    """The runs' phases as independent tasks (``analytic.sweep``): per run its analytic phase and
    each of its simulations; a run on graded meshes simulates after its analytic phase (its
    densities come from the analytic grip), in a second sweep; a run whose finest simulation is not
    converged enough (``refinement``) simulates once more, finer, in a further sweep (a failure of
    that simulation is reported with the run, compared on the resolutions before it). Each run is
    compared here once its phases are back (the plots written into the report), and a run with a
    failed phase is recorded with the first failure in the order ``run_case`` meets them."""
    plans = [study.simulation_runs(case, folder is not None) for case, _ in runs]
    graded = [study.simulation_of(case).mesh == "graded" for case, _ in runs]
    analytic: dict[int, PhaseOutput] = {}
    sims: dict[int, list[PhaseOutput]] = {r: [] for r in range(len(runs))}
    first = [PhaseTask(case, preload, study) for case, preload in runs]
    owners: list[int] = list(range(len(runs)))
    for r, ((case, preload), plan) in enumerate(zip(runs, plans)):
        if not graded[r]:
            first += [PhaseTask(case, preload, study, sim, files=sim.clip) for sim in plan]
            owners += [r] * len(plan)
    for r, out in zip(owners, _sweep_phases(first, study, jobs, scheduler, progress, "tasks")):
        if r not in analytic:
            analytic[r] = out
        else:
            sims[r].append(out)
    later, owners = [], []
    for r, ((case, preload), plan) in enumerate(zip(runs, plans)):
        an = analytic[r].value
        if graded[r] and isinstance(an, AnalyticPhase):
            later += [PhaseTask(case, preload, study, sim, an.grading, files=sim.clip) for sim in plan]
            owners += [r] * len(plan)
    for r, out in zip(owners, _sweep_phases(later, study, jobs, scheduler, progress, "graded-mesh simulations")):
        sims[r].append(out)
    refinement_failed: dict[int, str] = {}
    while True:
        finer, owners = [], []
        for r, (case, preload) in enumerate(runs):
            outs = [analytic[r], *sims[r]]
            if any(isinstance(o.value, PhaseFailure) for o in outs) or len(sims[r]) < len(plans[r]):
                continue
            nxt = None if r in refinement_failed else refinement(study, [o.value for o in sims[r]])
            if nxt is not None:
                finer.append(PhaseTask(case, preload, study, nxt, analytic[r].value.grading))
                owners.append(r)
        if not finer:
            break
        done = _sweep_phases(finer, study, jobs, scheduler, progress, "finer simulations")
        for r, task, out in zip(owners, finer, done):
            if isinstance(out.value, PhaseFailure):  # the run is compared on what it has
                refinement_failed[r] = refinement_failure(task.simulation, out.value.error)
            else:
                sims[r].append(out)
    results = []
    for r, (case, preload) in enumerate(runs):
        name = run_folder(case.name, preload)
        out_dir = None
        if folder is not None:  # a failed run's folder too, as run_one's
            out_dir = folder.build / name
            out_dir.mkdir(parents=True)
        mine = [analytic[r], *sims[r]]
        failed = next((o.value for o in mine if isinstance(o.value, PhaseFailure)), None)
        if failed is not None:
            results.append(CaseResult(case.name, preload, name, error=failed.error))
            continue
        files: list[str] = []
        for o in sims[r]:
            for file, data in o.files.items():
                if out_dir is not None:
                    (out_dir / file).write_bytes(data)
                    files.append(file)
        spent = sum(o.wall_s for o in mine)
        an, conv = analytic[r].value, [o.value for o in sims[r]]
        failure = refinement_failed.get(r, "")
        r_out = _recorded(lambda: compare_phases(case, preload, study, an, conv, files, out_dir, spent, None, failure))
        results.append(
            CaseResult(case.name, preload, name, error=r_out.error)
            if isinstance(r_out, PhaseFailure)
            else replace(r_out, folder=name)
        )
    return results


def _sweep_phases(tasks, study: Study, jobs, scheduler, progress, what: str) -> list[PhaseOutput]:
    """``tasks`` through ``sweep``: their outputs in order."""
    if not tasks:
        return []
    weights = [
        phase_seconds(study.analytic_elements, () if t.simulation is None else (t.simulation,), study.pulls)[
            0 if t.simulation is None else 1
        ]
        for t in tasks
    ]
    say = None if progress is None else (lambda s: progress(sweep_text(s, what)))
    return sweep(_phase_task, tasks, jobs=jobs, scheduler=scheduler, progress=say, on_lost=_lost, weights=weights)


def sweep_text(state: SweepState, what: str) -> str:
    """A sweep's progress as one line: "[3 of 27 tasks done, 2 running, 0 failed, about 12 min left]"."""
    left = "" if state.left is None else f", about {duration_text(state.left)} left"
    return f"[{state.done} of {state.total} {what} done, {state.running} running, {state.failed} failed{left}]"


def _prefixed(progress, prefix: str):
    """``progress`` with every message prefixed."""
    return lambda message: progress(prefix + message)


def _case_inputs(c: Case, clip: bool) -> dict:
    """A case's inputs in report.json: SI, and the lengths the study gives as fractions of L (keys
    ending _L) as typed."""
    cfg = c.config
    L = cfg.finger.length
    return {
        "name": c.name,
        "model": cfg.model,
        "y0": cfg.y0,
        "stroke": cfg.stroke,
        "y0_L": cfg.y0 / L,
        "stroke_L": cfg.stroke / L,
        "phi0_deg": None if cfg.phi0 is None else math.degrees(cfg.phi0),
        "arrangement": cfg.arrangement,
        "reinforcements": [[r.start, r.end, r.factor] for r in cfg.finger.reinforcements],
        "shape": c.shape,
        "pose": c.pose,
        "rectangle_grip": c.rectangle_grip,
        "lower": None
        if cfg.lower is None
        else {
            "model": cfg.lower.model,
            "y0": cfg.lower.y0,
            "y0_L": cfg.lower.y0 / L,
            "phi0_deg": None if cfg.lower.phi0 is None else math.degrees(cfg.lower.phi0),
            "reinforcements": [[r.start, r.end, r.factor] for r in cfg.lower.finger.reinforcements],
        },
        "preloads": list(c.preloads),
        "preloads_L": [p / L for p in c.preloads],
        "friction": c.friction,
        "object_density": c.object_density,
        "strip": c.strip.__dict__,
        "clip": clip,
        "circle_at": c.circle_at,
        "circle_at_L": None if c.circle_at is None else c.circle_at / L,
        "settings": None if c.simulation is None else dict(c.simulation.__dict__),
    }


__all__ = ["ideal_shape", "run_case", "run_study"]
