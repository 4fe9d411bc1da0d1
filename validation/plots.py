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
from .metrics import extrapolate, monotone
from .study import Case, Study


def case_plots(
    case: Case,
    preload: float,
    exact: ExactGrip,
    grips: list[GripPrediction],
    conv: list[GripResult],
    pull_an: PulloutCurve | None,
    study: Study,
    out_dir: Path,
) -> list[str]:
    """The plots of one case into ``out_dir``: the grip (the exact grip's and the finest
    simulation's centrelines and the object), the contact force along the fingers (the exact grip's
    point forces and arc pressures, the finest discrete grip's node forces, MuJoCo's contacts), the
    pull-out curves (where pulled: ``pull_an`` None, no pulls) and the convergence of N over elements
    against the exact grip's. ``grips``: the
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
            label=f"MuJoCo ({finest.settings.elements} el.)" if k == 0 else None,
        )
    b = exact.held_shape.boundary(360)
    ax.fill(1e3 * b[:, 0], 1e3 * b[:, 1], color="C1", alpha=0.3, label="object (exact grip's pose)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"{case.name}, preload {1e3 * preload:+.2f} mm: grip (exact and MuJoCo centrelines)")
    ax.legend(loc="best", fontsize=8)
    files.append(save_figure(fig, out_dir / "grip.png").name)

    title = f"{case.name}, preload {1e3 * preload:+.2f} mm"
    fig, axes = figure(2, 1, figsize=(7, 5.5), sharex=True)
    for k, (ax, name) in enumerate(zip(axes, ("upper", "lower"))):
        f = fine.fingers[k]
        h_d = f.s[-1] / (len(f.s) - 1)  # the discrete grip's element length: force per node / h
        n = f.normal_force
        on = n > 0
        ax.plot(1e3 * f.s[on], n[on] / h_d, "o", ms=3, color="C2", label=f"discrete grip, {len(f.s) - 1} el.")
        c = finest.contacts
        sel = c.finger == k
        h_s = finest.arc_lengths[k][-1] / finest.settings.elements
        ax.plot(
            1e3 * c.s[sel],
            c.normal_force[sel] / h_s,
            "x",
            ms=7,
            color="C3",
            label=f"MuJoCo, {finest.settings.elements} el.",
        )
        _exact_contact_forces(ax, exact.fingers[k])
        ax.set_ylabel(f"{name}: pressure (N/m)")
        ax.legend(fontsize=8, loc="upper left")
    axes[0].set_title(f"{title}: contact pressure along the fingers (force per element length)")
    axes[1].set_xlabel("arc length s (mm)")
    files.append(save_figure(fig, out_dir / "contact_force.png").name)

    if pull_an is not None:
        files.append(_pullout_plot(pull_an, finest, sim, title, out_dir))
    files.append(_convergence_plot(exact, grips, conv, study, title, out_dir))
    return files


def _pullout_plot(pull_an: PulloutCurve, finest: GripResult, sim: GripResult, title: str, out_dir: Path) -> str:
    """The analytic pull-out path and MuJoCo's x pulls (the finest and the reported run)."""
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
    ax.set_title(f"{title}: axial pull-out")
    ax.legend(fontsize=8)
    return save_figure(fig, out_dir / "pullout.png").name


def _convergence_plot(
    exact: ExactGrip, grips: list[GripPrediction], conv: list[GripResult], study: Study, title: str, out_dir: Path
) -> str:
    """N_total over the resolutions of both sides against the exact grip and its target band."""
    fig, ax = figure(figsize=(6.5, 4.2))
    reference = exact.normal_force_total
    band = study.targets.normal_force_rel
    ax.axhspan(
        reference * (1 - band), reference * (1 + band), color="C0", alpha=0.12, label=f"exact grip +-{100 * band:g}%"
    )
    ax.axhline(reference, color="C0", lw=1.2, label=f"exact grip {reference:.4g} N")
    sides = (
        ("discrete grip", study.analytic_elements, [g.normal_force_total for g in grips], "o-", "C2"),
        ("MuJoCo", [r.settings.elements for r in conv], [r.normal_force_total for r in conv], "s-", "C3"),
    )
    ticks: set[int] = set()
    for name, elements, values, style, colour in sides:
        steady = monotone(values)
        limit, order = extrapolate(values, elements) if steady else (values[-1], None)
        how = (f"extrapolated {limit:.4g} N, order {order:.2f}" if order is not None else "one resolution") + (
            "" if steady else "; NOT MONOTONE"
        )
        ax.plot(elements, values, style, color=colour, label=f"{name} ({how})")
        if order is not None:
            ax.plot([elements[-1], 2 * elements[-1]], [values[-1], limit], ":", color=colour)
            ax.plot([2 * elements[-1]], [limit], "*", ms=10, color=colour)
        ticks |= set(elements)
    ax.set_xscale("log")
    ax.set_xticks(sorted(ticks))
    ax.set_xticklabels([str(t) for t in sorted(ticks)])
    ax.minorticks_off()
    ax.set_xlabel("elements per finger (star: the extrapolation, drawn at twice the finest)")
    ax.set_ylabel("total normal force N_total (N)")
    ax.set_title(f"{title}: convergence of N_total")
    ax.legend(fontsize=7)
    return save_figure(fig, out_dir / "convergence.png").name


def _exact_contact_forces(ax, finger) -> None:
    """The exact grip's arc pressures (N/m) on ``ax``, its point, corner and arc-end forces (N) on a
    second axis."""
    s, force = [], []
    for c in finger.contacts:
        if c.kind == "arc":
            s += [c.s_start, c.s_end]
            force += [c.force_start, c.force_end]
        else:
            s.append(c.s_start)
            force.append(c.force)
    for i, c in enumerate(c for c in finger.contacts if c.kind == "arc"):
        ax.plot(1e3 * c.s, c.pressure, "-", color="C0", alpha=0.7, label="exact grip, arc pressure" if i == 0 else None)
    if s:
        twin = ax.twinx()
        twin.plot(1e3 * np.array(s), force, "D", ms=6, mfc="none", color="C0", label="exact grip, point forces")
        twin.set_ylabel("point force (N)")
        twin.set_ylim(bottom=0.0)
        twin.legend(loc="upper right", fontsize=8)
