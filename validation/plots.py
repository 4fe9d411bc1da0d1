"""The pictures of a validation case, drawn on figures made without pyplot (no backend is chosen
or switched here) and written atomically."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analytic.exact_grip import ExactGrip
from ..analytic.grip import GripPrediction
from ..analytic.plot import figure, save_figure
from ..analytic.pullout import PulloutCurve
from ..sim.results import GripResult
from .study import Case, Study


def case_plots(
    case: Case,
    preload: float,
    exact: ExactGrip,
    grips: list[GripPrediction],
    conv: list[GripResult],
    pull_an: PulloutCurve,
    study: Study,
    out_dir: Path,
) -> list[str]:
    """The plots of one case into ``out_dir``: the grip (the exact grip's and the finest
    simulation's centrelines and the object), the contact force along the fingers (the exact grip's
    point forces and arc pressures, the finest discrete grip's node forces, MuJoCo's contacts), the
    pull-out curves and the convergence of N over elements against the exact grip's. ``grips``: the
    discrete grips by resolution; ``conv``: the simulated runs, the reported one (both pulls) first.
    Returns the file names written."""
    fine, finest, sim = grips[-1], conv[-1], conv[0]
    files = []
    fig, ax = figure(figsize=(7, 4.5))
    for k, (f, pts) in enumerate(zip(exact.fingers, finest.centerlines)):
        ax.plot(
            1e3 * f.points[:, 0],
            1e3 * f.points[:, 1],
            "-",
            color="C0",
            lw=1.5,
            label="exact grip" if k == 0 else None,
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
    b = exact.held_shape.boundary(360)
    ax.fill(1e3 * b[:, 0], 1e3 * b[:, 1], color="C1", alpha=0.3, label="object (exact grip's pose)")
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
        ax.plot(1e3 * f.s[on], n[on], "o", ms=3, color="C2", label=f"discrete (per node, {len(f.s) - 1} el.)")
        _exact_contact_forces(ax, exact.fingers[k])
        c = finest.contacts
        sel = c.finger == k
        ax.plot(1e3 * c.s[sel], c.normal_force[sel], "x", ms=7, color="C3", label="MuJoCo (per contact)")
        ax.set_ylabel(f"{name}: normal force (N)")
        ax.legend(fontsize=8)
    axes[0].set_title("contact force along the fingers")
    axes[1].set_xlabel("arc length s (mm)")
    files.append(save_figure(fig, out_dir / "contact_force.png").name)

    fig, ax = figure(figsize=(7, 4))
    ax.plot(
        1e3 * pull_an.displacement,
        pull_an.force,
        "-o",
        ms=3,
        label=f"analytic, {pull_an.method} grip ({pull_an.outcome})",
    )
    for run, style in ((finest, "-"), (sim, ":")) if finest is not sim else ((sim, "-"),):
        if run.pull_x is not None:
            ax.plot(
                1e3 * run.pull_x.displacement,
                run.pull_x.force,
                style,
                label=f"MuJoCo pull along -x, {run.settings.elements} elements",
            )
    ax.set_xlabel("object displacement along -x (mm)")
    ax.set_ylabel("pull force (N)")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.set_title("axial pull-out")
    ax.legend(fontsize=8)
    files.append(save_figure(fig, out_dir / "pullout.png").name)

    fig, ax = figure(figsize=(6, 4))
    ax.plot(study.analytic_elements, [g.normal_force_total for g in grips], "o-", color="C2", label="discrete grip")
    ax.axhline(exact.normal_force_total, color="C0", lw=1.2, label="exact grip")
    ax.plot([study.elements, *study.convergence_elements], [r.normal_force_total for r in conv], "s-", label="MuJoCo")
    ax.set_xscale("log")
    ax.set_xlabel("elements per finger")
    ax.set_ylabel("total normal force (N)")
    ax.set_title("convergence")
    ax.legend(fontsize=8)
    files.append(save_figure(fig, out_dir / "convergence.png").name)
    return files


def _exact_contact_forces(ax, finger) -> None:
    """The exact grip's point, corner and arc-end forces (N) as stems; arc pressures (N/m) on a
    second axis."""
    s, force = [], []
    for c in finger.contacts:
        if c.kind == "arc":
            s += [c.s_start, c.s_end]
            force += [c.force_start, c.force_end]
        else:
            s.append(c.s_start)
            force.append(c.force)
    if s:
        ax.plot(1e3 * np.array(s), force, "D", ms=6, mfc="none", color="C0", label="exact grip (point forces)")
    arcs = [c for c in finger.contacts if c.kind == "arc"]
    if arcs:
        twin = ax.twinx()
        for i, c in enumerate(arcs):
            twin.plot(
                1e3 * c.s, c.pressure, "-", color="C0", alpha=0.6, label="exact grip (arc pressure)" if i == 0 else None
            )
        twin.set_ylabel("arc pressure (N/m)")
        twin.legend(loc="upper right", fontsize=8)
