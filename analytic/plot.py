"""Headless plots of bend lines, written atomically. Figures are ``matplotlib.figure.Figure``
objects made without pyplot: they render with the Agg canvas whatever backend the caller's
process uses, and nothing here switches that backend."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from .outputs import check_output_file

PLOT_SUFFIXES = (".png", ".pdf", ".svg")


def figure(rows: int = 1, cols: int = 1, figsize=(7.5, 5.0), **kwargs):
    """A new (figure, axes) pair outside pyplot's figure manager: no GUI, no global state, freed
    with its last reference (``axes`` as ``Figure.subplots`` returns it)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    return fig, fig.subplots(rows, cols, **kwargs)


def save_figure(fig, path) -> Path:
    """Write ``fig`` to ``path`` through a temporary file in the same folder, so an interrupted or
    failed write never leaves a half-written file behind."""
    path = check_output_file(path, "out", PLOT_SUFFIXES)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=150, bbox_inches="tight")
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def _draw_support(ax, support, color):
    if support.angle is None:
        ax.plot(support.x, support.y, "o", ms=7, mfc="white", mec=color, mew=1.5, zorder=5)
    else:
        L = 0.04
        n = np.array([-np.sin(support.angle), np.cos(support.angle)])
        a, b = support.point - L * n, support.point + L * n
        ax.plot([a[0], b[0]], [a[1], b[1]], "-", color=color, lw=3, solid_capstyle="butt", zorder=5)


def _draw_gripper(ax, upper, lower):
    from .gripper import finger_crossings, gripping_zone

    crossings = finger_crossings(upper, lower)
    if crossings:
        c = np.asarray(crossings)
        ax.plot(c[:, 0], c[:, 1], "x", color="k", ms=9, mew=2, label="fingers cross: no gripping zone", zorder=6)
    else:
        zone = gripping_zone(upper, lower)
        ax.fill(zone[:, 0], zone[:, 1], color="#dbe9f6", lw=0, label="gripping zone", zorder=1)
    for bend, color, name in ((upper, "#1f4e9a", "upper finger"), (lower, "#b3402e", "lower finger")):
        ax.plot(bend.x, bend.y, color=color, lw=1.8, label=name, zorder=3)
        for r in bend.finger.reinforcements:
            m = (bend.s >= r.start * bend.length) & (bend.s <= r.end * bend.length)
            ax.plot(bend.x[m], bend.y[m], color=color, lw=5, alpha=0.6, solid_capstyle="butt", zorder=3)
        ax.plot([bend.base.x, bend.drive.x], [bend.base.y, bend.drive.y], ":", color=color, lw=0.8, zorder=2)
        _draw_support(ax, bend.base, color)
        _draw_support(ax, bend.drive, color)
    ax.axhline(0.0, color="0.6", lw=0.6, zorder=0)


def _finish(ax, fig, path, title):
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    return save_figure(fig, path)


def plot_bend_lines(upper, lower, path, title: str = "") -> Path:
    """Both fingers' bend lines with their supports, chords, reinforced segments and the gripping zone
    between the fingers' inner surfaces (centrelines offset by t/2)."""
    fig, ax = figure()
    _draw_gripper(ax, upper, lower)
    return _finish(ax, fig, path, title)


def plot_fit(upper, lower, fit, path, title: str = "") -> Path:
    """Bend lines, gripping zone, the fitted object and the parts of each finger surface in contact."""
    from .contact import finger_surfaces, measure_contact

    fig, ax = figure()
    _draw_gripper(ax, upper, lower)
    b = np.vstack([fit.boundary, fit.boundary[:1]])
    ax.fill(b[:, 0], b[:, 1], color="#f2c14e", alpha=0.45, lw=0, zorder=2)
    ax.plot(b[:, 0], b[:, 1], color="#8a6d1d", lw=1.2, label=f"fitted {fit.shape}", zorder=4)
    surfaces = finger_surfaces(upper, lower)
    m = measure_contact(fit.geometry, *surfaces, fit.delta_c, fit.delta_p)
    for k, (surface, d) in enumerate(zip(surfaces, m.clearances)):
        pts = np.where((np.abs(d) <= fit.delta_c)[:, None], surface.points, np.nan)
        ax.plot(
            pts[:, 0],
            pts[:, 1],
            color="#2a9d3f",
            lw=4,
            solid_capstyle="butt",
            zorder=5,
            label=f"contact ({m.contact_length:.4g} in all)" if k == 0 else None,
        )
    return _finish(ax, fig, path, title)
