"""``leafgrip validate``: for each case of a study, the bend lines, the ideal object, the analytic
grip (and pull-out), the MuJoCo grip with both pull tests and a convergence study over elements,
compared against the study's targets; a report directory written whole or not at all."""

from __future__ import annotations

import json
import math
import os
import platform
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..analytic.contact import Ellipse
from ..analytic.errors import ConvergenceError, ParameterError
from ..analytic.fit import fit_ellipse
from ..analytic.grip import GripSettings, solve_grip
from ..analytic.gripper import bend_lines
from ..analytic.polygon_fit import fit_rectangle, fit_triangle
from ..analytic.pullout import pullout
from ..analytic.rollover import ContactLoad, grip_rollover, triangle_rollover
from ..analytic.strength import bend_line_strength, strength_check
from ..sim.errors import SimulationError, with_settings_hint
from ..sim.objects import GraspObject
from ..sim.protocol import simulate_grip
from .reportdir import ReportFolder
from .study import Case, Study, run_folder

CLIP_FRAME_TIME = 0.1
"""s of simulated time between a study clip's frames (software rendering costs ~50 ms a frame)."""
TILT = 0.02
"""rad: non-circular objects start this far turned, in both solvers, so that neither stays on a
symmetric pose that is an unstable equilibrium (the ideal ellipse of a preloaded grip turns)."""


def _rel(a, b) -> float | None:
    if a is None or b is None:
        return None
    return float(a) / float(b) - 1.0 if b != 0 else (0.0 if a == 0 else float("inf"))


def _extrapolate(values, elements) -> tuple[float, float | None]:
    """Richardson extrapolation of a discretised quantity to infinitely many elements, and the order
    used: with three or more resolutions refined by a constant ratio, the order observed on the
    finest three (when the differences keep their sign and the order lies in [0.5, 4]), else order
    2 from the finest two; one resolution gives its value (order None)."""
    v = [float(x) for x in values]
    if len(v) < 2:
        return v[-1], None
    r = elements[-1] / elements[-2]
    order = 2.0
    if len(v) >= 3 and abs(elements[-2] / elements[-3] - r) < 1e-9:
        d1, d2 = v[-2] - v[-3], v[-1] - v[-2]
        if d1 != 0.0 and d2 != 0.0 and (d1 > 0) == (d2 > 0):
            p = math.log(d1 / d2) / math.log(r)
            if 0.5 <= p <= 4.0:
                order = p
    return v[-1] + (v[-1] - v[-2]) / (r**order - 1.0), order


def _centerline_distance(sim_lines, sim_s, grip) -> float:
    out = 0.0
    for pts, s, f in zip(sim_lines, sim_s, grip.fingers):
        x = np.interp(s, f.s, f.points[:, 0])
        y = np.interp(s, f.s, f.points[:, 1])
        out = max(out, float(np.max(np.hypot(pts[:, 0] - x, pts[:, 1] - y))))
    return out


def ideal_shape(case: Case, upper, lower):
    """The case's ideal object (the fit of its shape family) and the shape both solvers grip: a free
    ellipse starts TILT turned."""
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


def _compare(value, target) -> dict:
    return {
        "value": value,
        "target": target,
        "pass": value is not None and math.isfinite(value) and abs(value) <= target,
    }


def run_case(case: Case, preload: float, study: Study, out_dir: Path | None, progress=None) -> dict:
    """One case at one preload (m): every number of the comparison (SI), and its plots and clip
    written into ``out_dir``."""
    cfg, L = case.config, case.config.finger.length
    held = case.pose == "held"
    t0 = time.perf_counter()

    def say(what):
        if progress is not None:
            progress(f"{case.name} preload {preload / L:+.4f} L: {what}")

    say("bend lines and ideal object")
    upper, lower = bend_lines(cfg)
    fit, shape = ideal_shape(case, upper, lower)
    say("analytic grip")
    grips = [
        solve_grip(cfg, shape, preload, case.friction, GripSettings(elements=n), hold_pose=held)
        for n in study.analytic_elements
    ]
    fine = grips[-1]
    n_an, order_an = _extrapolate([g.normal_force_total for g in grips], study.analytic_elements)
    cl_an = [_extrapolate([g.contact_lengths[k] for g in grips], study.analytic_elements)[0] for k in (0, 1)]
    say("analytic pull-out")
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
    recorder = None
    if study.clips and out_dir is not None:
        from ..sim.render import ClipRecorder

        recorder = ClipRecorder(frame_time=CLIP_FRAME_TIME, fps=20)
    say(f"simulation, {study.elements} elements, both pulls")
    try:
        sim = simulate_grip(
            cfg,
            obj,
            replace(study.simulation, elements=study.elements),
            preload=preload,
            recorder=recorder,
            hold_pose=held,
            progress=(lambda phase, f: say(f"simulation: {phase} {100 * f:.0f}%")) if progress else None,
        )
        clip = []
        if recorder is not None:
            clip = [str(p.name) for p in recorder.write(mp4=out_dir / "clip.mp4", png=out_dir / "final.png")]
    finally:
        if recorder is not None:
            recorder.close()
    conv = [sim]
    for i, n in enumerate(study.convergence_elements):
        last = i == len(study.convergence_elements) - 1
        say(f"simulation, {n} elements" + (", z pull" if last else ""))
        conv.append(
            simulate_grip(
                cfg,
                obj,
                replace(study.simulation, elements=n),
                preload=preload,
                pulls={"z"} if last else False,
                hold_pose=held,
            )
        )
    finest = conv[-1]
    elements_sim = [study.elements, *study.convergence_elements]
    n_sim, order_sim = _extrapolate([r.normal_force_total for r in conv], elements_sim)
    cl_sim = [_extrapolate([r.contact_lengths[k] for r in conv], elements_sim)[0] for k in (0, 1)]
    strength = {
        "load_upper": bend_line_strength(upper, case.strip.yield_strength, f"{case.name} upper").to_dict(),
        "load_lower": bend_line_strength(lower, case.strip.yield_strength, f"{case.name} lower").to_dict(),
    }
    for k, f in enumerate(fine.fingers):
        kappa = np.gradient(f.theta, f.s)
        strength[f"grip_{'upper' if k == 0 else 'lower'}"] = strength_check(
            cfg.finger if k == 0 or cfg.lower is None else cfg.lower.finger,
            f.s,
            kappa,
            case.strip.yield_strength,
            f"{case.name} grip",
        ).to_dict()
    fz_an = case.friction * n_an
    # F_z is measured (z pull) on the finest run; Coulomb's F_z = mu N carries it to the extrapolated N.
    sliding_ratio = None
    fz_sim = None
    slid = finest.pull_z is not None and finest.pull_z.left_grip
    coulomb_ratio = normal_change = None
    if slid and finest.normal_force_total > 0:
        sliding_ratio = finest.holding_force_z / (case.friction * finest.normal_force_total)
        fz_sim = finest.holding_force_z * n_sim / finest.normal_force_total
        n_at = finest.pull_z.normal_force_at_value
        if n_at:  # where the force was read: Coulomb's law in MuJoCo, apart from the change of N during the pull
            coulomb_ratio = finest.holding_force_z / (case.friction * n_at)
            normal_change = n_at / finest.normal_force_total - 1.0
    t = study.targets
    converged = f"sim {elements_sim} vs analytic {list(study.analytic_elements)}, both extrapolated"
    metrics = {
        "shape_L": {
            **_compare(_centerline_distance(finest.centerlines, finest.arc_lengths, fine) / L, t.shape_L),
            "at": f"sim {elements_sim[-1]} vs analytic {study.analytic_elements[-1]}",
        },
        "contact_length_upper": {**_compare(_rel(cl_sim[0], cl_an[0]), t.contact_length_rel), "at": converged},
        "contact_length_lower": {**_compare(_rel(cl_sim[1], cl_an[1]), t.contact_length_rel), "at": converged},
        "normal_force_total": {
            **_compare(_rel(n_sim, n_an), t.normal_force_rel),
            "at": converged,
            "sim": n_sim,
            "analytic": n_an,
            "order_sim": order_sim,
            "order_analytic": order_an,
        },
        "holding_force_z": {
            **_compare(_rel(fz_sim, fz_an), t.holding_force_rel),
            "sim": fz_sim,
            "analytic": fz_an,
            "sliding_ratio": sliding_ratio,
            "coulomb_ratio": coulomb_ratio,
            "normal_force_change": normal_change,
            "criterion": finest.pull_z.criterion if finest.pull_z else None,
            "at": f"sim {elements_sim[-1]} (z pull, sliding force / (mu N) = "
            f"{'n/a' if sliding_ratio is None else f'{sliding_ratio:.3f}'}) times extrapolated N, "
            "vs mu N analytic extrapolated",
        },
    }
    metrics["pullout_force_x"] = _pullout_metric(sim, pull_an, case.friction * fine.normal_force_total, t, study)
    result = {
        "case": case.name,
        "preload": preload,
        "shape": case.shape,
        "pose": case.pose,
        "friction": case.friction,
        "strip": case.strip.name,
        "object": _object_dict(shape, fit),
        "analytic": {
            "elements": list(study.analytic_elements),
            "normal_force_total": [g.normal_force_total for g in grips],
            "normal_force_extrapolated": n_an,
            "order": order_an,
            "contact_lengths": [list(g.contact_lengths) for g in grips],
            "contact_lengths_extrapolated": cl_an,
            "drive_force": [g.drive_force for g in grips],
            "object_pose": [list(g.object_pose) for g in grips],
            "holding_force_z": fz_an,
            "pullout": pull_an.to_dict(),
            "kkt_residual": [g.kkt_residual for g in grips],
        },
        "simulation": {
            "elements": elements_sim,
            "normal_force_total": [r.normal_force_total for r in conv],
            "normal_force_extrapolated": n_sim,
            "order": order_sim,
            "contact_lengths": [list(r.contact_lengths) for r in conv],
            "contact_lengths_extrapolated": cl_sim,
            "drive_force": [r.drive_force for r in conv],
            "object_pose": [list(r.object_pose) for r in conv],
            "holding_force_z": finest.holding_force_z,
            "holding_force_z_40": sim.holding_force_z,
            "pullout_force_x": sim.pullout_force_x,
            "pull_z": None if finest.pull_z is None else finest.pull_z.to_dict(),
            "pull_x": None if sim.pull_x is None else sim.pull_x.to_dict(),
            "diagnostics": sim.diagnostics,
        },
        "drive_force_cross_check": {
            "analytic": fine.drive_force,
            "simulation": finest.drive_force,
            "rel": _rel(finest.drive_force, fine.drive_force),
        },
        "strength": strength,
        "metrics": metrics,
        "files": clip,
    }
    if held:
        force, moment = fine.object_resultant()
        holder_an = [-float(force[0]), -float(force[1]), -float(moment)]
        result["holder"] = {
            "analytic": holder_an,
            "simulation": list(finest.holder_force),
            "mu_needed_analytic": math.hypot(*holder_an[:2]) / fine.normal_force_total if fine.loaded else None,
            "mu_needed_simulation": (
                math.hypot(*finest.holder_force[:2]) / finest.normal_force_total
                if finest.normal_force_total > 0
                else None
            ),
        }
    if case.shape == "triangle":
        base = (
            fine
            if held
            else solve_grip(
                cfg, shape, preload, case.friction, GripSettings(elements=study.analytic_elements[-1]), hold_pose=True
            )
        )
        roll_an = grip_rollover(base, case.friction) if base.loaded else None
        roll_sim = None
        if held and finest.normal_force_total > 0:
            pose, c = finest.object_pose, obj.shape.centroid
            vertices = obj.shape.moved(pose[0] - c[0], pose[1] - c[1], pose[2]).vertices
            roll_sim = triangle_rollover(vertices, _sim_loads(finest), 1, case.friction)
        result["rollover"] = {"analytic": _rollover_dict(roll_an), "simulation": _rollover_dict(roll_sim)}
    result["pass"] = all(m["pass"] for m in metrics.values())
    result["wall_s"] = time.perf_counter() - t0
    if out_dir is not None:
        say("plots")
        result["files"] += _plots(case, preload, fine, finest, sim, pull_an, grips, conv, study, out_dir)
    return result


def _rollover_dict(r) -> dict | None:
    if r is None:
        return None
    return {
        "holds": bool(r.holds),
        "margin": r.margin,
        "friction_needed": r.friction_needed,
        "friction_available": r.friction_available,
        "moment_about_G": r.moment_about_G,
        "centroid": list(r.centroid),
    }


def _object_dict(shape, fit) -> dict:
    base = {"fit_contact_length": fit.contact_length}
    if isinstance(shape, Ellipse):
        return {**base, "center": list(shape.center), "semi_axes": list(shape.semi_axes), "angle": shape.angle}
    return {**base, "vertices": np.asarray(shape.vertices).tolist()}


def _pullout_metric(sim, pull_an, mu_n, t, study) -> dict:
    """F_x is a number to compare only when both say the object came out; an object that neither can
    pull through the base opening agrees in kind, and its "peak" is just where each stopped. An object
    that the fingers push out by themselves (both peaks below 1% of mu N) has F_x = 0 in both. A jam
    is an analytic curve that ends at the base or in a jump. An analytic curve whose solver gave up
    is a failure, never an agreement, however high its force had climbed: a solver that stops
    proves nothing about the object."""
    sim_out = sim.pull_x is not None and sim.pull_x.left_grip
    an_out = pull_an.outcome in ("path end", "released")
    note = f"sim: {sim.pull_x.criterion if sim.pull_x else 'no pull'}; analytic: {pull_an.outcome}" + (
        f" ({pull_an.reason})" if pull_an.reason else ""
    )
    f = pull_an.force
    curve = _pull_curves(sim, pull_an)
    curve_note = (
        "; the curves at equal displacement, sim / analytic - 1: "
        + ", ".join(f"{r:+.0%} at {1e3 * u:.3g} mm" for u, r in zip(curve["displacement"], curve["rel"]))
        if curve["displacement"]
        else ""
    )
    jammed = pull_an.outcome in ("base", "jump")
    if not an_out and not jammed:
        climbed = (
            f" after its force had climbed to {pull_an.peak:.3g} N ({pull_an.peak / f[0]:.3g} times its "
            "start; a jam is likely, not shown)"
            if len(f) >= 2 and f[0] > 0
            else ""
        )
        return {
            "value": None,
            "target": t.pullout_force_rel,
            "pass": False,
            "note": note + f"; not compared: the analytic pull-out failed{climbed}, and a failed solver "
            "counts as a miss, never as agreement" + curve_note,
            "at": f"sim {study.elements} vs analytic {study.analytic_elements[0]}",
            "sim": sim.pullout_force_x,
            "analytic": pull_an.peak,
            "curves": curve,
        }
    if sim_out and an_out and max(sim.pullout_force_x, pull_an.peak) <= 0.01 * mu_n:
        value, ok = None, True
        note += "; both near 0 (below 1% of mu N): the fingers push the object out, it needs no pull"
    elif sim_out and an_out:
        value = _rel(sim.pullout_force_x, pull_an.peak)
        ok = value is not None and abs(value) <= t.pullout_force_rel
    else:
        value, ok = None, sim_out == an_out
        note += "; not compared: " + (
            "both keep the object (it cannot leave through the base opening)"
            if ok
            else "one solver lets the object out, the other does not"
        )
    return {
        "value": value,
        "target": t.pullout_force_rel,
        "pass": bool(ok),
        "note": note + curve_note,
        "at": f"sim {study.elements} vs analytic {study.analytic_elements[0]}",
        "sim": sim.pullout_force_x,
        "analytic": pull_an.peak,
        "curves": curve,
    }


def _fz_line(m: dict, elements: int) -> list[str]:
    """How the simulated F_z came about: the z pull's criterion, the force against mu N of the grip,
    and against mu N where it was read (the pull drags the fingers along z, which changes N)."""
    if m.get("sliding_ratio") is None:
        return [f"F_z: MuJoCo ({elements} elements): {m['criterion'] or 'no z pull'}."]
    line = f"F_z: MuJoCo ({elements} elements), {m['criterion']}: {m['sliding_ratio']:.3f} mu N of the grip"
    if m.get("coulomb_ratio") is not None:
        line += (
            f"; N there was {m['normal_force_change']:+.1%} off the grip's, so the force is "
            f"{m['coulomb_ratio']:.3f} mu N at that moment"
        )
    return [line + "."]


def _pull_curves(sim, pull_an) -> dict:
    """Both pull-out curves at the analytic steps past the start that the simulated pull reached
    (the simulated force interpolated at the analytic displacement): how far apart the curves are
    where both followed the object, whether or not it came out."""
    out = {"displacement": [], "sim": [], "analytic": [], "rel": []}
    p = sim.pull_x
    if p is None or len(p.displacement) < 2:
        return out
    reach = float(np.max(p.displacement))
    order = np.argsort(p.displacement, kind="stable")
    for u, fa in zip(pull_an.displacement, pull_an.force):
        if 0.0 < u <= reach and fa > 0.0:
            fs = float(np.interp(u, p.displacement[order], p.force[order]))
            out["displacement"].append(float(u))
            out["sim"].append(fs)
            out["analytic"].append(float(fa))
            out["rel"].append(fs / float(fa) - 1.0)
    return out


def _plots(case, preload, fine, finest, sim, pull_an, grips, conv, study, out_dir) -> list[str]:
    from ..analytic.plot import figure, save_figure

    files = []
    fig, ax = figure(figsize=(7, 4.5))
    for k, (f, pts) in enumerate(zip(fine.fingers, finest.centerlines)):
        ax.plot(
            1e3 * f.points[:, 0], 1e3 * f.points[:, 1], "-", color="C0", lw=1.5, label="analytic" if k == 0 else None
        )
        ax.plot(
            1e3 * pts[:, 0],
            1e3 * pts[:, 1],
            "--",
            color="C3",
            lw=1.2,
            label=f"MuJoCo ({study.convergence_elements[-1] if study.convergence_elements else study.elements} el.)"
            if k == 0
            else None,
        )
    b = fine.held_shape.boundary(360)
    ax.fill(1e3 * b[:, 0], 1e3 * b[:, 1], color="C1", alpha=0.3, label="object (analytic pose)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"{case.name}, preload {1e3 * preload:+.2f} mm: grip")
    ax.legend(loc="best", fontsize=8)
    files.append(save_figure(fig, out_dir / "grip.png").name)

    fig, axes = figure(2, 1, figsize=(7, 5.5), sharex=True)
    for k, (ax, name) in enumerate(zip(axes, ("upper", "lower"))):
        f = fine.fingers[k]
        n = f.normal_force
        on = n > 0
        ax.plot(1e3 * f.s[on], n[on], "o", ms=4, color="C0", label=f"analytic (per node, {len(f.s) - 1} el.)")
        c = finest.contacts
        sel = c.finger == k
        ax.plot(1e3 * c.s[sel], c.normal_force[sel], "x", ms=7, color="C3", label="MuJoCo (per contact)")
        ax.set_ylabel(f"{name}: normal force (N)")
        ax.legend(fontsize=8)
    axes[0].set_title("contact force along the fingers")
    axes[1].set_xlabel("arc length s (mm)")
    files.append(save_figure(fig, out_dir / "contact_force.png").name)

    fig, ax = figure(figsize=(7, 4))
    ax.plot(1e3 * pull_an.displacement, pull_an.force, "-o", ms=3, label=f"analytic ({pull_an.outcome})")
    if sim.pull_x is not None:
        ax.plot(1e3 * sim.pull_x.displacement, sim.pull_x.force, "-", label="MuJoCo pull along -x")
    ax.set_xlabel("object displacement along -x (mm)")
    ax.set_ylabel("pull force (N)")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.set_title("axial pull-out")
    ax.legend(fontsize=8)
    files.append(save_figure(fig, out_dir / "pullout.png").name)

    fig, ax = figure(figsize=(6, 4))
    ax.plot(study.analytic_elements, [g.normal_force_total for g in grips], "o-", label="analytic")
    ax.plot([study.elements, *study.convergence_elements], [r.normal_force_total for r in conv], "s-", label="MuJoCo")
    ax.set_xscale("log")
    ax.set_xlabel("elements per finger")
    ax.set_ylabel("total normal force (N)")
    ax.set_title("convergence")
    ax.legend(fontsize=8)
    files.append(save_figure(fig, out_dir / "convergence.png").name)
    return files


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


def _fmt(v) -> str:
    return "n/a" if v is None else f"{100 * v:+.2f}%"


def table(results: list[dict]) -> list[str]:
    """The terminal table: one row per case and preload, relative differences sim vs analytic."""
    head = (f"{'case':32s} {'preload':>8s} {'shape':>9s} {'contact up':>11s} {'contact lo':>11s} "
            f"{'N_total':>9s} {'F_z':>9s} {'F_x':>9s}  ok")
    rows = [head, "-" * len(head)]
    for r in results:
        if "error" in r:
            rows.append(f"{r['case']:32s} {1e3 * r['preload']:+7.2f}m  failed: {r['error']}")
            continue
        m = r["metrics"]
        mark = lambda k: " " if m[k]["pass"] else "*"  # noqa: E731
        rows.append(
            f"{r['case']:32s} {1e3 * r['preload']:+7.2f}m "
            f"{100 * m['shape_L']['value']:8.3f}%{mark('shape_L')}"
            f"{_fmt(m['contact_length_upper']['value']):>10s}{mark('contact_length_upper')}"
            f"{_fmt(m['contact_length_lower']['value']):>10s}{mark('contact_length_lower')}"
            f"{_fmt(m['normal_force_total']['value']):>8s}{mark('normal_force_total')}"
            f"{_fmt(m['holding_force_z']['value']):>8s}{mark('holding_force_z')}"
            f"{_fmt(m['pullout_force_x']['value']):>8s}{mark('pullout_force_x')}"
            f"  {'yes' if r['pass'] else 'NO'}"
        )
    rows.append("(* outside its target; shape in % of L; the rest sim / analytic - 1)")
    rows += [line for r in results for line in held_lines(r)]
    return rows


def held_lines(r: dict) -> list[str]:
    """What a held object needs from its holder, and the triangle's non-rollover check (eq. 33)."""
    out = []
    h = r.get("holder")
    if h and h["mu_needed_analytic"] is not None and h["mu_needed_simulation"] is not None:
        out.append(
            f"{r['case']}: held at its pose; the holder pushes ({h['analytic'][0]:+.3g}, {h['analytic'][1]:+.3g}) N "
            f"analytic, ({h['simulation'][0]:+.3g}, {h['simulation'][1]:+.3g}) N sim: friction alone holds it "
            f"only for mu >= {h['mu_needed_analytic']:.3f} / {h['mu_needed_simulation']:.3f} "
            f"(case mu {r['friction']:g})"
        )
    roll = r.get("rollover")
    if roll:
        parts = [
            f"{who} margin {v['margin']:+.3g} N ({'holds' if v['holds'] else 'ROLLS'})"
            for who, v in (("analytic", roll["analytic"]), ("sim", roll["simulation"]))
            if v
        ]
        out.append(f"{r['case']}: non-rollover (thesis eq. 33): " + ("; ".join(parts) if parts else "no load"))
    return out


def _markdown(report: dict) -> str:
    lines = [
        "# leafgrip validation report",
        "",
        f"Study: `{report['study']['source']}`; {len(report['results'])} runs; "
        f"all within targets: **{'yes' if report['pass'] else 'no'}**.",
        "",
        "How to read it: each row compares the MuJoCo grip with the analytic prediction of the same grip "
        "(same stroke, the object's pose found by both). Shape compares the finest runs of both; contact "
        "lengths and N_total compare both sides extrapolated to infinitely many elements (Richardson, the "
        "order observed over the resolutions). F_z is the finest simulation run's sliding force along z, "
        "carried to the extrapolated N by Coulomb's law, against mu N of the extrapolated analytic grip; F_x "
        "compares the pull-outs of the reported (coarsest) runs, and only where both let the object out. "
        "Plots and the clip of each run are in its folder.",
        "",
        "```",
        *table(report["results"]),
        "```",
        "",
    ]
    for r in report["results"]:
        if "error" in r:
            lines += [f"## {r['case']}, preload {1e3 * r['preload']:+.3f} mm", "", f"Failed: {r['error']}", ""]
            continue
        lines += [
            f"## {r['case']}, preload {1e3 * r['preload']:+.3f} mm",
            "",
            "| metric | sim vs analytic | target | within |",
            "|---|---|---|---|",
        ]
        for k, m in r["metrics"].items():
            v = (
                "n/a"
                if m["value"] is None
                else (f"{100 * m['value']:.3f}% of L" if k == "shape_L" else f"{100 * m['value']:+.2f}%")
            )
            lines.append(f"| {k} | {v} | {100 * m['target']:g}% | {'yes' if m['pass'] else 'no'} |")
        a, s = r["analytic"], r["simulation"]
        lines += [
            "",
            f"N_total analytic {', '.join(f'{v:.4g}' for v in a['normal_force_total'])} N at "
            f"{a['elements']} elements (extrapolated {a['normal_force_extrapolated']:.4g} N); MuJoCo "
            f"{', '.join(f'{v:.4g}' for v in s['normal_force_total'])} N at {s['elements']} elements.",
            *_fz_line(r["metrics"]["holding_force_z"], s["elements"][-1]),
            f"Pull-out: {r['metrics']['pullout_force_x'].get('note', '')}.",
            *[f"{line}." for line in held_lines(r)],
            "Strength: "
            + ", ".join(
                f"{k} {v['max_stress'] / 1e6:.0f} MPa (margin {v['margin']:.2f})" for k, v in r["strength"].items()
            )
            + ".",
            "",
        ]
        folder = r["folder"]
        lines += [
            f"![grip]({folder}/grip.png) ![contact force]({folder}/contact_force.png)",
            f"![pull-out]({folder}/pullout.png) ![convergence]({folder}/convergence.png)",
            "",
        ]
    return "\n".join(lines)


def run_study(study: Study, out: str | Path | None, progress=None, force: bool = False) -> dict:
    """Run every case and preload of ``study``; write the report folder ``out`` (None: no files).

    Nothing is lost (sim.reportdir.ReportFolder): ``out`` must be new, empty or an earlier report
    (``force``: any folder or file but the current folder and those above it), checked and locked
    before anything runs; the report is built beside it and swapped in whole only when complete,
    so a failed, interrupted or killed run leaves the earlier report as it was."""
    folder = None
    if out is not None:
        if study.clips:
            from ..sim.render import check_renderer

            check_renderer()
        folder = ReportFolder(out, force)
        for note in folder.open():
            if progress is not None:
                progress(note)
    try:
        results = []
        for case in study.cases:
            for preload in case.preloads:
                name = run_folder(case.name, preload)
                case_dir = None
                if folder is not None:
                    case_dir = folder.build / name
                    case_dir.mkdir(parents=True)
                try:
                    r = run_case(case, preload, study, case_dir, progress)
                except SimulationError as err:
                    r = _failed(case, preload, with_settings_hint(err, "validate"))
                except (ConvergenceError, ParameterError) as err:
                    r = _failed(case, preload, err)
                r["folder"] = name
                results.append(r)
        report = {
            "study": {
                "source": study.source,
                "elements": study.elements,
                "convergence_elements": list(study.convergence_elements),
                "analytic_elements": list(study.analytic_elements),
                "pullout_steps": study.pullout_steps,
                "targets": study.targets.__dict__,
                "cases": [_case_inputs(c) for c in study.cases],
            },
            "versions": _versions(),
            "settings": dict(study.simulation.__dict__),
            "results": results,
            "pass": all(r["pass"] for r in results),
        }
        if folder is not None:
            (folder.build / "report.json").write_text(json.dumps(report, indent=2, default=_json_default))
            (folder.build / "summary.md").write_text(_markdown(report))
            folder.commit()
        return report
    finally:
        if folder is not None:
            folder.close()


def _failed(case: Case, preload: float, err: Exception) -> dict:
    return {
        "case": case.name,
        "preload": preload,
        "error": f"{type(err).__name__}: {err}",
        "metrics": {},
        "pass": False,
        "files": [],
    }


def _case_inputs(c: Case) -> dict:
    cfg = c.config
    return {
        "name": c.name,
        "model": cfg.model,
        "y0": cfg.y0,
        "stroke": cfg.stroke,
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
            "phi0_deg": None if cfg.lower.phi0 is None else math.degrees(cfg.lower.phi0),
            "reinforcements": [[r.start, r.end, r.factor] for r in cfg.lower.finger.reinforcements],
        },
        "preloads": list(c.preloads),
        "friction": c.friction,
        "object_density": c.object_density,
        "strip": c.strip.__dict__,
    }


def _json_default(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(type(o).__name__)
