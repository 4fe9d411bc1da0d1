"""Summaries of solved grippers: the numbers the command line prints, as plain dictionaries."""

from __future__ import annotations

import numpy as np

from .errors import ConvergenceError
from .gripper import GripperConfig, bend_lines, finger_crossings, gripping_zone
from .rod import BendLine


def finger_summary(bend: BendLine) -> dict:
    """Key numbers of one bend line (units of the finger's parameters)."""
    i_peak = int(np.argmax(np.abs(bend.M)))
    at_max = bend.at(bend.max_deflection_s)
    out = {
        "max_deflection": bend.max_deflection,
        "max_deflection_at": [float(at_max.x), float(at_max.y)],
        "drive_force": bend.drive_force.tolist(),
        "base_force": bend.base_force.tolist(),
        "drive_moment": bend.drive_moment,
        "base_moment": bend.base_moment,
        "base_angle_deg": float(np.degrees(bend.at(0.0).theta)),
        "peak_moment": float(bend.M[i_peak]),
        "peak_moment_s": float(bend.s[i_peak]),
        "strain_energy": bend.strain_energy,
        "residual": bend.residual,
        "error_estimate": bend.error_estimate,
        "nodes": bend.nodes,
    }
    E, t = bend.finger.youngs_modulus, bend.finger.thickness
    if E is not None and t > 0:
        out["peak_bending_stress"] = float(E * t * np.max(np.abs(bend.kappa)) / 2.0)
    return out


def require_finite_summary(summary, where: str = "") -> None:
    """ConvergenceError naming the first number of ``summary`` (nested dicts and lists) that is not
    finite: a result is printed only when every number in it is a number."""
    if isinstance(summary, dict):
        for key, value in summary.items():
            require_finite_summary(value, f"{where}.{key}" if where else str(key))
    elif isinstance(summary, (list, tuple)):
        for i, value in enumerate(summary):
            require_finite_summary(value, f"{where}[{i}]")
    elif isinstance(summary, float) and not np.isfinite(summary):
        raise ConvergenceError(
            f"{where} came out {summary} (the inputs' scale overflows double precision)", float("inf")
        )


def bend_report_config(config: GripperConfig) -> dict:
    """The inputs of a gripper as plain numbers: lengths in the finger's units, and y0 and the stroke
    also as fractions of its length L (``y0_L``, ``stroke_L``, what the command line takes); angles
    in degrees."""
    return {
        "model": config.model,
        "y0": config.y0,
        "stroke": config.stroke,
        "y0_L": config.y0 / config.finger.length,
        "stroke_L": config.stroke / config.finger.length,
        "phi0_deg": None if config.phi0 is None else float(np.degrees(config.phi0)),
        "arrangement": config.arrangement,
        "branch": config.branch,
        "length": config.finger.length,
        "EI": config.finger.EI,
        "thickness": config.finger.thickness,
        "reinforcements": [[r.start, r.end, r.factor] for r in config.finger.reinforcements],
    }


def bend_report(config: GripperConfig, out=None) -> dict:
    """Solve the load condition of ``config``, plot it to ``out`` (if given) and summarise it."""
    upper, lower = bend_lines(config)
    crossings = finger_crossings(upper, lower)
    gripper = {"drive_force_total": (upper.drive_force + lower.drive_force).tolist(), "finger_crossings": crossings}
    if crossings:  # each bend line is an equilibrium, but the fingers pass through each other: no zone
        gripper.update(zone_height=None, zone_x_range=None)
    else:
        zone = gripping_zone(upper, lower)
        gripper.update(
            zone_height=float(zone[:, 1].max() - zone[:, 1].min()),
            zone_x_range=[float(zone[:, 0].min()), float(zone[:, 0].max())],
        )
    summary: dict = {
        "config": bend_report_config(config),
        "upper": finger_summary(upper),
        "lower": finger_summary(lower),
        "gripper": gripper,
    }
    require_finite_summary(summary)
    if out is not None:
        from .plot import plot_bend_lines

        phi = "" if config.phi0 is None else f", phi0 = {np.degrees(config.phi0):g} deg"
        title = (
            f"{config.model}, {config.arrangement}: y0 = {config.y0:g}, d = {config.stroke:g}{phi}, "
            f"L = {config.finger.length:g}"
        )
        summary["plot"] = str(plot_bend_lines(upper, lower, out, title=title))
    return summary


def fit_report(config: GripperConfig, shape: str = "ellipse", method: str = "max-contact", out=None) -> dict:
    """Load-condition bend lines of ``config``, the ideal object of ``shape`` and, if ``out`` is given,
    the plot of both; the fit as a dictionary."""
    from .fit import fit_ellipse

    upper, lower = bend_lines(config)
    fit: object
    if shape == "triangle":
        from .polygon_fit import fit_triangle

        fit = fit_triangle(upper, lower)
    elif shape == "rectangle":
        from .polygon_fit import fit_rectangle

        grip = "symmetric" if config.arrangement == "symmetric" else "transposed"
        fit = fit_rectangle(upper, lower, grip=grip, approach="range" if method == "range" else "segments")
    else:
        fit = fit_ellipse(upper, lower, method=method, shape=shape)
    summary: dict = {"config": bend_report_config(config), "fit": fit.to_dict()}
    require_finite_summary(summary)
    if out is not None:
        from .plot import plot_fit

        phi = "" if config.phi0 is None else f", phi0 = {np.degrees(config.phi0):g} deg"
        title = f"ideal {shape} ({method}): {config.model}, y0 = {config.y0:g}, d = {config.stroke:g}{phi}"
        summary["plot"] = str(plot_fit(upper, lower, fit, out, title=title))
    return summary


def thesis_fit_cases():
    """The thesis's ellipse cases: Models 1 and 2, y0 0 and 0.1 L, phi0 0 and 23 deg (Model 2),
    strokes 0.10-0.25 L, element A (nondimensional L = 1, EI = 1)."""
    from .finger import Finger

    cases = []
    for model, phis in (("clamped-pinned", (None,)), ("clamped-clamped", (0.0, np.radians(23.0)))):
        for phi0 in phis:
            for y0 in (0.0, 0.1):
                for d in (0.10, 0.15, 0.20, 0.25):
                    cases.append(GripperConfig(model, y0, d, Finger(1.0, 1.0), phi0=phi0))
    return cases


def ellipse_method_table() -> list[dict]:
    """Both ellipse methods on the thesis's cases: contact length, size and clearance of each."""
    from .fit import fit_ellipse

    rows = []
    for cfg in thesis_fit_cases():
        upper, lower = bend_lines(cfg)
        row = {
            "model": cfg.model,
            "y0": cfg.y0,
            "phi0_deg": None if cfg.phi0 is None else float(np.degrees(cfg.phi0)),
            "stroke": cfg.stroke,
        }
        for method in ("thesis", "max-contact"):
            fit = fit_ellipse(upper, lower, method=method)
            row[method] = {
                "contact_length": fit.contact_length,
                "center_x": fit.center[0],
                "semi_axes": list(fit.semi_axes),
                "min_clearance": fit.min_clearance,
            }
            if method == "thesis":
                row[method]["shrink"] = fit.history[-1]["shrink"]
                row[method]["exit_condition_met"] = fit.history[-1]["exit_condition_met"]
        rows.append(row)
    return rows


def closed_form_errors(strokes=None) -> dict:
    """Largest differences of the rod solver (default tolerance) from the closed-form elastica over
    ``strokes`` (default 25 strokes 1e-3..0.6 L): positions (L) and drive force (relative to the load)."""
    from . import exact
    from .finger import Finger, Support
    from .rod import solve_finger

    strokes = np.geomspace(1e-3, 0.6, 25) if strokes is None else np.asarray(strokes, dtype=float)
    ends = {"pinned-pinned": (None, None), "clamped-clamped": (0.0, 0.0), "clamped-pinned": (None, 0.0)}
    s = np.linspace(0.0, 1.0, 1001)
    out = {}
    for kind, (a0, a1) in ends.items():
        pos = force = 0.0
        for d in strokes:
            ref = exact.SOLUTIONS[kind](d)
            bend = solve_finger(Finger(1.0, 1.0), Support(0.0, 0.0, a0), Support(1.0 - d, 0.0, a1))
            x, y, _ = ref.shape(s)
            st = bend.at(s)
            pos = max(pos, float(np.max(np.hypot(st.x - x, st.y - y))))
            force = max(force, float(np.max(np.abs(bend.drive_force - ref.drive_force)) / ref.load))
        out[kind] = {"strokes": int(strokes.size), "position_L": pos, "force_rel": force}
    return out
