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

from ..analytic.contact import Ellipse
from ..analytic.errors import ConvergenceError, ParameterError
from ..analytic.gripper import bend_lines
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
    beside: dict | None = None,
) -> StudyReport:
    """Run every case and preload of ``study``; write the report folder ``out`` (None: no files);
    ``beside``: another report's report.json (``views.load_beside``; another finger model's) whose
    runs summary.md sets beside these (``views.side_by_side``).

    The runs' phases (``validation.phases``: the analytic phase and each simulation) are
    independent tasks (``analytic.sweep``, ``_in_tasks``): ``jobs`` worker processes on this
    machine (None: its cores; 1, the default: the runs one after another in this process, with each
    run's phases in the progress), or the Dask cluster at ``scheduler`` (or
    $DASK_SCHEDULER_ADDRESS). Each task builds its own models and returns its result and its files,
    which are written here; the numbers do not depend on where a phase ran. A run that fails
    (``run_one``) is recorded as failed, one whose worker died twice as lost; any other exception
    stops the study.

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
            (folder.build / "summary.md").write_text(markdown(report, beside))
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
    grips (its ideal object, found again here from the bend lines and the fit: well under a second,
    the same numbers) whose files are made in a temporary folder of the worker's own (a worker on another
    host cannot write the report) and returned."""
    t0 = time.perf_counter()
    case, preload, study = task.case, task.preload, task.study
    if task.simulation is None:
        return PhaseOutput(_recorded(lambda: analytic_phase(case, preload, study)), {}, time.perf_counter() - t0)
    with tempfile.TemporaryDirectory(prefix="leafgrip-run-") as tmp:
        out_dir = Path(tmp) if task.files else None

        def simulate():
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
    """The runs' phases as tasks of one sweep (``analytic.sweep``): per run its analytic phase and
    each of its simulations; a run on graded meshes simulates once its analytic phase is back (its
    densities come from the analytic grip), and a run whose finest simulation is not converged
    enough (``refinement``) simulates once more, finer, once its simulations are back (a failure of
    that simulation is reported with the run, compared on the resolutions before it). Each run is
    compared here once its phases are back (the plots written into the report), and a run with a
    failed phase is recorded with the first failure in the order ``run_case`` meets them."""
    book = _RunBook(runs, study, folder is not None)
    say = None if progress is None else (lambda s: progress(sweep_text(s, "tasks")))
    first = book.first_tasks()
    weights = [book.weight(t) for t in first]
    sweep(_phase_task, first, jobs, scheduler, progress=say, on_lost=_lost, weights=weights, then=book.then)
    results = []
    for r, (case, preload) in enumerate(runs):
        name = run_folder(case.name, preload)
        out_dir = None
        if folder is not None:  # a failed run's folder too, as run_one's
            out_dir = folder.build / name
            out_dir.mkdir(parents=True)
        sims = [book.sims[r][j] for j in sorted(book.sims[r])]
        mine = [book.analytic[r], *sims]
        failed = next((o.value for o in mine if isinstance(o.value, PhaseFailure)), None)
        if failed is not None:
            results.append(CaseResult(case.name, preload, name, error=failed.error))
            continue
        files: list[str] = []
        for o in sims:
            for file, data in o.files.items():
                if out_dir is not None:
                    (out_dir / file).write_bytes(data)
                    files.append(file)
        spent = sum(o.wall_s for o in mine)
        an, conv = book.analytic[r].value, [o.value for o in sims]
        failure = book.refinement_failed.get(r, "")
        r_out = _recorded(lambda: compare_phases(case, preload, study, an, conv, files, out_dir, spent, None, failure))
        results.append(
            CaseResult(case.name, preload, name, error=r_out.error)
            if isinstance(r_out, PhaseFailure)
            else replace(r_out, folder=name)
        )
    return results


class _RunBook:
    """Which task of a study's sweep is which phase of which run, what has come back, and the tasks
    each result makes possible (``then``, called by ``sweep`` as each task finishes)."""

    def __init__(self, runs, study: Study, files: bool):
        self.runs, self.study = runs, study
        self.plans = [study.simulation_runs(case, files) for case, _ in runs]
        self.graded = [study.simulation_of(case).mesh == "graded" for case, _ in runs]
        self.tasks: list[PhaseTask] = []
        self.owners: list[tuple[int, int | None]] = []  # by task: (run, simulation slot; None: analytic)
        self.analytic: dict[int, PhaseOutput] = {}
        self.sims: dict[int, dict[int, PhaseOutput]] = {r: {} for r in range(len(runs))}
        self.expected = [0] * len(runs)  # simulations handed out, per run
        self.received = [0] * len(runs)  # simulations back (a failed refinement too)
        self.refinement_failed: dict[int, str] = {}

    def weight(self, task: PhaseTask) -> float:
        """The task's estimated seconds (``phase_seconds``)."""
        sims = () if task.simulation is None else (task.simulation,)
        fingers = self.study.simulation_of(task.case).fingers
        return phase_seconds(self.study.analytic_elements, sims, self.study.pulls, fingers)[
            0 if task.simulation is None else 1
        ]

    def _simulate(self, r: int, sim: SimulationRun, grading=None) -> PhaseTask:
        case, preload = self.runs[r]
        task = PhaseTask(case, preload, self.study, sim, grading, files=sim.clip)
        self.tasks.append(task)
        self.owners.append((r, self.expected[r]))
        self.expected[r] += 1
        return task

    def first_tasks(self) -> list[PhaseTask]:
        """Every run's analytic phase, and the simulations of the runs on uniform meshes."""
        out = []
        for r, (case, preload) in enumerate(self.runs):
            out.append(PhaseTask(case, preload, self.study))
            self.tasks.append(out[-1])
            self.owners.append((r, None))
        for r, plan in enumerate(self.plans):
            if not self.graded[r]:
                out += [self._simulate(r, sim) for sim in plan]
        return out

    def then(self, index: int, out: PhaseOutput) -> list[tuple[PhaseTask, float]]:
        """Record task ``index``'s output; the tasks it makes possible, with their weights: a graded
        run's simulations after its analytic phase, a refinement once a run's simulations are back
        (a graded run's: and its analytic phase)."""
        r, slot = self.owners[index]
        new = []
        if slot is None:
            self.analytic[r] = out
            if self.graded[r] and isinstance(out.value, AnalyticPhase):
                new = [self._simulate(r, sim, out.value.grading) for sim in self.plans[r]]
        else:
            self.received[r] += 1
            if slot >= len(self.plans[r]) and isinstance(out.value, PhaseFailure):  # the run keeps what it has
                self.refinement_failed[r] = refinement_failure(self.tasks[index].simulation, out.value.error)
            else:
                self.sims[r][slot] = out
        # a uniform run's refinement needs its simulations only, a graded one's the densities too
        back = self.received[r] == self.expected[r] and not new and (r in self.analytic or not self.graded[r])
        if back and r not in self.refinement_failed:
            outs = [*([self.analytic[r]] if r in self.analytic else []), *self.sims[r].values()]
            if not any(isinstance(o.value, PhaseFailure) for o in outs):
                finer = refinement(self.study, [self.sims[r][j].value for j in sorted(self.sims[r])])
                if finer is not None:
                    grading = self.analytic[r].value.grading if self.graded[r] else None
                    new = [self._simulate(r, finer, grading)]
        return [(t, self.weight(t)) for t in new]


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
        "object": None if c.given is None else _given_dict(c.given),
        "settings": None if c.simulation is None else dict(c.simulation.__dict__),
    }


def _given_dict(shape) -> dict:
    """A case's given object (m, rad) for report.json."""
    if isinstance(shape, Ellipse):
        return {"center_m": list(shape.center), "semi_axes_m": list(shape.semi_axes), "angle": shape.angle}
    return {"vertices_m": np.asarray(shape.vertices).tolist()}


__all__ = ["ideal_shape", "run_case", "run_study"]
