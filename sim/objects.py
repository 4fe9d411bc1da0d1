"""The held object: a rigid prism of depth w whose cross-section is an analytic shape (or fit)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analytic.contact import Ellipse, Polygon
from ..analytic.errors import ParameterError, require_finite, require_positive


@dataclass(frozen=True)
class GraspObject:
    """A rigid prism held by the fingers.

    shape: an ``analytic`` Ellipse (circle: equal semi-axes) or Polygon (convex), in m, at the pose
    where it is placed. density: kg/m^3 (mass and inertia follow from it). friction: Coulomb mu of
    the finger-object contact. depth: m along z (None: the strip width w). Its geometry (kind,
    centroid, outline, moved copies) is the shape's own (``analytic.contact``).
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
