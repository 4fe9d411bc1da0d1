"""Where a simulated finger's vertices go: evenly (``SimSettings(mesh="uniform")``) or by a density
taken from the analytic prediction of the same grip (``mesh="graded"``).

A finger of ``n`` cells has the bending vertices ``v_1 < ... < v_n`` inside (0, L) and one vertex
outside each end, mirrored about the support (``v_0 = -v_1``, ``v_{n+1} = 2 L - v_n``), so that the
clamped end edges stay centred on the supports. Each bending vertex owns the cell between the
midpoints of its two edges, the cells tile [0, L], and MuJoCo's rod stores the vertex's bending
stiffness as ``E I / (l0 + l1)``, the energy of a uniform curvature over that cell, whatever the
two edge lengths ``l0, l1`` (checked in ``sim.model.apply_reinforcements``).

The graded density is ``sqrt(|kappa| L + 1)`` (equal chord sag ``kappa h^2 / 8`` along the finger,
floored where it is straight), ``CONTACT_WEIGHT`` times more on the predicted contact arcs and
around force-carrying points (a corner pressing the finger), smoothed over ``SMOOTHING_L`` so that
neighbouring edges differ by a few per cent. The vertices are the density's quantiles
``(i - 1/2) / n``: the uniform mesh is the case of a constant density.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analytic.errors import ParameterError
from ..analytic.frozen import ReadOnlyArrays, freeze_arrays

CURVATURE_POWER = 0.5
"""The density goes as ``(|kappa| L + CURVATURE_FLOOR) ** CURVATURE_POWER``."""
CURVATURE_FLOOR = 1.0
"""Added to |kappa| L before the power: a straight part of the finger keeps the cells that a
curvature of 1 / L would have without it, instead of none (its chord sag is zero, its bending
error is not)."""
CONTACT_WEIGHT = 4.0
"""Density multiplier on the predicted contact arcs: the simulated normal force follows the
interference of finger and object, which the chord sag of the contact arc's edges changes."""
CONTACT_MARGIN_L = 0.01
"""The contact arcs are widened by this on each side (fraction of L): the simulated arc ends where
the analytic one does only to within a cell."""
SMOOTHING_L = 0.02
"""Width (fraction of L) of the Gaussian the density is smoothed with."""
GRID = 2001
"""Samples of the density along the finger."""


@dataclass(frozen=True)
class MeshGrading(ReadOnlyArrays):
    """A finger's vertex density: ``density`` (relative, > 0) at the arc lengths ``s`` from the
    base support (length units of the finger, ``s[0] = 0``, ``s[-1] = L``). Read-only arrays."""

    s: np.ndarray
    density: np.ndarray

    def __post_init__(self):
        s, rho = np.asarray(self.s, dtype=float), np.asarray(self.density, dtype=float)
        if s.ndim != 1 or s.shape != rho.shape or len(s) < 2:
            raise ParameterError("MeshGrading.s", s.shape, "a 1D array of >= 2 samples, as long as density")
        if not (np.all(np.isfinite(s)) and np.all(np.diff(s) > 0) and s[0] == 0.0):
            raise ParameterError("MeshGrading.s", s[:3], "increasing from 0")
        if not (np.all(np.isfinite(rho)) and np.all(rho > 0)):
            raise ParameterError("MeshGrading.density", float(np.min(rho)), "finite and > 0")
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "density", rho)
        freeze_arrays(self)

    @property
    def length(self) -> float:
        return float(self.s[-1])

    def vertices(self, n: int) -> np.ndarray:
        """The ``n + 2`` vertex arc lengths of a finger of ``n`` cells: the density's quantiles
        ``(i - 1/2) / n`` and the two mirrored end vertices (length)."""
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (self.density[1:] + self.density[:-1]) * np.diff(self.s))])
        inner = np.interp((np.arange(n) + 0.5) / n * cum[-1], cum, self.s)
        return np.concatenate([[-inner[0]], inner, [2.0 * self.length - inner[-1]]])


def uniform_vertices(n: int, length: float) -> np.ndarray:
    """The ``n + 2`` vertex arc lengths of the uniform mesh: cell centres ``(i - 1/2) L / n``."""
    return (np.arange(n + 2) - 0.5) * (length / n)


def grading(s: np.ndarray, kappa: np.ndarray, length: float, contact_arcs=(), contact_points=()) -> MeshGrading:
    """The graded density of one finger from its predicted curvature ``kappa`` (1/length) at the arc
    lengths ``s`` (from the base, length), its contact arcs ``(s_start, s_end)`` and the arc lengths
    ``contact_points`` of its force-carrying points (corners), each widened by CONTACT_MARGIN_L."""
    s, kappa = np.asarray(s, dtype=float), np.asarray(kappa, dtype=float)
    grid = np.linspace(0.0, length, GRID)
    rho = (np.abs(np.interp(grid, s, kappa)) * length + CURVATURE_FLOOR) ** CURVATURE_POWER
    margin = CONTACT_MARGIN_L * length
    on_contact = np.zeros(GRID, dtype=bool)
    for a, b in contact_arcs:
        on_contact |= (grid >= a - margin) & (grid <= b + margin)
    for p in contact_points:
        on_contact |= np.abs(grid - p) <= margin
    rho = rho * np.where(on_contact, CONTACT_WEIGHT, 1.0)
    return MeshGrading(grid, _smoothed(grid, rho, SMOOTHING_L * length))


def _smoothed(grid: np.ndarray, rho: np.ndarray, width: float) -> np.ndarray:
    """``rho`` convolved with a Gaussian of standard deviation ``width``, mirrored at both ends."""
    h = grid[1] - grid[0]
    half = int(np.ceil(3.0 * width / h))
    kernel = np.exp(-0.5 * (np.arange(-half, half + 1) * h / width) ** 2)
    padded = np.concatenate([rho[half:0:-1], rho, rho[-2 : -half - 2 : -1]])
    return np.convolve(padded, kernel / kernel.sum(), mode="valid")


def load_condition_grading(bend) -> MeshGrading:
    """The graded density of a finger's load condition (no object) from its ``BendLine``."""
    return grading(bend.s, bend.kappa, bend.finger.length)


def grip_grading(prediction) -> tuple[MeshGrading, MeshGrading]:
    """The graded densities of both fingers from an analytic grip: an ``ExactGrip`` (its curvature
    M / EI, its contacts' arcs and points) or a discrete ``GripPrediction`` (the curvature of its
    nodes, its contact arcs and the nodes that carry contact force)."""
    cfg = prediction.config
    out = []
    for k, f in enumerate(prediction.fingers):
        s = np.asarray(f.s, dtype=float)
        if hasattr(f, "contacts"):
            finger = cfg.finger if k == 0 or cfg.lower is None else cfg.lower.finger
            kappa = np.asarray(f.M) / finger.stiffness_at(s)
            arcs = [(c.s_start, c.s_end) for c in f.contacts if c.kind == "arc"]
            points = [c.s_start for c in f.contacts if c.kind != "arc"]
        else:
            kappa = np.gradient(np.unwrap(np.asarray(f.theta, dtype=float)), s)
            arcs = prediction.contact.contact_intervals[k]
            force = np.hypot(*np.asarray(f.contact_force).T)
            points = s[force > 1e-6 * max(float(np.max(force, initial=0.0)), 1e-300)]
        out.append(grading(s, kappa, float(s[-1]), arcs, points))
    return out[0], out[1]


__all__ = ["MeshGrading", "grading", "grip_grading", "load_condition_grading", "uniform_vertices"]
