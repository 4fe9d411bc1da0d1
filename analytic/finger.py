"""Finger and support parameters: frozen dataclasses validated at construction.

Units: any consistent system (SI in the simulation; the thesis's nondimensional L = 1, EI = 1).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import ParameterError, require_finite, require_positive

MIN_SCALE, MAX_SCALE = 1e-100, 1e100
"""Bounds on the finger length (any unit) and, squared, on the force scale EI / L^2: inside them the
solver's squares, cubes and products stay finite in double precision."""
MIN_PIECE = 1e-6
"""Shortest uniform piece of a finger (fraction of L) that the rod solver resolves."""


@dataclass(frozen=True)
class Reinforcement:
    """A reinforced finger segment ``[start, end]`` (fractions of the finger length, thesis eq. 27-28).

    Its bending stiffness is ``factor * EI``; ``factor > 1`` stiffens, ``0 < factor < 1`` softens.
    """

    start: float
    end: float
    factor: float

    def __post_init__(self):
        start = require_finite("Reinforcement.start", self.start)
        end = require_finite("Reinforcement.end", self.end)
        factor = require_positive("Reinforcement.factor", self.factor)
        if not 0.0 <= start < 1.0:
            raise ParameterError("Reinforcement.start", self.start, "in [0, 1) (a fraction of the length)")
        if not 0.0 < end <= 1.0:
            raise ParameterError("Reinforcement.end", self.end, "in (0, 1] (a fraction of the length)")
        if end <= start:
            raise ParameterError("Reinforcement.end", self.end, f"> start = {start}")
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "end", end)
        object.__setattr__(self, "factor", factor)


@dataclass(frozen=True)
class Finger:
    """A leaf-spring finger: straight and unstressed before it is mounted.

    length: L (length unit). EI: bending stiffness of the plain strip (force * length^2).
    reinforcements: disjoint segments with stiffness ``factor * EI``. thickness: t, used only to
    offset the contact surface by t/2 from the centreline. width: w (out of plane), optional.
    youngs_modulus: E (force / length^2), optional. density: rho of the strip (mass / length^3),
    optional; the analytic side never needs it, the simulation takes the finger masses from it.
    """

    length: float
    EI: float
    reinforcements: tuple[Reinforcement, ...] = ()
    thickness: float = 0.0
    width: float | None = None
    youngs_modulus: float | None = field(default=None, compare=True)
    density: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "length", require_positive("length", self.length))
        object.__setattr__(self, "EI", require_positive("EI", self.EI))
        if not MIN_SCALE <= self.length <= MAX_SCALE:
            raise ParameterError(
                "length",
                self.length,
                f"in [{MIN_SCALE:g}, {MAX_SCALE:g}]",
                "its squares and cubes must stay finite in double precision",
            )
        force_scale = self.EI / self.length**2
        if not MIN_SCALE**2 <= force_scale <= MAX_SCALE**2:
            raise ParameterError(
                "EI",
                self.EI,
                f"such that EI / L^2 (here {force_scale:.3g}) is in [{MIN_SCALE**2:g}, {MAX_SCALE**2:g}]",
                "forces and energies must stay finite in double precision",
            )
        t = require_finite("thickness", self.thickness)
        if t < 0.0:
            raise ParameterError("thickness", self.thickness, ">= 0")
        if t >= self.length:
            raise ParameterError("thickness", self.thickness, f"< length = {self.length}")
        object.__setattr__(self, "thickness", t)
        if self.width is not None:
            object.__setattr__(self, "width", require_positive("width", self.width))
        if self.youngs_modulus is not None:
            object.__setattr__(self, "youngs_modulus", require_positive("youngs_modulus", self.youngs_modulus))
        if self.density is not None:
            object.__setattr__(self, "density", require_positive("density", self.density))
        segments = tuple(self.reinforcements)
        for i, r in enumerate(segments):
            if not isinstance(r, Reinforcement):
                raise ParameterError(f"reinforcements[{i}]", r, "a Reinforcement(start, end, factor)")
        ordered = sorted(segments, key=lambda r: r.start)
        for a, b in zip(ordered, ordered[1:]):
            if b.start < a.end:
                raise ParameterError(
                    "reinforcements",
                    segments,
                    "disjoint segments",
                    f"[{a.start}, {a.end}] overlaps [{b.start}, {b.end}]",
                )
        edges = [0.0] + [e for r in ordered for e in (r.start, r.end)] + [1.0]
        for a, b in zip(edges, edges[1:]):
            if 0.0 < b - a < MIN_PIECE:
                raise ParameterError(
                    "reinforcements",
                    segments,
                    f"segments and the gaps between them (and the finger ends) either 0 or >= {MIN_PIECE:g} L",
                    f"a piece [{a}, {b}] of the finger is {b - a:.3g} L long",
                )
        object.__setattr__(self, "reinforcements", tuple(ordered))

    @classmethod
    def from_strip(cls, length, width, thickness, youngs_modulus, reinforcements=(), density=None):
        """A finger cut from a strip: ``EI = E w t^3 / 12`` (length, width, thickness in m, E in Pa gives
        N m^2; density in kg/m^3)."""
        w = require_positive("width", width)
        t = require_positive("thickness", thickness)
        E = require_positive("youngs_modulus", youngs_modulus)
        try:
            return cls(
                length=length,
                EI=E * w * t**3 / 12.0,
                reinforcements=tuple(reinforcements),
                thickness=t,
                width=w,
                youngs_modulus=E,
                density=density,
            )
        except ParameterError as err:
            if err.parameter != "EI":
                raise
            raise ParameterError(
                "youngs_modulus",
                youngs_modulus,
                err.bound.replace("EI / L^2", "E w t^3 / (12 L^2)"),
                err.args[0].split("(")[-1].rstrip(")"),
            ) from None

    def pieces(self) -> tuple[tuple[float, float, float], ...]:
        """The finger as uniform pieces ``(s_start, s_end, stiffness factor)`` in fractions of L."""
        out = []
        s = 0.0
        for r in self.reinforcements:
            if r.start > s:
                out.append((s, r.start, 1.0))
            out.append((r.start, r.end, r.factor))
            s = r.end
        if s < 1.0:
            out.append((s, 1.0, 1.0))
        return tuple(out)

    def cell_stiffness(self, lo: float, hi: float) -> float:
        """Bending stiffness of the stretch [lo, hi] of the finger (length) as one cell: the harmonic
        mean of EI(s), which gives the cell's rotation under a uniform moment exactly."""
        if hi <= lo:
            return float(self.stiffness_at(lo))
        compliance = 0.0
        for a, b, z in self.pieces():
            overlap = min(hi, b * self.length) - max(lo, a * self.length)
            if overlap > 0:
                compliance += overlap / z
        return self.EI * (hi - lo) / compliance

    def stiffness_at(self, s) -> np.ndarray:
        """Bending stiffness EI(s) at arc length(s) s (length unit); at a segment edge the plain value."""
        frac = np.asarray(s, dtype=float) / self.length
        out = np.full(frac.shape, self.EI)
        for r in self.reinforcements:
            out = np.where((frac > r.start) & (frac < r.end), self.EI * r.factor, out)
        return out


@dataclass(frozen=True)
class Support:
    """An end support at ``(x, y)``. ``angle=None``: pinned (zero moment, angle free); a number: clamped
    at that tangent angle (radians, counter-clockwise from +x, the tangent pointing along increasing s)."""

    x: float
    y: float
    angle: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "x", require_finite("Support.x", self.x))
        object.__setattr__(self, "y", require_finite("Support.y", self.y))
        if self.angle is not None:
            object.__setattr__(self, "angle", require_finite("Support.angle", self.angle))

    @property
    def clamped(self) -> bool:
        return self.angle is not None

    @property
    def point(self) -> np.ndarray:
        return np.array([self.x, self.y])
