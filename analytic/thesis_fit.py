"""The thesis's "Elliptical Objects Fitting" algorithm (chapter 4), reproduced as written.

Module 1 takes a range of points of each bend line; module 2 (``ellipse_fit``) fits the conic
``a x^2 + 2 b x y + c y^2 + 2 d x + 2 f y + g = 0`` with ``a = 1`` by least squares (eq. 16-21) and
reads centre and semi-axes from eq. 22-26, with the axes parallel to x and y and the semi-major axis
along x for strokes below 0.15 and along y above (section 4.3.3); module 3 locates the bend-line
points under the ellipse's x extent; module 4 builds ``data_iter2``: at each such x the ellipse's y
where the ellipse lies inside the bend line (``differenceY = |y_g| - |y_e| > 0``), the bend line's y
elsewhere, and fits again. A loop stops when at least ``exit_count`` points satisfy
``|differenceY| <= tol_y`` (section 4.6). Operation modes (section 4.9): 1, one range and two least
squares iterations; 2, one range and 2n iterations; 3, the range start ``i`` stepping along the bend
line with 2n iterations per range.

Choices where the thesis is silent or its figures are missing, all parameters of ``ThesisSettings``:
- the range length (``window``, a fraction of the samples; the thesis's ranges are in its missing
  figures 4.3-4.4) and the range step (one sample, as ``for i = 1:length(...)``);
- the alignment of x values (``differenceX <= 1e-4``) is exact here: the ellipse is evaluated at the
  bend line's own x, which is what the alignment approximates;
- eq. 19's first column is written ``x y`` but eq. 16 and 18 have ``2 b x y``; the column ``2 x y`` is
  used so that eq. 22-26 apply to the fitted b;
- the thesis gives one exit condition (``sum >= 35`` for ``d >= 0.25`` in Model 1) and says the others
  were tuned by hand; ``exit_count`` (default 35) applies to every case;
- when no range meets the exit condition, the iteration with the most matching points is returned;
- the thesis accepts ellipses that lie "a bit outside" the bend lines (and, at large strokes of
  Model 1, out through the base opening); the result here is shrunk about its centre until it
  crosses no surface and stays in the gripping zone (``shrink`` in the history), as every fit must.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact import Ellipse, finger_surfaces, measure_contact, tolerances, zone_closure
from .errors import ParameterError, require_finite
from .rod import BendLine


@dataclass(frozen=True)
class ThesisSettings:
    """Parameters of the thesis algorithm (defaults: the thesis's values where it gives them).

    mode: operation mode 1, 2 or 3. n: 2n least-squares iterations per range (modes 2, 3). start:
    the range start i for modes 1 and 2 (fraction of the samples). window: range length (fraction of
    the samples). step: range-start increment in mode 3 (samples). tol_y: |differenceY| tolerance
    (units of L). exit_count: points meeting tol_y that end the loop. major_axis_stroke: stroke (units
    of L) from which the semi-major axis lies along y. samples: points per bend line.
    """

    mode: int = 3
    n: int = 5
    start: float = 0.3
    window: float = 0.25
    step: int = 1
    tol_y: float = 1e-4
    exit_count: int = 35
    major_axis_stroke: float = 0.15
    samples: int = 401

    def __post_init__(self):
        if self.mode not in (1, 2, 3):
            raise ParameterError("mode", self.mode, "1, 2 or 3 (thesis section 4.9)")
        for name in ("n", "step", "exit_count", "samples"):
            v = getattr(self, name)
            if not (isinstance(v, (int, np.integer)) and v >= 1):
                raise ParameterError(name, v, "an integer >= 1")
        for name, lo, hi in (("start", 0.0, 1.0), ("window", 0.0, 1.0)):
            v = require_finite(name, getattr(self, name))
            if not lo <= v <= hi:
                raise ParameterError(name, v, f"in [{lo}, {hi}]")
        if not require_finite("tol_y", self.tol_y) > 0:
            raise ParameterError("tol_y", self.tol_y, "> 0")


def conic_ellipse(points, stroke_over_L: float, major_axis_stroke: float):
    """Module 2: least-squares conic with a = 1 and the axis-parallel ellipse of eq. 22-26, or None
    when the conic is not an ellipse. Returns (x0, y0, a_x, b_y)."""
    x, y = points[:, 0], points[:, 1]
    X = np.column_stack([2 * x * y, y * y, 2 * x, 2 * y, np.ones_like(x)])
    coef, *_ = np.linalg.lstsq(X, -x * x, rcond=None)
    b, c, d, f, g = coef
    a = 1.0
    delta = b * b - a * c
    if not delta < 0:
        return None
    x0 = (c * d - b * f) / delta
    y0 = (a * f - b * d) / delta
    num = 2.0 * (a * f * f + c * d * d + g * b * b - 2 * b * d * f - a * c * g)
    root = np.sqrt((a - c) ** 2 + 4 * b * b)
    den1, den2 = delta * (root - (a + c)), delta * (-root - (a + c))
    if not (num / den1 > 0 and num / den2 > 0):
        return None
    ax1, ax2 = np.sqrt(num / den1), np.sqrt(num / den2)
    major, minor = max(ax1, ax2), min(ax1, ax2)
    a_x, b_y = (major, minor) if stroke_over_L < major_axis_stroke else (minor, major)
    return float(x0), float(y0), float(a_x), float(b_y)


def _new_geometry(ellipse, upper, lower, tol_y):
    """Modules 3-4: data_iter2 and the count of points with |differenceY| <= tol_y."""
    x0, y0, a_x, b_y = ellipse
    new, count = [], 0
    for pts, sign in ((upper, 1.0), (lower, -1.0)):
        inside = np.abs(pts[:, 0] - x0) <= a_x  # located range: under the ellipse's x extent
        xg, yg = pts[inside, 0], pts[inside, 1]
        ye = y0 + sign * b_y * np.sqrt(np.clip(1.0 - ((xg - x0) / a_x) ** 2, 0.0, None))
        diff = np.abs(yg) - np.abs(ye)
        new.append(np.column_stack([xg, np.where(diff > 0, ye, yg)]))
        count += int(np.sum(np.abs(diff) <= tol_y))
    return np.vstack(new), count


def thesis_ellipse(
    upper,
    lower,
    settings: ThesisSettings | None = None,
    stroke: float | None = None,
    delta_c: float | None = None,
    delta_p: float | None = None,
):
    """Run the thesis algorithm; returns (Ellipse, contact measure, history, info).

    upper, lower: BendLines or (N, 2) arrays of bend-line points. stroke: d (length), needed for the
    semi-major-axis rule; taken from the BendLines (``L - x_drive``) when not given."""
    s = settings or ThesisSettings()
    if isinstance(upper, BendLine):
        L = upper.length
        d = L - upper.drive.x if stroke is None else float(stroke)
        grid = np.linspace(0.0, L, s.samples)
        from .gripper import contact_surface

        up_pts, lo_pts = contact_surface(upper, lower, grid), contact_surface(lower, upper, grid)
    else:
        if stroke is None:
            raise ParameterError("stroke", None, "given when the bend lines are plain arrays")
        up_pts, lo_pts = (np.asarray(p, dtype=float) for p in (upper, lower))
        L = float(np.sum(np.hypot(*np.diff(up_pts, axis=0).T)))
        d = float(stroke)
    tol_y = s.tol_y * L
    n_pts = min(len(up_pts), len(lo_pts))
    width = max(6, int(round(s.window * n_pts)))
    if width > n_pts:
        raise ParameterError("window", s.window, "at most the whole bend line")
    iterations = 2 if s.mode == 1 else 2 * s.n
    first = int(round(s.start * (n_pts - width)))
    starts = [first] if s.mode in (1, 2) else range(0, n_pts - width + 1, s.step)
    history, best = [], None
    for i in starts:
        data = np.vstack([up_pts[i : i + width], lo_pts[i : i + width]])
        for k in range(iterations):
            ell = conic_ellipse(data, d / L, s.major_axis_stroke)
            if ell is None:
                break
            data, count = _new_geometry(ell, up_pts, lo_pts, tol_y)
            history.append(
                {
                    "range_start": int(i),
                    "iteration": k + 1,
                    "center": [ell[0], ell[1]],
                    "semi_axes": [ell[2], ell[3]],
                    "matching_points": count,
                }
            )
            if best is None or count > best[1]:
                best = (ell, count, i, k + 1)
            if count >= s.exit_count:
                return _finish(ell, upper, lower, history, True, i, k + 1, delta_c, delta_p)
            if len(data) < 6:
                break
    if best is None:
        raise ParameterError("upper/lower", "no range gives an ellipse", "bend lines an ellipse can be fitted to")
    return _finish(best[0], upper, lower, history, False, best[2], best[3], delta_c, delta_p)


def _finish(ell, upper, lower, history, exited, i, k, delta_c, delta_p):
    x0, y0, a_x, b_y = ell
    surfaces = finger_surfaces(upper, lower)
    _, delta_c, delta_p = tolerances(upper, surfaces, delta_c, delta_p)
    thesis = Ellipse((x0, y0), (a_x, b_y), 0.0)
    m = measure_contact(thesis, *surfaces, delta_c, delta_p)
    shrink = 1.0
    ellipse = thesis
    # Largest homothetic copy about the centre that crosses no surface sample and stays in the zone
    # (the base opening and the drive end close it).
    pts = np.vstack([s.points for s in surfaces] + [zone_closure(*surfaces)])
    shrink = min(1.0, float(np.sqrt(np.min(((pts[:, 0] - x0) / a_x) ** 2 + ((pts[:, 1] - y0) / b_y) ** 2))))
    if shrink < 1.0:
        ellipse = Ellipse((x0, y0), (a_x * shrink, b_y * shrink), 0.0)
        m = measure_contact(ellipse, *surfaces, delta_c, delta_p)
    info = {
        "exit_condition_met": exited,
        "range_start": int(i),
        "iteration": int(k),
        "thesis_semi_axes": [a_x, b_y],
        "shrink": shrink,
        "delta_c": delta_c,
        "delta_p": delta_p,
    }
    return ellipse, m, history, info
