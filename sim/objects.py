"""The held object: a rigid prism of depth w whose cross-section is an analytic shape (or fit)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analytic.contact import Ellipse, Polygon
from ..analytic.errors import ParameterError, require_finite, require_positive

ELLIPSE_SIDES = 256
"""Sides of the convex mesh prism of a non-circular ellipse: the inscribed polygon sags by
a (1 - cos(pi / 256)) = 7.5e-5 a between its vertices (1.5 um for a 20 mm semi-axis)."""


@dataclass(frozen=True)
class GraspObject:
    """A rigid prism held by the fingers.

    shape: an ``analytic`` Ellipse (circle: equal semi-axes) or Polygon (convex), in m, at the pose
    where it is placed. density: kg/m^3 (mass and inertia follow from it). friction: Coulomb mu of
    the finger-object contact. depth: m along z (None: the strip width w).
    """

    shape: Ellipse | Polygon
    density: float = 1200.0
    friction: float = 0.5
    depth: float | None = None

    def __post_init__(self):
        if isinstance(self.shape, Polygon):
            v = np.asarray(self.shape.vertices, dtype=float)
            if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3 or not np.all(np.isfinite(v)):
                raise ParameterError("shape.vertices", np.shape(v), "(K, 2) finite vertices, K >= 3")
            if not self.shape.is_convex():
                raise ParameterError("shape.vertices", "a non-convex polygon", "a convex polygon")
        elif not isinstance(self.shape, Ellipse):
            raise ParameterError("shape", type(self.shape).__name__, "an analytic Ellipse or Polygon")
        object.__setattr__(self, "density", require_positive("density", self.density))
        mu = require_finite("friction", self.friction)
        if not 0.0 <= mu <= 5.0:
            raise ParameterError("friction", self.friction, "in [0, 5]")
        object.__setattr__(self, "friction", mu)
        if self.depth is not None:
            object.__setattr__(self, "depth", require_positive("depth", self.depth))

    @classmethod
    def from_fit(cls, fit, density: float = 1200.0, friction: float = 0.5, depth: float | None = None):
        """The object of an ``analytic`` fit (EllipseFit, RectangleFit, TriangleFit) at its fitted pose."""
        geometry = getattr(fit, "geometry", None)
        if geometry is None:
            raise ParameterError("fit", type(fit).__name__, "an analytic EllipseFit, RectangleFit or TriangleFit")
        return cls(geometry, density, friction, depth)

    @property
    def kind(self) -> str:
        """"circle", "ellipse", "rectangle", "triangle" or "polygon"."""
        if isinstance(self.shape, Ellipse):
            a, b = self.shape.semi_axes
            return "circle" if abs(a - b) <= 1e-12 * max(a, b) else "ellipse"
        v = np.asarray(self.shape.vertices, dtype=float)
        if len(v) == 3:
            return "triangle"
        if len(v) == 4:
            e = np.roll(v, -1, axis=0) - v
            if np.all(np.abs(np.sum(e * np.roll(e, -1, axis=0), axis=1)) <= 1e-9 * np.sum(e * e, axis=1)):
                return "rectangle"
        return "polygon"

    @property
    def center(self) -> np.ndarray:
        """Centre of the cross-section (area centroid), m."""
        if isinstance(self.shape, Ellipse):
            return np.asarray(self.shape.center, dtype=float)
        return self.shape.centroid

    def outline_local(self) -> np.ndarray:
        """Cross-section vertices (K, 2) relative to ``center``, m (the ellipse as its mesh polygon)."""
        if isinstance(self.shape, Ellipse):
            a, b = self.shape.semi_axes
            t = np.linspace(0.0, 2 * np.pi, ELLIPSE_SIDES, endpoint=False)
            c, s = np.cos(self.shape.angle), np.sin(self.shape.angle)
            u, v = a * np.cos(t), b * np.sin(t)
            return np.column_stack([c * u - s * v, s * u + c * v])
        return np.asarray(self.shape.vertices, dtype=float) - self.center

    def placed(self, dx: float, dy: float, rotation: float):
        """The cross-section moved by (dx, dy) (m) and turned by ``rotation`` (rad, counter-clockwise)
        about its centre: an analytic shape for ``measure_contact``."""
        c, s = np.cos(rotation), np.sin(rotation)
        if isinstance(self.shape, Ellipse):
            cx, cy = self.shape.center
            return Ellipse((cx + dx, cy + dy), self.shape.semi_axes, self.shape.angle + rotation)
        rot = np.array([[c, -s], [s, c]])
        return Polygon(self.outline_local() @ rot.T + self.center + np.array([dx, dy]))

    def extent_x(self) -> float:
        """Width of the cross-section along x, m."""
        p = self.outline_local()
        return float(np.ptp(p[:, 0]))
