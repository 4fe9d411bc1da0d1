"""The three phases of a validation run (a case at a preload), each a function of its inputs alone so
that a study can run them as independent tasks (``validation.run``): the analytic phase (bend
lines, ideal object, exact and discrete grips, pull-outs, the out-of-plane response; no MuJoCo),
one simulation phase per resolution (each builds its own MuJoCo model), and the comparison of the
two into a ``CaseResult`` with its plots. ``run_case`` is the three one after another."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..analytic.contact import Ellipse, measure_contact
from ..analytic.errors import ConvergenceError, ParameterError
from ..analytic.exact_grip import ExactGrip
from ..analytic.fit import axis_circle, fit_ellipse
from ..analytic.grip import GripPrediction, GripSettings, solve_grip
from ..analytic.gripper import bend_lines
from ..analytic.out_of_plane import holding_force_z
from ..analytic.polygon_fit import fit_rectangle, fit_triangle
from ..analytic.pullout import PulloutCurve, PulloutOutcome, pullout
from ..analytic.rollover import ContactLoad, RolloverCheck, grip_rollover, triangle_rollover
from ..analytic.strength import StrengthCheck, bend_line_strength, strength_check
from ..sim.errors import SimulationError, with_settings_hint
from ..sim.mesh import MeshGrading, grip_grading
from ..sim.objects import GraspObject
from ..sim.protocol import simulate_grip
from ..sim.results import GripResult
from .metrics import (
    centerline_distance,
    compare,
    curve_disagreement,
    holding_force_metric,
    limit,
    pullout_metric,
    rel,
)
from .plots import case_plots
from .results import AnalyticSide, CaseResult, DiscreteSide, HolderForce, SimulationSide
from .study import Case, SimulationRun, Study, run_folder

CLIP_FRAME_TIME = 0.1
"""s of simulated time between a study clip's frames (software rendering costs ~50 ms a frame)."""
TILT = 0.02
"""rad: non-circular objects start this far turned, in both solvers, so that neither stays on a
symmetric pose that is an unstable equilibrium (the ideal ellipse of a preloaded grip turns)."""


def ideal_shape(case: Case, upper, lower):
    """The case's ideal object (the fit of its shape family) and the shape both solvers grip: a free
    ellipse starts TILT turned. A case with ``given`` grips that object as placed, its "fit" the
    object's contact measure at the load condition; one with ``circle_at`` the circle on the axis there
    (``analytic.axis_circle``) and its "fit" is that circle's contact measure at the load condition."""
    if case.given is not None:
        return measure_contact(case.given, upper, lower), case.given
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


@dataclass(frozen=True)
class AnalyticPhase:
    """What a run computes without MuJoCo (SI): the ideal object (``fit``) and the ``shape`` both
    solvers grip, the exact grip, the discrete grips at ``study.analytic_elements`` and their
    extrapolation (``discrete_limit``: N, order, monotone; ``discrete_contact_lengths``), the yield
    checks, the pull-outs (``pull_exact``; ``pullout`` the one compared, the discrete fallback
    where the exact one could not be followed, unless it fails too or its force strays from the
    exact path's by more than the F_x target where both were followed: ``pull_discrete_failure``
    says where and why), the out-of-plane z pull, the triangle's rollover
    check (eq. 33), the graded meshes' densities (None: uniform) and the phase's wall seconds."""

    fit: Any
    shape: Any
    exact: ExactGrip
    grips: tuple[GripPrediction, ...]
    discrete_limit: tuple[float, float | None, bool]
    discrete_contact_lengths: tuple[float, float]
    strength: dict[str, StrengthCheck]
    grip_yields: bool
    pull_exact: PulloutCurve | None
    pullout: PulloutCurve | None
    pull_discrete_failure: str
    out_of_plane: dict
    rollover: RolloverCheck | None
    grading: tuple[MeshGrading, MeshGrading] | None
    wall_s: float

    @property
    def reference(self) -> str:
        """The analytic grip compared with: "exact", or "discrete" where the exact grip's
        equilibrium is unstable."""
        return "exact" if self.exact.admissibility.stable else "discrete"

    @property
    def fine(self):
        """The analytic grip whose shape and forces are compared: the exact one, or the finest
        discrete one where the exact equilibrium is unstable."""
        return self.exact if self.reference == "exact" else self.grips[-1]


def analytic_phase(case: Case, preload: float, study: Study, say=None) -> AnalyticPhase:
    """The analytic side of a run of ``case`` at ``preload`` (m); ``say(text)`` reports its steps."""
    say = say or (lambda what: None)
    t0 = time.perf_counter()
    cfg = case.config
    held = case.pose == "held"
    say("bend lines and ideal object")
    upper, lower = bend_lines(cfg)
    fit, shape = ideal_shape(case, upper, lower)
    say("exact grip")
    exact = solve_grip(cfg, shape, preload, case.friction, hold_pose=held, method="exact")
    say("discrete grip (cross-check)")
    grips = tuple(
        solve_grip(cfg, shape, preload, case.friction, GripSettings(elements=n), hold_pose=held, method="discrete")
        for n in study.analytic_elements
    )
    discrete_limit = limit([g.normal_force_total for g in grips], study.analytic_elements)
    cl_d = tuple(limit([g.contact_lengths[k] for g in grips], study.analytic_elements)[0] for k in (0, 1))
    fine = exact if exact.admissibility.stable else grips[-1]
    strength = {
        "load_upper": bend_line_strength(upper, case.strip.yield_strength, f"{case.name} upper"),
        "load_lower": bend_line_strength(lower, case.strip.yield_strength, f"{case.name} lower"),
    }
    for k, f in enumerate(fine.fingers):
        finger = cfg.finger if k == 0 or cfg.lower is None else cfg.lower.finger
        kappa = f.M / finger.stiffness_at(f.s) if fine is exact else np.gradient(f.theta, f.s)
        strength[f"grip_{'upper' if k == 0 else 'lower'}"] = strength_check(
            finger, f.s, kappa, case.strip.yield_strength, f"{case.name} grip"
        )
    grip_yields = strength["grip_upper"].exceeded or strength["grip_lower"].exceeded
    pull_an = pull_exact = None
    if study.pulls:
        say("analytic pull-out (exact grip)")
        pull_exact = pullout(
            cfg, shape, preload, case.friction, steps=study.pullout_steps, hold_pose=held, method="exact"
        )
        pull_an = pull_exact
    reached = None if pull_exact is None else pull_exact.yield_index(yield_curvature(case))
    pull_discrete_failure = ""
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
        if pull_an.outcome is PulloutOutcome.SOLVER:  # no further: the exact path, the more accurate, is compared
            pull_discrete_failure = f"after {1e3 * float(pull_an.displacement[-1]):.3g} mm: {pull_an.reason}"
            pull_an = pull_exact
        elif (off := curve_disagreement(pull_an, pull_exact)) and abs(off[0]) > study.targets.pullout_force_rel:
            pull_discrete_failure = (
                f"its force is {off[0]:+.0%} off the exact path's at {1e3 * off[1]:.3g} mm, where both were "
                f"followed (more than the F_x target, {study.targets.pullout_force_rel:.0%}): not trusted"
            )
            pull_an = pull_exact
    out_of_plane = _out_of_plane(exact, case.friction) if study.pulls else {}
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
        rollover = grip_rollover(base, case.friction) if base.loaded else None
    # A graded mesh follows the analytic grip that the simulation is compared with.
    grading = grip_grading(fine) if study.simulation_of(case).mesh == "graded" else None
    return AnalyticPhase(
        fit=fit,
        shape=shape,
        exact=exact,
        grips=grips,
        discrete_limit=discrete_limit,
        discrete_contact_lengths=cl_d,
        strength=strength,
        grip_yields=grip_yields,
        pull_exact=pull_exact,
        pullout=pull_an,
        pull_discrete_failure=pull_discrete_failure,
        out_of_plane=out_of_plane,
        rollover=rollover,
        grading=grading,
        wall_s=time.perf_counter() - t0,
    )


def simulation_phase(
    case: Case,
    preload: float,
    study: Study,
    run: SimulationRun,
    shape,
    grading,
    out_dir: Path | None,
    say=None,
    detail: bool = False,
) -> tuple[GripResult, list[str]]:
    """The MuJoCo grip of ``shape`` (the analytic phase's) at ``run.elements``, with the pulls of
    ``run``; ``grading``: the analytic phase's densities of a graded mesh. The clip (where
    ``run.clip``) is written into ``out_dir``. ``say(text)`` reports the phase, and with ``detail``
    its progress through the simulation's stages. Returns the result and the names of the files
    written."""
    say = say or (lambda what: None)
    obj = GraspObject(shape, density=case.object_density, friction=case.friction)
    recorder = None
    if run.clip and out_dir is not None:
        from ..sim.render import ClipRecorder

        recorder = ClipRecorder(frame_time=CLIP_FRAME_TIME, fps=20)
    say(f"simulation, {run.elements} elements" + (", both pulls" if run.pulls else ""))
    files: list[str] = []
    try:
        sim = simulate_grip(
            case.config,
            obj,
            replace(study.simulation_of(case), elements=run.elements),
            preload=preload,
            pulls=run.pulls,
            recorder=recorder,
            hold_pose=case.pose == "held",
            progress=(lambda phase, f: say(f"simulation: {phase} {100 * f:.0f}%")) if detail else None,
            grading=grading,
        )
        if recorder is not None and out_dir is not None:
            x, y, angle = sim.object_pose
            caption = (
                f"{case.name}, preload {1e3 * preload:+.2f} mm, {run.elements} elements, end of the pulls; "
                f"grip pose x {1e3 * x:.2f} mm, y {1e3 * y:.2f} mm, {math.degrees(angle):.1f} deg"
            )
            written = recorder.write(mp4=out_dir / "clip.mp4", png=out_dir / "final.png", caption=caption)
            files = [str(p.name) for p in written]
    finally:
        if recorder is not None:
            recorder.close()
    return sim, files


def compare_phases(
    case: Case,
    preload: float,
    study: Study,
    an: AnalyticPhase,
    conv: list[GripResult],
    files: list[str],
    out_dir: Path | None,
    wall_s: float,
    say=None,
    refinement_failure: str = "",
) -> CaseResult:
    """The comparison of a run's phases: ``conv`` the simulations in ``Study.simulation_runs``'
    order, any ``refinement`` after them; ``files`` those they wrote (the clip); the plots written
    into ``out_dir`` (None: none); ``wall_s`` the run's seconds; ``refinement_failure``: why a
    refinement after them failed ("": none did)."""
    say = say or (lambda what: None)
    L = case.config.finger.length
    held = case.pose == "held"
    exact, grips, fine, reference = an.exact, an.grips, an.fine, an.reference
    n_d, order_d, steady_d = an.discrete_limit
    if reference == "exact":
        n_an, cl_an = exact.normal_force_total, tuple(exact.contact_lengths)
        against = shape_at = "the exact grip"
    else:
        n_an, cl_an = n_d, an.discrete_contact_lengths
        against = f"analytic {list(study.analytic_elements)} extrapolated (the exact grip's equilibrium is unstable)"
        shape_at = f"analytic {study.analytic_elements[-1]} (the exact grip's equilibrium is unstable)"
    sim, finest = conv[0], conv[-1]
    elements_sim = tuple(r.settings.elements for r in conv)
    n_sim, order_sim, steady_sim = limit([r.normal_force_total for r in conv], elements_sim)
    cl_sim = tuple(limit([r.contact_lengths[k] for r in conv], elements_sim)[0] for k in (0, 1))
    t = study.targets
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
    pull_an = an.pullout
    if pull_an is not None:  # the pulls (not in a quick look)
        metrics["holding_force_z"] = holding_force_metric(
            finest, case.friction, n_sim, n_an, elements_sim[-1], t.holding_force_rel, an.out_of_plane
        )
        metrics["pullout_force_x"] = pullout_metric(
            finest,
            pull_an,
            case.friction * n_an,
            t,
            f"sim {elements_sim[-1]} vs the {pull_an.method} grip"
            + (f" at {study.analytic_elements[0]} elements" if pull_an.method == "discrete" else ""),
            yield_curvature(case),
            grip_yields=an.grip_yields,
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
            **_side(grips, study.analytic_elements, (n_d, order_d), an.discrete_contact_lengths),
            monotone=steady_d,
            holding_force_z=case.friction * n_d,
            kkt_residual=tuple(g.kkt_residual for g in grips),
        ),
        reference=reference,
        pullout=pull_an,
        pullout_exact_failure=an.pull_exact.reason
        if an.pull_exact is not None and pull_an is not an.pull_exact
        else "",
        pullout_discrete_failure=an.pull_discrete_failure,
        out_of_plane=an.out_of_plane,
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
        refinement_failure=refinement_failure,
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
        roll_sim = None
        if held and finest.normal_force_total > 0:
            pose, c = finest.object_pose, an.shape.centroid
            vertices = an.shape.moved(pose[0] - c[0], pose[1] - c[1], pose[2]).vertices
            roll_sim = triangle_rollover(vertices, _sim_loads(finest), 1, case.friction)
        rollover = (an.rollover, roll_sim)
    files = list(files)
    if out_dir is not None:
        say("plots")
        files += case_plots(case, preload, exact, list(grips), conv, pull_an, study, out_dir)
    return CaseResult(
        case=case.name,
        preload=preload,
        folder=out_dir.name if out_dir is not None else run_folder(case.name, preload),
        shape=case.shape,
        pose=case.pose,
        friction=case.friction,
        strip=case.strip.name,
        object=_object_dict(an.shape, an.fit),
        analytic=analytic,
        simulation=simulation,
        drive_force_cross_check={
            "analytic": fine.drive_force,
            "simulation": finest.drive_force,
            "rel": rel(finest.drive_force, fine.drive_force),
        },
        strength=an.strength,
        metrics=metrics,
        holder=holder,
        rollover=rollover,
        files=tuple(files),
        wall_s=wall_s,
    )


def refinement(study: Study, conv: list[GripResult]) -> SimulationRun | None:
    """The run's next simulation where its finest one is not converged enough: at twice the finest
    resolution, with both pulls, where that is within ``study.max_elements`` and the finest N_total
    is estimated further than ``study.refine_error`` (relative) from its converged value (a
    posteriori, from the run's own resolutions: Richardson's limit where N_total converges
    monotonically, else the last change); None where converged enough, at the cap, with fewer than
    two resolutions or with no contact force."""
    elements = [r.settings.elements for r in conv]
    forces = [r.normal_force_total for r in conv]
    if len(conv) < 2 or 2 * elements[-1] > study.max_elements or forces[-1] <= 0.0:
        return None
    value, _, steady = limit(forces, elements)
    error = abs(forces[-1] - value) if steady else abs(forces[-1] - forces[-2])
    if error <= study.refine_error * forces[-1]:
        return None
    return SimulationRun(2 * elements[-1], True, False)


def run_case(case: Case, preload: float, study: Study, out_dir: Path | None, progress=None) -> CaseResult:
    """One case at one preload (m): its phases one after another in this process, every number of
    the comparison (SI), and its plots and clip written into ``out_dir`` (None: no files)."""
    t0 = time.perf_counter()
    L = case.config.finger.length

    def say(what):
        if progress is not None:
            progress(f"{case.name} preload {preload / L:+.4f} L: {what}")

    an = analytic_phase(case, preload, study, say)
    conv, files = [], []
    for i, run in enumerate(study.simulation_runs(case, out_dir is not None)):
        detail = progress is not None and i == 0
        sim, written = simulation_phase(case, preload, study, run, an.shape, an.grading, out_dir, say, detail)
        conv.append(sim)
        files += written
    failure = ""
    while (finer := refinement(study, conv)) is not None:
        try:
            conv.append(simulation_phase(case, preload, study, finer, an.shape, an.grading, out_dir, say)[0])
        except (SimulationError, ConvergenceError, ParameterError) as err:
            failure = refinement_failure(finer, failure_text(err))
            break
    wall_s = time.perf_counter() - t0
    return compare_phases(case, preload, study, an, conv, files, out_dir, wall_s, say, failure)


def refinement_failure(run: SimulationRun, error: str) -> str:
    """How a failed refinement reads in the report."""
    return f"at {run.elements} elements: {error}"


def failure_text(err: Exception) -> str:
    """A phase's failure as the report gives it: its type and message, a SimulationError's with the
    hint of how a study sets the simulation's settings."""
    if isinstance(err, SimulationError):
        err = with_settings_hint(err, "validate")
    return f"{type(err).__name__}: {err}"


def yield_curvature(case: Case) -> float:
    """The curvature (1/m) at which the case's strip reaches its yield strength: 2 yield / (E t)."""
    return 2.0 * case.strip.yield_strength / (case.strip.youngs_modulus * case.strip.thickness)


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
    """The exact grip pulled along z with the fingers' out-of-plane response, for the report. Where
    the feedback with the shortening has no fixed point (``error``), the mechanism is still
    reported: the same with the twist's moment alone fed back (``twist_only``), not compared."""
    if not exact.loaded:
        return {"error": "the object is not touched"}
    try:
        h = holding_force_z(exact, mu)
    except (ConvergenceError, ParameterError) as err:
        failed: dict = {"error": f"{type(err).__name__}: {err}"}
        if isinstance(err, ConvergenceError):
            try:
                failed["twist_only"] = _out_of_plane_summary(holding_force_z(exact, mu, shortening=False))
            except ConvergenceError as again:
                failed["twist_only_error"] = f"{type(again).__name__}: {again}"
        return failed
    return _out_of_plane_summary(h)


def _out_of_plane_summary(h) -> dict:
    """A ``HoldingForceZ`` as the report holds it."""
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


__all__ = [
    "AnalyticPhase",
    "analytic_phase",
    "compare_phases",
    "ideal_shape",
    "refinement",
    "refinement_failure",
    "failure_text",
    "run_case",
    "simulation_phase",
    "yield_curvature",
]
