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
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from ..analytic.contact import Ellipse, measure_contact
from ..analytic.errors import ConvergenceError, ParameterError
from ..analytic.fit import axis_circle, fit_ellipse
from ..analytic.grip import GripSettings, solve_grip
from ..analytic.gripper import bend_lines
from ..analytic.out_of_plane import holding_force_z
from ..analytic.polygon_fit import fit_rectangle, fit_triangle
from ..analytic.pullout import PulloutOutcome, pullout
from ..analytic.rollover import ContactLoad, grip_rollover, triangle_rollover
from ..analytic.strength import YieldWarning, bend_line_strength, strength_check
from ..analytic.sweep import SweepState, scheduler_address, sweep
from ..sim.errors import SimulationError, with_settings_hint
from ..sim.mesh import grip_grading
from ..sim.objects import GraspObject
from ..sim.protocol import simulate_grip
from .metrics import centerline_distance, compare, holding_force_metric, limit, pullout_metric, rel
from .plots import case_plots
from .reportdir import ReportFolder
from .results import AnalyticSide, CaseResult, DiscreteSide, HolderForce, SimulationSide, StudyReport
from .study import Case, Study, duration_text, run_folder
from .views import html_report, markdown, report_json, summary_json

CLIP_FRAME_TIME = 0.1
"""s of simulated time between a study clip's frames (software rendering costs ~50 ms a frame)."""
TILT = 0.02
"""rad: non-circular objects start this far turned, in both solvers, so that neither stays on a
symmetric pose that is an unstable equilibrium (the ideal ellipse of a preloaded grip turns)."""


def ideal_shape(case: Case, upper, lower):
    """The case's ideal object (the fit of its shape family) and the shape both solvers grip: a free
    ellipse starts TILT turned. A case with ``circle_at`` grips the circle on the axis there
    (``analytic.axis_circle``) and its "fit" is that circle's contact measure at the load condition."""
    if case.circle_at is not None:
        circle = axis_circle(upper, lower, case.circle_at)
        return measure_contact(circle, upper, lower), circle
    if case.shape in ("circle", "ellipse"):
        fit = fit_ellipse(upper, lower, shape=case.shape)
        tilt = TILT if case.shape == "ellipse" and case.pose == "free" else 0.0
        return fit, Ellipse(fit.center, fit.semi_axes, fit.angle + tilt)
    fit = (
        fit_rectangle(upper, lower, grip=case.rectangle_grip)
        if case.shape == "rectangle"
        else fit_triangle(upper, lower)
    )
    return fit, fit.geometry


def _sim_loads(result) -> list[ContactLoad]:
    """The simulated contact forces on the object per finger, as rollover loads."""
    c, loads = result.contacts, []
    for k in (0, 1):
        sel = (c.finger == k) & (c.normal_force > 0)
        if np.any(sel):
            loads.append(ContactLoad(c.point[sel, :2], c.normal[sel, :2] * c.normal_force[sel, None]))
        else:
            loads.append(ContactLoad(np.zeros((1, 2)), np.zeros((1, 2))))
    return loads


def run_case(case: Case, preload: float, study: Study, out_dir: Path | None, progress=None) -> CaseResult:
    """One case at one preload (m): every number of the comparison (SI), and its plots and clip
    written into ``out_dir`` (None: no files)."""
    cfg, L = case.config, case.config.finger.length
    held = case.pose == "held"
    t0 = time.perf_counter()

    def say(what):
        if progress is not None:
            progress(f"{case.name} preload {preload / L:+.4f} L: {what}")

    say("bend lines and ideal object")
    upper, lower = bend_lines(cfg)
    fit, shape = ideal_shape(case, upper, lower)
    say("exact grip")
    exact = solve_grip(cfg, shape, preload, case.friction, hold_pose=held, method="exact")
    say("discrete grip (cross-check)")
    grips = [
        solve_grip(cfg, shape, preload, case.friction, GripSettings(elements=n), hold_pose=held, method="discrete")
        for n in study.analytic_elements
    ]
    n_d, order_d, steady_d = limit([g.normal_force_total for g in grips], study.analytic_elements)
    cl_d = tuple(limit([g.contact_lengths[k] for g in grips], study.analytic_elements)[0] for k in (0, 1))
    if exact.admissibility.stable:
        fine, reference = exact, "exact"
        n_an, cl_an = exact.normal_force_total, tuple(exact.contact_lengths)
        against = "the exact grip"
        shape_at = "the exact grip"
    else:
        fine, reference = grips[-1], "discrete"
        n_an, cl_an = n_d, cl_d
        against = f"analytic {list(study.analytic_elements)} extrapolated (the exact grip's equilibrium is unstable)"
        shape_at = f"analytic {study.analytic_elements[-1]} (the exact grip's equilibrium is unstable)"
    strength = {
        "load_upper": bend_line_strength(upper, case.strip.yield_strength, f"{case.name} upper"),
        "load_lower": bend_line_strength(lower, case.strip.yield_strength, f"{case.name} lower"),
    }
    for k, f in enumerate(fine.fingers):
        finger = cfg.finger if k == 0 or cfg.lower is None else cfg.lower.finger
        kappa = f.M / finger.stiffness_at(f.s) if fine is exact else np.gradient(f.theta, f.s)
        strength[f"grip_{'upper' if k == 0 else 'lower'}"] = strength_check(
            finger,
            f.s,
            kappa,
            case.strip.yield_strength,
            f"{case.name} grip",
        )
    grip_yields = strength["grip_upper"].exceeded or strength["grip_lower"].exceeded
    pull_an = pull_exact = None
    if study.pulls:
        say("analytic pull-out (exact grip)")
        pull_exact = pullout(
            cfg, shape, preload, case.friction, steps=study.pullout_steps, hold_pose=held, method="exact"
        )
        pull_an = pull_exact
    reached = None if pull_exact is None else pull_exact.yield_index(_yield_curvature(case))
    if pull_exact is not None and pull_exact.outcome is PulloutOutcome.SOLVER and (reached is None or grip_yields):
        say("analytic pull-out (discrete grip: the exact one could not be followed)")
        pull_an = pullout(
            cfg,
            shape,
            preload,
            case.friction,
            GripSettings(elements=study.analytic_elements[0]),
            steps=study.pullout_steps,
            grip=grips[0],
            hold_pose=held,
        )
    obj = GraspObject(shape, density=case.object_density, friction=case.friction)
    # A graded mesh follows the analytic grip that the simulation is compared with.
    grading = grip_grading(fine) if study.simulation_of(case).mesh == "graded" else None
    recorder = None
    if study.clips_of(case) and out_dir is not None:
        from ..sim.render import ClipRecorder

        recorder = ClipRecorder(frame_time=CLIP_FRAME_TIME, fps=20)
    say(f"simulation, {study.elements} elements" + (", both pulls" if study.pulls else ""))
    clip: list[str] = []
    try:
        sim = simulate_grip(
            cfg,
            obj,
            replace(study.simulation_of(case), elements=study.elements),
            preload=preload,
            pulls=study.pulls,
            recorder=recorder,
            hold_pose=held,
            progress=(lambda phase, f: say(f"simulation: {phase} {100 * f:.0f}%")) if progress else None,
            grading=grading,
        )
        if recorder is not None and out_dir is not None:
            x, y, angle = sim.object_pose
            caption = (
                f"{case.name}, preload {1e3 * preload:+.2f} mm, {study.elements} elements, end of the pulls; "
                f"grip pose x {1e3 * x:.2f} mm, y {1e3 * y:.2f} mm, {math.degrees(angle):.1f} deg"
            )
            written = recorder.write(mp4=out_dir / "clip.mp4", png=out_dir / "final.png", caption=caption)
            clip = [str(p.name) for p in written]
    finally:
        if recorder is not None:
            recorder.close()
    conv = [sim]
    for i, n in enumerate(study.convergence_elements):
        last = i == len(study.convergence_elements) - 1
        say(f"simulation, {n} elements" + (", both pulls" if last else ""))
        conv.append(
            simulate_grip(
                cfg,
                obj,
                replace(study.simulation_of(case), elements=n),
                preload=preload,
                pulls=True if last else False,
                hold_pose=held,
                grading=grading,
            )
        )
    finest = conv[-1]
    elements_sim = (study.elements, *study.convergence_elements)
    n_sim, order_sim, steady_sim = limit([r.normal_force_total for r in conv], elements_sim)
    cl_sim = tuple(limit([r.contact_lengths[k] for r in conv], elements_sim)[0] for k in (0, 1))
    t = study.targets
    out_of_plane = _out_of_plane(exact, case.friction) if study.pulls else {}
    converged = f"sim {list(elements_sim)} extrapolated vs {against}"
    metrics = {
        "shape_L": compare(
            centerline_distance(finest, fine) / L,
            t.shape_L,
            f"sim {elements_sim[-1]} vs {shape_at}",
        ),
        "contact_length_upper": compare(rel(cl_sim[0], cl_an[0]), t.contact_length_rel, converged),
        "contact_length_lower": compare(rel(cl_sim[1], cl_an[1]), t.contact_length_rel, converged),
        "normal_force_total": compare(
            rel(n_sim, n_an),
            t.normal_force_rel,
            converged,
            sim=n_sim,
            analytic=n_an,
            order_sim=order_sim,
            reference=reference,
            discrete=n_d,
            order_discrete=order_d,
        ),
    }
    if pull_an is not None:  # the pulls (not in a quick look)
        metrics["holding_force_z"] = holding_force_metric(
            finest, case.friction, n_sim, n_an, elements_sim[-1], t.holding_force_rel, out_of_plane
        )
        metrics["pullout_force_x"] = pullout_metric(
            finest,
            pull_an,
            case.friction * n_an,
            t,
            f"sim {elements_sim[-1]} vs the {pull_an.method} grip"
            + (f" at {study.analytic_elements[0]} elements" if pull_an.method == "discrete" else ""),
            _yield_curvature(case),
            grip_yields=grip_yields,
        )
    analytic = AnalyticSide(
        normal_force_total=exact.normal_force_total,
        contact_lengths=tuple(exact.contact_lengths),
        drive_force=exact.drive_force,
        object_pose=tuple(exact.object_pose),
        holding_force_z=exact.holding_force_z,
        contacts=_exact_contacts(exact),
        admissibility=_admissibility(exact),
        discrete=DiscreteSide(
            **_side(grips, study.analytic_elements, (n_d, order_d), cl_d),
            monotone=steady_d,
            holding_force_z=case.friction * n_d,
            kkt_residual=tuple(g.kkt_residual for g in grips),
        ),
        reference=reference,
        pullout=pull_an,
        pullout_exact_failure=pull_exact.reason if pull_exact is not None and pull_an is not pull_exact else "",
        out_of_plane=out_of_plane,
    )
    simulation = SimulationSide(
        **_side(conv, elements_sim, (n_sim, order_sim), cl_sim),
        monotone=steady_sim,
        holding_force_z=finest.holding_force_z,
        reported_elements=study.elements,
        holding_force_z_reported=sim.holding_force_z,
        pullout_force_x=finest.pullout_force_x,
        pull_z=finest.pull_z,
        pull_x=finest.pull_x,
        pullout_force_x_reported=sim.pullout_force_x,
        diagnostics=sim.diagnostics,
    )
    holder = None
    if held:
        force, moment = fine.object_resultant()
        holder_an = (-float(force[0]), -float(force[1]), -float(moment))
        holder = HolderForce(
            holder_an,
            tuple(finest.holder_force),
            math.hypot(*holder_an[:2]) / fine.normal_force_total if fine.loaded else None,
            math.hypot(*finest.holder_force[:2]) / finest.normal_force_total if finest.normal_force_total > 0 else None,
        )
    rollover = None
    if case.shape == "triangle":
        base = (  # eq. 33 on the discrete grip's node forces
            grips[-1]
            if held
            else solve_grip(
                cfg,
                shape,
                preload,
                case.friction,
                GripSettings(elements=study.analytic_elements[-1]),
                hold_pose=True,
                method="discrete",
            )
        )
        roll_an = grip_rollover(base, case.friction) if base.loaded else None
        roll_sim = None
        if held and finest.normal_force_total > 0:
            pose, c = finest.object_pose, obj.shape.centroid
            vertices = obj.shape.moved(pose[0] - c[0], pose[1] - c[1], pose[2]).vertices
            roll_sim = triangle_rollover(vertices, _sim_loads(finest), 1, case.friction)
        rollover = (roll_an, roll_sim)
    files = list(clip)
    if out_dir is not None:
        say("plots")
        files += case_plots(case, preload, exact, grips, conv, pull_an, study, out_dir)
    return CaseResult(
        case=case.name,
        preload=preload,
        folder=out_dir.name if out_dir is not None else run_folder(case.name, preload),
        shape=case.shape,
        pose=case.pose,
        friction=case.friction,
        strip=case.strip.name,
        object=_object_dict(shape, fit),
        analytic=analytic,
        simulation=simulation,
        drive_force_cross_check={
            "analytic": fine.drive_force,
            "simulation": finest.drive_force,
            "rel": rel(finest.drive_force, fine.drive_force),
        },
        strength=strength,
        metrics=metrics,
        holder=holder,
        rollover=rollover,
        files=tuple(files),
        wall_s=time.perf_counter() - t0,
    )


def _yield_curvature(case: Case) -> float:
    """The curvature (1/m) at which the case's strip reaches its yield strength: 2 yield / (E t)."""
    return 2.0 * case.strip.yield_strength / (case.strip.youngs_modulus * case.strip.thickness)


def _side(grips, elements, normal_force, contact_lengths) -> dict:
    """The numbers both solvers report over their resolutions, for ``SolverSide``: ``normal_force``
    is (extrapolated, order), ``contact_lengths`` the extrapolated (upper, lower)."""
    return {
        "elements": tuple(elements),
        "normal_force_total": tuple(g.normal_force_total for g in grips),
        "normal_force_extrapolated": normal_force[0],
        "order": normal_force[1],
        "contact_lengths": tuple(tuple(g.contact_lengths) for g in grips),
        "contact_lengths_extrapolated": contact_lengths,
        "drive_force": tuple(g.drive_force for g in grips),
        "object_pose": tuple(tuple(g.object_pose) for g in grips),
    }


def _out_of_plane(exact, mu: float) -> dict:
    """The exact grip pulled along z with the fingers' out-of-plane response, for the report."""
    if not exact.loaded:
        return {"error": "the object is not touched"}
    try:
        h = holding_force_z(exact, mu)
    except (ConvergenceError, ParameterError) as err:
        return {"error": f"{type(err).__name__}: {err}"}
    return {
        "force_z": h.force_z,
        "planar_force_z": h.planar_force_z,
        "rise": h.rise,
        "normal_force_slip": h.normal_force_slip,
        "feedback_iterations": h.feedback_iterations,
        "z_slip": h.z_slip,
        "stiffness_z": h.stiffness_z,
        "max_twist": list(h.max_twist),
        "slips": [
            {
                "finger": ("upper", "lower")[e.finger],
                "s": e.s,
                "normal_force": e.normal_force,
                "z": e.z,
                "force_z": e.force_z,
            }
            for e in h.slips
        ],
        "torsion": h.section.torsion,
        "poisson": h.section.poisson,
    }


def _exact_contacts(exact) -> tuple[dict, ...]:
    return tuple(
        {
            "finger": "upper" if k == 0 else "lower",
            "kind": c.kind,
            "feature": c.feature,
            "s_start": c.s_start,
            "s_end": c.s_end,
            "normal_force": c.normal_force,
        }
        for k, f in enumerate(exact.fingers)
        for c in f.contacts
    )


def _admissibility(exact) -> dict:
    a = exact.admissibility
    return {
        "min_gap": a.min_gap,
        "min_pressure": a.min_pressure if math.isfinite(a.min_pressure) else None,
        "min_point_force": a.min_point_force if math.isfinite(a.min_point_force) else None,
        "newton_residual": a.newton_residual,
        "contact_sets": a.contact_sets,
        "stable": a.stable,
        "pose_stiffness": list(a.pose_stiffness),
    }


def _object_dict(shape, fit) -> dict:
    base = {"fit_contact_length": fit.contact_length}
    if isinstance(shape, Ellipse):
        return {**base, "center": list(shape.center), "semi_axes": list(shape.semi_axes), "angle": shape.angle}
    return {**base, "vertices": np.asarray(shape.vertices).tolist()}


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
        estimates = [study.run_estimate(case) for case, _ in runs]
        if jobs == 1 and scheduler_address(scheduler) is None:
            results = _serial(runs, estimates, study, folder, progress)
        else:
            tasks = [RunTask(case, preload, study, folder is not None) for case, preload in runs]
            say = None if progress is None else (lambda s: progress(sweep_text(s, "runs")))
            outputs = sweep(
                _run_task, tasks, jobs=jobs, scheduler=scheduler, progress=say, on_lost=_lost, weights=estimates
            )
            results = []
            for r, files in outputs:
                if folder is not None:
                    (folder.build / r.folder).mkdir(parents=True)
                    for name, data in files.items():
                        (folder.build / r.folder / name).write_bytes(data)
                results.append(r)
        report = StudyReport(
            study={
                "source": study.source,
                "elements": study.elements,
                "convergence_elements": list(study.convergence_elements),
                "analytic_elements": list(study.analytic_elements),
                "pullout_steps": study.pullout_steps,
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
    try:
        # One BLAS thread, as in every worker of a sweep: the numbers do not depend on --jobs.
        with warnings.catch_warnings(), threadpool_limits(limits=1):  # warnings: the run's notices
            warnings.simplefilter("ignore", YieldWarning)
            r = run_case(case, preload, study, out_dir, progress)
    except SimulationError as err:
        r = _failed(case, preload, name, with_settings_hint(err, "validate"))
    except (ConvergenceError, ParameterError) as err:
        r = _failed(case, preload, name, err)
    return replace(r, folder=name)


@dataclass(frozen=True)
class RunTask:
    """One run of a study as a task for a worker: the case, the preload (m), the study, whether to
    make its files."""

    case: Case
    preload: float
    study: Study
    files: bool


def _run_task(task: RunTask) -> tuple[CaseResult, dict[str, bytes]]:
    """A run in a worker: its result and its files (name: bytes), made in a temporary folder of the
    worker's own (a worker on another host cannot write the report)."""
    with tempfile.TemporaryDirectory(prefix="leafgrip-run-") as tmp:
        out_dir = Path(tmp) / "run" if task.files else None
        if out_dir is not None:
            out_dir.mkdir()
        r = run_one(task.case, task.preload, task.study, out_dir)
        files = {p.name: p.read_bytes() for p in sorted(out_dir.iterdir())} if out_dir is not None else {}
    return r, files


def _lost(task: RunTask, reason: str) -> tuple[CaseResult, dict[str, bytes]]:
    name = run_folder(task.case.name, task.preload)
    return CaseResult(task.case.name, task.preload, name, error=f"WorkerLost: {reason}"), {}


def sweep_text(state: SweepState, what: str) -> str:
    """A sweep's progress as one line: "[3 of 9 runs done, 2 running, 0 failed, about 12 min left]"."""
    left = "" if state.left is None else f", about {duration_text(state.left)} left"
    return f"[{state.done} of {state.total} {what} done, {state.running} running, {state.failed} failed{left}]"


def _prefixed(progress, prefix: str):
    """``progress`` with every message prefixed."""
    return lambda message: progress(prefix + message)


def _failed(case: Case, preload: float, folder: str, err: Exception) -> CaseResult:
    return CaseResult(case.name, preload, folder, error=f"{type(err).__name__}: {err}")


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
