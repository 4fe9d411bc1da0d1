"""The design report: the best design and its numbers, the MuJoCo check of it (contact length and
N_total of the simulated grip against the prediction), plots (object 2 in the gripped lens with
its contact; the Pareto front), a study file of the chosen design that ``leafgrip validate`` runs as
it is, ``design.json`` and ``summary.md``; built in a temporary folder and swapped in whole.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..analytic.contact import Ellipse
from ..analytic.plot import figure, save_figure
from .evaluate import Evaluation
from .search import DesignResult

SCHEMA = "leafgrip-design/1"
CHECK_ELEMENTS = 80
"""Elements per finger of the MuJoCo check (a graded mesh from the exact grip)."""
CHECK_SETTLE_TIME = 40.0
"""s simulated per settle before the check gives up: long, soft fingers at a small stroke settle
slowly (an earlier circle-60mm design's 137 mm Model 1 fingers at 0.072 L did not within the default
10 s; they did within 40 s, in 18 s of wall time)."""
CHECK_TOLERANCE = 0.05
"""The MuJoCo check passes where its contact length and N_total are within this of the prediction."""


@dataclass(frozen=True)
class SimulationCheck:
    """The best design's grip in MuJoCo against its prediction (SI): contact length (both fingers,
    m) and N_total (N) on both sides and their relative differences; ``passed`` within
    CHECK_TOLERANCE; ``elements`` per finger; ``message`` where the simulation failed."""

    elements: int
    contact_length_predicted: float
    contact_length_simulated: float | None
    normal_force_predicted: float
    normal_force_simulated: float | None
    contact_length_rel: float | None
    normal_force_rel: float | None
    passed: bool
    message: str = ""


def check_in_mujoco(result: DesignResult, elements: int = CHECK_ELEMENTS, object_density: float = 1200.0):
    """Simulate the best design's grip of object 2 (flex-rod fingers, graded mesh from its exact
    grip, the object free) and compare its contact length and N_total with the prediction."""
    from dataclasses import replace

    from ..sim.errors import SimulationError
    from ..sim.mesh import grip_grading
    from ..sim.objects import GraspObject
    from ..sim.protocol import simulate_grip
    from ..sim.settings import SimSettings

    best = result.best
    problem = result.problem
    config = best.design.config(problem)
    predicted_c, predicted_n = best.contact_length, best.normal_force_total
    try:
        sim = simulate_grip(
            config,
            GraspObject(best.placed, density=object_density, friction=problem.requirements.friction),
            replace(SimSettings(), elements=elements, mesh="graded", settle_time_limit=CHECK_SETTLE_TIME),
            preload=best.design.preload,
            pulls=False,
            grading=grip_grading(best.grip),
        )
    except SimulationError as err:
        return SimulationCheck(elements, predicted_c, None, predicted_n, None, None, None, False, str(err))
    c, n = float(sum(sim.contact_lengths)), float(sim.normal_force_total)
    dc = c / predicted_c - 1.0 if predicted_c > 0 else None
    dn = n / predicted_n - 1.0 if predicted_n > 0 else None
    passed = dc is not None and dn is not None and abs(dc) <= CHECK_TOLERANCE and abs(dn) <= CHECK_TOLERANCE
    return SimulationCheck(elements, predicted_c, c, predicted_n, n, dc, dn, passed)


def study_toml(result: DesignResult) -> str:
    """A validation study of the best design gripping object 2 as placed (``leafgrip validate
    STUDY`` runs it as it is): one case, the free object, the design's strip and preload."""
    best, problem = result.best, result.problem
    d, s = best.design, problem.strip
    shape = best.placed
    lines = [
        f"# The design of {problem.name} (leafgrip design): object 2, a {problem.target.shape}, as placed.",
        "[study]",
        "elements = 40",
        "convergence_elements = [80, 160]",
        "analytic_elements = [40, 80, 160]",
        "",
        "[simulation]",
        f"settle_time_limit = {CHECK_SETTLE_TIME!r}  # s, as the MuJoCo check: long, soft fingers settle slowly",
        "",
        "[strips.design]",
        f"width = {d.width!r}",
        f"thickness = {d.thickness!r}",
        f"length = {d.length!r}",
        f"youngs_modulus = {s.youngs_modulus!r}",
        f"density = {s.density!r}",
        f"yield_strength = {s.yield_strength!r}",
        "",
        "[[cases]]",
        f'name = "{_case_name(problem.name)}"',
        f'model = "{d.model_name}"',
        f"y0_L = {d.y0_L!r}",
    ]
    if d.model == 2:
        lines.append(f"phi0_deg = {d.phi0_deg!r}")
    lines += [
        f"stroke_L = {d.stroke_L!r}",
        f"reinforcements = {[list(seg) for seg in d.segments]!r}",
        f'arrangement = "{d.arrangement}"',
        f'shape = "{problem.target.shape}"',
        f"preloads_L = [{d.preload_L!r}]",
        'strip = "design"',
        f"friction = {problem.requirements.friction!r}",
        'pose = "free"',
        "",
        "[cases.object]",
    ]
    if isinstance(shape, Ellipse):
        lines += [
            f"center_m = {[float(v) for v in shape.center]!r}",
            f"semi_axes_m = {[float(v) for v in shape.semi_axes]!r}",
            f"angle_deg = {math.degrees(shape.angle)!r}",
        ]
    elif shape is not None:
        lines.append(f"vertices_m = {np.asarray(shape.vertices).tolist()!r}")
    return "\n".join(lines) + "\n"


def _case_name(name: str) -> str:
    safe = "".join(ch if ch.isalnum() or ch in "-_." else "-" for ch in name).strip("-.") or "design"
    return safe[:60]


def plot_design(best: Evaluation, path: Path, title: str) -> Path:
    """Object 2 in the gripped lens: both fingers (centrelines, surfaces) at the grip stroke, their
    unloaded bend lines dashed, the object where the grip leaves it and the surface in contact
    (docs/model.md's measure) highlighted."""
    g = best.grip
    fig, ax = figure(figsize=(7.5, 5.0))
    held = g.held_shape if g.held_shape is not None else g.shape
    b = held.boundary() if hasattr(held, "boundary") else np.vstack([held.vertices, held.vertices[:1]])
    ax.fill(b[:, 0] * 1e3, b[:, 1] * 1e3, color="#f2c14e", alpha=0.45, lw=0, zorder=2)
    ax.plot(b[:, 0] * 1e3, b[:, 1] * 1e3, color="#8a6d1d", lw=1.2, label="object 2 as gripped", zorder=4)
    intervals = g.contact_intervals
    for k, (f, color, name) in enumerate(zip(g.fingers, ("#1f4e9a", "#b3402e"), ("upper", "lower"))):
        ax.plot(f.points[:, 0] * 1e3, f.points[:, 1] * 1e3, color=color, lw=1.6, label=f"{name} finger", zorder=3)
        ax.plot(f.surface[:, 0] * 1e3, f.surface[:, 1] * 1e3, color=color, lw=0.6, alpha=0.6, zorder=3)
        for j, (a, c) in enumerate(intervals[k]):
            m = (f.s >= a) & (f.s <= c)
            ax.plot(
                f.surface[m, 0] * 1e3,
                f.surface[m, 1] * 1e3,
                color="#2a9d3f",
                lw=4,
                solid_capstyle="butt",
                zorder=5,
                label=f"contact ({1e3 * best.contact_length:.2f} mm in all)" if k == 0 and j == 0 else None,
            )
    ax.axhline(0.0, color="0.6", lw=0.6, zorder=0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title, fontsize=9)
    return save_figure(fig, path)


def plot_front(result: DesignResult, path: Path) -> Path:
    """The Pareto front: contact length against holding force F_z, coloured by peak stress, the
    best design marked."""
    fig, ax = figure(figsize=(7.0, 4.5))
    front = result.front
    if front:
        c = np.array([1e3 * e.contact_length for e in front])
        fz = np.array([e.holding_force_z for e in front])
        s = np.array([e.peak_stress / 1e6 for e in front])
        art = ax.scatter(c, fz, c=s, cmap="viridis", s=22, zorder=3)
        fig.colorbar(art, ax=ax, label="peak bending stress (MPa)")
    b = result.best
    if b.feasible:
        ax.plot(1e3 * b.contact_length, b.holding_force_z, "r*", ms=14, label="best (most contact)", zorder=4)
    req = result.problem.requirements.holding_force_z
    if req is not None:
        ax.axhline(req, color="r", lw=0.8, ls="--", label=f"required F_z {req:g} N")
    ax.set_xlabel("contact length, both fingers (mm)")
    ax.set_ylabel("holding force F_z = mu N_total (N)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(f"{len(front)} designs no other beats in contact, F_z and stress at once", fontsize=9)
    return save_figure(fig, path)


def problem_dict(problem) -> dict:
    return {
        "name": problem.name,
        "object": problem.target.to_dict(),
        "requirements": asdict(problem.requirements),
        "strip": {k: (asdict(v) if hasattr(v, "__dataclass_fields__") else v) for k, v in vars(problem.strip).items()},
        "space": {k: (asdict(v) if hasattr(v, "__dataclass_fields__") else v) for k, v in vars(problem.space).items()},
        "search": asdict(problem.search),
    }


def summary_text(result: DesignResult, check: SimulationCheck | None) -> str:
    b, p = result.best, result.problem
    d = b.design
    lines = [f"# leafgrip design: {p.name}", ""]
    lines.append(
        f"Object 2: {p.target.shape} {_size_text(p.target)}; friction {p.requirements.friction:g}"
        + (f", F_z >= {p.requirements.holding_force_z:g} N" if p.requirements.holding_force_z is not None else "")
        + f", safety factor {p.requirements.safety_factor:g} on {p.strip.yield_strength / 1e6:.0f} MPa."
    )
    lines.append(
        f"{result.evaluations} designs evaluated in {result.seconds:.1f} s on {result.jobs} workers "
        f"({result.rate:.1f} per second per worker)."
    )
    lines.append("")
    if not b.feasible:
        lines += [
            "**No design within the bounds meets the requirements.** The least infeasible one "
            f"misses `{b.binding}` (violations: {', '.join(f'{k} {v:.3g}' for k, v in b.violations.items())})"
            + (f": {b.message}" if b.message else "."),
            "",
        ]
    lines += [
        "| | |",
        "|---|---|",
        f"| model | {d.model} ({d.model_name}), {d.arrangement} |",
        f"| y0 | {d.y0_L:.4f} L = {1e3 * d.y0_L * d.length:.3f} mm |",
    ]
    if d.model == 2:
        lines.append(f"| phi0 | {d.phi0_deg:.3f} deg |")
    lines += [
        f"| stroke | {d.stroke_L:.4f} L = {1e3 * d.stroke_L * d.length:.3f} mm |",
        f"| grip preload | {d.preload_L:+.5f} L = {1e3 * d.preload:+.3f} mm |",
        f"| strip | {1e3 * d.length:.2f} x {1e3 * d.width:.2f} x {1e3 * d.thickness:.3f} mm |",
        f"| reinforced segments | {', '.join(f'[{a:.3f}, {c:.3f}] L x{f:.3g}' for a, c, f in d.segments) or 'none'} |",
        f"| contact length | {1e3 * b.contact_length:.3f} mm ({1e3 * b.contact_lengths[0]:.3f} / "
        f"{1e3 * b.contact_lengths[1]:.3f}) |",
        f"| N_total | {b.normal_force_total:.4g} N |",
        f"| F_z = mu N_total | {b.holding_force_z:.4g} N |",
        f"| peak bending stress | {b.peak_stress / 1e6:.1f} MPa (allowed {b.stress_allowed / 1e6:.1f}) |",
        f"| object turn | {math.degrees(b.turn):.3f} deg, {'stable' if b.stable else 'unstable'} |",
        "",
    ]
    if check is not None:
        if check.contact_length_simulated is None or check.contact_length_rel is None or check.normal_force_rel is None:
            lines.append(f"MuJoCo check ({check.elements} elements): the simulation failed: {check.message}")
        else:
            lines.append(
                f"MuJoCo check ({check.elements} elements, graded): contact {1e3 * check.contact_length_simulated:.3f} "
                f"mm ({100 * check.contact_length_rel:+.2f}%), N_total {check.normal_force_simulated:.4g} N "
                f"({100 * check.normal_force_rel:+.2f}%): {'within' if check.passed else 'NOT within'} "
                f"{100 * CHECK_TOLERANCE:.0f}% of the prediction."
            )
        lines.append("")
    lines += [
        "Files: `design.png` (object 2 in the lens), `front.png` (Pareto front), `study.toml` "
        "(`leafgrip validate study.toml`), `design.json`."
    ]
    return "\n".join(lines) + "\n"


def _size_text(target) -> str:
    if target.shape == "circle":
        return f"{1e3 * target.dimensions[0]:.2f} mm across"
    if target.shape == "triangle":
        return "vertices " + ", ".join(f"({1e3 * x:.1f}, {1e3 * y:.1f})" for x, y in target.vertices) + " mm"
    return f"{1e3 * target.dimensions[0]:.2f} x {1e3 * target.dimensions[1]:.2f} mm"


def write_design_report(result: DesignResult, out, check: SimulationCheck | None = None, force: bool = False) -> Path:
    """The design report in folder ``out`` (replaced whole, as ``leafgrip validate`` replaces its
    report; see ``validation.reportdir``)."""
    from ..validation.reportdir import ReportFolder

    with ReportFolder(out, force) as folder:
        build = folder.build
        assert build is not None
        files = []
        if result.best.grip is not None:
            plot_design(result.best, build / "design.png", f"{result.problem.name}: the best design's grip")
            files.append("design.png")
        plot_front(result, build / "front.png")
        files.append("front.png")
        if result.best.feasible:
            (build / "study.toml").write_text(study_toml(result))
            files.append("study.toml")
        data = {
            "schema": SCHEMA,
            "problem": problem_dict(result.problem),
            "feasible": result.feasible,
            "binding": result.binding,
            "best": result.best.to_dict(),
            "by_layout": [e.to_dict() for e in result.by_layout],
            "front": [e.to_dict() for e in result.front],
            "evaluations": result.evaluations,
            "seconds": result.seconds,
            "jobs": result.jobs,
            "evaluations_per_second_per_worker": result.rate,
            "simulation_check": None if check is None else asdict(check),
            "files": files,
        }
        (build / "design.json").write_text(json.dumps(data, indent=2, default=float) + "\n")
        (build / "summary.md").write_text(summary_text(result, check))
        folder.commit()
    return folder.out
