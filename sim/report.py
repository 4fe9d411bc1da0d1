"""What ``leafgrip simulate`` prints and writes: the simulated numbers, next to the analytic ones
where the analytic side already predicts them (the load condition)."""

from __future__ import annotations

import math

import numpy as np

from ..analytic.errors import ParameterError, require_finite, require_positive
from ..analytic.gripper import GripperConfig, bend_lines
from ..analytic.report import bend_report_config
from .model import placements
from .objects import GraspObject
from .protocol import simulate_grip
from .results import GripResult
from .settings import SimSettings

SHAPES = ("circle", "ellipse", "rectangle", "triangle")
MAX_PRELOAD_L = 0.1
"""Largest grip stroke change |delta_d| (fraction of L) ``leafgrip simulate`` and studies take."""


def centerline_error(result: GripResult, upper, lower) -> tuple[float, float]:
    """Largest distance (m) between each simulated centreline and the analytic bend line at the
    same arc lengths (upper, lower)."""
    out = []
    for pts, s, bend in zip(result.centerlines, result.arc_lengths, (upper, lower)):
        st = bend.at(s)
        out.append(float(np.max(np.hypot(pts[:, 0] - st.x, pts[:, 1] - st.y))))
    return out[0], out[1]


def out_of_plane_profile(pull, holding) -> tuple[dict, dict]:
    """The fingers' z displacement during a simulated z pull (``PullTest.finger_z``, read where
    its force was) against the analytic out-of-plane response at full slip (``HoldingForceZ``:
    each finger's w along s, in the simulation's SI units), per finger (upper, lower): the arc
    lengths ``s`` of the vertices on the finger (0 < s < L), their ``simulated`` and ``analytic`` z
    (m), ``peak`` the analytic largest |w| (m) and ``error`` the largest |simulated - analytic| over it;
    and, where the pull read the flex fingers' twist (``PullTest.finger_twist``), the same of the
    twist phi about the tangent at the edges' midpoints: ``twist_s``, ``twist_simulated``,
    ``twist_analytic`` (rad), ``twist_peak``, ``twist_error`` (None without it)."""
    if pull is None or pull.finger_z is None:
        raise ParameterError("pull", "no finger z", "a z pull (PullTest with finger_z)")
    out = []
    for k, (z, s, strip) in enumerate(zip(pull.finger_z, pull.finger_s, holding.fingers)):
        inside = (s > 0.0) & (s < strip.s[-1])
        w = np.interp(s[inside], strip.s, strip.w)
        peak = float(np.max(np.abs(strip.w)))
        row = {
            "s": s[inside],
            "simulated": z[inside],
            "analytic": w,
            "peak": peak,
            "error": float(np.max(np.abs(z[inside] - w))) / peak,
            "twist_s": None,
            "twist_simulated": None,
            "twist_analytic": None,
            "twist_peak": None,
            "twist_error": None,
        }
        if pull.finger_twist is not None and pull.finger_twist_s is not None:
            ts, tw = pull.finger_twist_s[k], pull.finger_twist[k]
            phi = np.interp(ts, strip.s, strip.phi)
            twist_peak = float(np.max(np.abs(strip.phi)))
            row |= {
                "twist_s": ts,
                "twist_simulated": tw,
                "twist_analytic": phi,
                "twist_peak": twist_peak,
                "twist_error": float(np.max(np.abs(tw - phi))) / twist_peak,
            }
        out.append(row)
    return out[0], out[1]


def carriage_force(config: GripperConfig, upper, lower) -> float:
    """The analytic x force that the drive carriage exerts on the fingers (N): each finger's drive
    force where its drive end rides the carriage, its base force where its base does (transposed)."""
    total = 0.0
    for p, bend in zip(placements(config), (upper, lower)):
        total += float(bend.drive_force[0] if p.direction > 0 else bend.base_force[0])
    return total


def ideal_object(
    config: GripperConfig, shape: str, upper=None, lower=None, friction: float = 0.5, density: float = 1200.0
) -> tuple[GraspObject, object]:
    """The analytic ideal object of ``shape`` for the load condition of ``config`` and its fit."""
    from ..analytic.fit import fit_ellipse
    from ..analytic.polygon_fit import fit_rectangle, fit_triangle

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


def simulate_report(
    config: GripperConfig,
    shape: str | None = None,
    settings: SimSettings = SimSettings(),
    preload: float | None = None,
    friction: float = 0.5,
    object_density: float = 1200.0,
    pulls: bool = True,
    clip=None,
    gif=None,
    progress=None,
) -> dict:
    """Simulate ``config`` (the load condition, or the grip of the ideal ``shape`` with ``preload``,
    default -0.005 L), render ``clip``/``gif`` if asked, and summarise (JSON-ready, plus "table":
    rows for the terminal)."""
    from .render import ClipRecorder, check_renderer, clip_paths

    clips = clip_paths(clip, gif)  # checked (extension, folder writable) before any work
    L = config.finger.length
    object_density = require_positive("object_density", object_density)
    if preload is not None and not abs(require_finite("preload", preload)) <= MAX_PRELOAD_L * L:
        raise ParameterError("preload", preload, f"within +-{MAX_PRELOAD_L:g} L = +-{MAX_PRELOAD_L * L:.4g} m")
    if clips:
        check_renderer()
    upper, lower = bend_lines(config)
    obj = fit = None
    if shape is not None:
        obj, fit = ideal_object(config, shape, upper, lower, friction=friction, density=object_density)
        preload = -0.005 * L if preload is None else preload
    else:
        preload = 0.0 if preload is None else preload
    recorder = ClipRecorder() if clips else None
    try:
        result = simulate_grip(
            config, obj, settings, preload=preload, pulls=pulls, progress=progress, recorder=recorder
        )
        files = []
        if recorder is not None:
            files = [str(p) for p in recorder.write(**clips)]
    finally:
        if recorder is not None:
            recorder.close()
    err_u, err_l = centerline_error(result, upper, lower) if shape is None else (None, None)
    f_analytic = carriage_force(config, upper, lower)
    summary = {
        "config": bend_report_config(config),
        "settings": settings.__dict__.copy(),
        "object": None
        if obj is None
        else {
            "shape": obj.shape.kind,
            "fit": fit.to_dict() if hasattr(fit, "to_dict") else None,
            "friction": obj.friction,
            "density": obj.density,
        },
        "result": result.summary(),
        "files": files,
    }
    rows = [("stroke (mm)", f"{1e3 * result.stroke:.4f}"), ("elements per finger", f"{settings.elements}")]
    if settings.fingers != "flex":  # the default goes unsaid, as in the README's output
        rows.append(("finger model", f"{settings.fingers} (docs/cable.md)"))
    if shape is None:
        summary["comparison"] = {
            "centerline_error_upper": err_u,
            "centerline_error_lower": err_l,
            "drive_force_analytic": f_analytic,
            "drive_force_rel_diff": result.drive_force / f_analytic - 1.0,
        }
        rows += [
            (
                "drive force (N) sim / analytic",
                f"{result.drive_force:.4f} / {f_analytic:.4f} ({100 * (result.drive_force / f_analytic - 1):+.2f}%)",
            ),
            ("centreline error (% of L) up/low", f"{100 * err_u / L:.3f} / {100 * err_l / L:.3f}"),
        ]
    else:
        pose = result.object_pose
        rows += [
            ("object", f"{obj.shape.kind}, mu = {obj.friction:g}, preload {1e3 * preload:+.3f} mm"),
            ("drive force (N)", f"{result.drive_force:.4f}"),
            (
                "contact length (mm) up/low",
                f"{1e3 * result.contact_lengths[0]:.3f} / {1e3 * result.contact_lengths[1]:.3f}",
            ),
            ("contact length of the fit (mm)", f"{1e3 * fit.contact_length:.3f}"),
            ("contacts / total normal force (N)", f"{len(result.contacts)} / {result.normal_force_total:.4f}"),
            (
                "object pose x, y (mm), angle (deg)",
                f"{1e3 * pose[0]:.4f}, {1e3 * pose[1]:.4f}, {math.degrees(pose[2]):.4f}",
            ),
        ]
        if result.pull_z is not None:
            rows += [
                (
                    "holding force F_z (N)",
                    f"{result.holding_force_z:.4f} ({result.pull_z.criterion}, {result.pull_z.rate:.3g} N/s)",
                ),
                (
                    "pull-out force F_x (N)",
                    (
                        f"{result.pullout_force_x:.4f}"
                        if result.pull_x.left_grip
                        else f">= {result.pullout_force_x:.4f} (a lower bound: the object "
                        f"was still held at the end of the path)"
                    ),
                ),
            ]
    d = result.diagnostics
    rows += [
        ("max penetration (um)", f"{1e6 * d.get('max_penetration', 0.0):.3f}"),
        ("wall time (s) / real-time factor", f"{d['wall_time']:.2f} / {d['real_time_factor']:.2f}"),
    ]
    rows += [("file", f) for f in files]
    summary["table"] = rows
    return summary


def _accuracy(cfg, settings):
    upper, lower = bend_lines(cfg)
    result = simulate_grip(cfg, settings=settings)
    L = cfg.finger.length
    return max(centerline_error(result, upper, lower)) / L, result.drive_force / carriage_force(cfg, upper, lower) - 1.0


def accuracy_table(elements: int = 40, study_elements=(10, 20, 40, 80, 160)):
    """The load condition against analytic over the test matrix of issue 4 (Models 1 and 2, y0 0 and
    0.1 L, strokes 0.05/0.15/0.25 L, elements A and B = [0.3, 0.6] L x 10, default strip) at
    ``elements``, and convergence studies of two of them: (rows, studies)."""
    from ..analytic.catalogue import LENGTH, default_finger
    from ..analytic.catalogue import element as catalogue_element

    element_b = catalogue_element("B")
    rows = []
    settings = SimSettings(elements=elements)

    def cfg(model, y0, d, element, phi0=0.0):
        finger = default_finger(element_b if element == "B" else ())
        return GripperConfig(
            model=model,
            y0=y0 * LENGTH,
            stroke=d * LENGTH,
            finger=finger,
            phi0=None if model == "clamped-pinned" else math.radians(phi0),
        )

    for model in ("clamped-pinned", "clamped-clamped"):
        for y0 in (0.0, 0.1):
            for d in (0.05, 0.15, 0.25):
                for element in ("A", "B"):
                    shape, force = _accuracy(cfg(model, y0, d, element), settings)
                    rows.append(
                        {
                            "case": f"{model}, y0 = {y0:g} L, d = {d:g} L, element {element}",
                            "shape_L": shape,
                            "force_rel": force,
                        }
                    )
    studies = {}
    for name, c in (
        ("Model 1, y0 = 0, d = 0.15 L, element A", cfg("clamped-pinned", 0.0, 0.15, "A")),
        ("Model 2, y0 = 0.1 L, phi0 = 23 deg, d = 0.15 L, element B", cfg("clamped-clamped", 0.1, 0.15, "B", 23.0)),
    ):
        errs = [_accuracy(c, SimSettings(elements=n)) for n in study_elements]
        studies[name] = {
            "elements": list(study_elements),
            "shape_L": [e[0] for e in errs],
            "force_rel": [e[1] for e in errs],
        }
    return rows, studies


def grip_convergence(config: GripperConfig, shape, preload: float, elements=(40, 80, 160)) -> dict:
    """The same grip (an analytic Ellipse ``shape`` at its pose, stroke d + preload) by the analytic
    solver and by the simulation at each element count: normal force, drive force, object x,
    contact lengths (SI), and the wall time of each."""
    import time

    from ..analytic.grip import GripSettings, solve_grip

    rows = {"analytic": [], "sim": []}
    for n in elements:
        t = time.perf_counter()
        g = solve_grip(config, shape, preload, settings=GripSettings(elements=n), method="discrete")
        rows["analytic"].append(
            {
                "elements": n,
                "normal_force_total": g.normal_force_total,
                "drive_force": g.drive_force,
                "object_x": g.object_pose[0],
                "contact_lengths": list(g.contact_lengths),
                "wall_s": time.perf_counter() - t,
            }
        )
    for n in elements:
        t = time.perf_counter()
        r = simulate_grip(config, GraspObject(shape), SimSettings(elements=n), preload=preload, pulls=False)
        rows["sim"].append(
            {
                "elements": n,
                "normal_force_total": r.normal_force_total,
                "drive_force": r.drive_force,
                "object_x": r.object_pose[0],
                "contact_lengths": list(r.contact_lengths),
                "wall_s": time.perf_counter() - t,
            }
        )
    return rows
