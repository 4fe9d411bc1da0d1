"""What ``leafgrip simulate`` prints and writes: the simulated numbers, next to the analytic ones
where the analytic side already predicts them (the load condition)."""

from __future__ import annotations

import math

import numpy as np

from analytic.errors import ParameterError
from analytic.gripper import GripperConfig, bend_lines
from analytic.report import bend_report_config

from .model import placements
from .objects import GraspObject
from .settings import SimSettings
from .simulate import GripResult, simulate_grip

SHAPES = ("circle", "ellipse", "rectangle", "triangle")


def centerline_error(result: GripResult, upper, lower) -> tuple[float, float]:
    """Largest distance (m) between each simulated centreline and the analytic bend line at the
    same arc lengths (upper, lower)."""
    out = []
    for pts, s, bend in zip(result.centerlines, result.arc_lengths, (upper, lower)):
        st = bend.at(s)
        out.append(float(np.max(np.hypot(pts[:, 0] - st.x, pts[:, 1] - st.y))))
    return out[0], out[1]


def carriage_force(config: GripperConfig, upper, lower) -> float:
    """The analytic x force that the drive carriage exerts on the fingers (N): each finger's drive
    force where its drive end rides the carriage, its base force where its base does (transposed)."""
    total = 0.0
    for p, bend in zip(placements(config), (upper, lower)):
        total += float(bend.drive_force[0] if p.direction > 0 else bend.base_force[0])
    return total


def ideal_object(config: GripperConfig, shape: str, upper=None, lower=None, friction: float = 0.5,
                 density: float = 1200.0) -> tuple[GraspObject, object]:
    """The analytic ideal object of ``shape`` for the load condition of ``config`` and its fit."""
    from analytic.fit import fit_ellipse
    from analytic.polygon_fit import fit_rectangle, fit_triangle

    if shape not in SHAPES:
        raise ParameterError("shape", shape, f"one of {SHAPES}")
    if upper is None:
        upper, lower = bend_lines(config)
    if shape in ("circle", "ellipse"):
        fit = fit_ellipse(upper, lower, shape=shape)
    elif shape == "rectangle":
        grip = "transposed" if config.arrangement == "transposed" else "symmetric"
        fit = fit_rectangle(upper, lower, grip=grip)
    else:
        fit = fit_triangle(upper, lower)
    return GraspObject.from_fit(fit, density=density, friction=friction), fit


def simulate_report(config: GripperConfig, shape: str | None = None, settings: SimSettings = SimSettings(),
                    preload: float | None = None, friction: float = 0.5, object_density: float = 1200.0,
                    pulls: bool = True, clip=None, gif=None, progress=None) -> dict:
    """Simulate ``config`` (the load condition, or the grip of the ideal ``shape`` with ``preload``,
    default -0.005 L), render ``clip``/``gif`` if asked, and summarise (JSON-ready, plus "table":
    rows for the terminal)."""
    upper, lower = bend_lines(config)
    L = config.finger.length
    obj = fit = None
    if shape is not None:
        obj, fit = ideal_object(config, shape, upper, lower, friction=friction, density=object_density)
        preload = -0.005 * L if preload is None else preload
    else:
        preload = 0.0 if preload is None else preload
    recorder = None
    if clip is not None or gif is not None:
        from .render import ClipRecorder

        recorder = ClipRecorder()
    try:
        result = simulate_grip(config, obj, settings, preload=preload, pulls=pulls, progress=progress,
                               recorder=recorder)
        files = []
        if recorder is not None:
            png = None if clip is None else str(clip).rsplit(".", 1)[0] + ".png"
            files = [str(p) for p in recorder.write(mp4=clip, gif=gif, png=png)]
    finally:
        if recorder is not None:
            recorder.close()
    err_u, err_l = centerline_error(result, upper, lower) if shape is None else (None, None)
    f_analytic = carriage_force(config, upper, lower)
    summary = {"config": bend_report_config(config), "settings": settings.__dict__.copy(),
               "object": None if obj is None else {"shape": obj.kind, "fit": fit.to_dict() if hasattr(fit, "to_dict") else None,
                                                  "friction": obj.friction, "density": obj.density},
               "result": result.summary(), "files": files}
    rows = [("stroke (mm)", f"{1e3 * result.stroke:.4f}"),
            ("elements per finger", f"{settings.elements}")]
    if shape is None:
        summary["comparison"] = {"centerline_error_upper": err_u, "centerline_error_lower": err_l,
                                 "drive_force_analytic": f_analytic,
                                 "drive_force_rel_diff": result.drive_force / f_analytic - 1.0}
        rows += [("drive force (N) sim / analytic", f"{result.drive_force:.4f} / {f_analytic:.4f} "
                                                    f"({100 * (result.drive_force / f_analytic - 1):+.2f}%)"),
                 ("centreline error (% of L) up/low", f"{100 * err_u / L:.3f} / {100 * err_l / L:.3f}")]
    else:
        pose = result.object_pose
        rows += [("object", f"{obj.kind}, mu = {obj.friction:g}, preload {1e3 * preload:+.3f} mm"),
                 ("drive force (N)", f"{result.drive_force:.4f}"),
                 ("contact length (mm) up/low", f"{1e3 * result.contact_lengths[0]:.3f} / "
                                               f"{1e3 * result.contact_lengths[1]:.3f}"),
                 ("contact length of the fit (mm)", f"{1e3 * fit.contact_length:.3f}"),
                 ("contacts / total normal force (N)", f"{len(result.contacts)} / {result.normal_force_total:.4f}"),
                 ("object pose x, y (mm), angle (deg)", f"{1e3 * pose[0]:.4f}, {1e3 * pose[1]:.4f}, "
                                                       f"{math.degrees(pose[2]):.4f}")]
        if result.pull_z is not None:
            rows += [("holding force F_z (N)", f"{result.holding_force_z:.4f} ({result.pull_z.criterion}, "
                                              f"{result.pull_z.rate:.3g} N/s)"),
                     ("pull-out force F_x (N)", f"{result.pullout_force_x:.4f} ({result.pull_x.criterion})")]
    d = result.diagnostics
    rows += [("max penetration (um)", f"{1e6 * d.get('max_penetration', 0.0):.3f}"),
             ("wall time (s) / real-time factor", f"{d['wall_time']:.2f} / {d['real_time_factor']:.2f}")]
    rows += [("file", f) for f in files]
    summary["table"] = rows
    return summary
