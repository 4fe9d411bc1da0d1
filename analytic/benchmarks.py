"""Speed benchmarks of the analytic core (figures printed by scripts/benchmark.py).

Each figure is the median of several runs; the baseline (scipy's solve_bvp) is measured in the same
run on the same problem. Nothing here is a test: the numbers depend on the machine.
"""

from __future__ import annotations

import os
import platform
import time
from typing import Any

import numpy as np
import scipy
from scipy.integrate import solve_bvp

from . import chebyshev, rod
from .finger import Finger
from .gripper import GripperConfig, Model, bend_lines, stroke_sweep, upper_supports
from .rod import solve_finger

THESIS_CONFIG = dict(model="clamped-clamped", y0=0.1, stroke=0.15, phi0=np.radians(23.0))


def _median_time(fn, repeats):
    times = []
    out = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def _clear_caches():
    for f in (
        rod._system,
        rod._uniform_sampling_matrix,
        chebyshev.lobatto,
        chebyshev.antiderivative_matrix,
        chebyshev.antiderivative_coefficients,
        chebyshev.refinement,
        chebyshev.derivative_matrix,
    ):
        f.cache_clear()


def _bvp(finger, base, drive, guess_theta, guess_Q, tol):
    """scipy solve_bvp on (theta, M, x, y) with unknown (Qx, Qy), started from the same cold guess."""
    s = np.linspace(0.0, finger.length, 50)
    th = np.interp(s, *guess_theta)
    dth = np.gradient(th, s)
    x = base.x + np.concatenate([[0.0], np.cumsum(0.5 * (np.cos(th[1:]) + np.cos(th[:-1])) * np.diff(s))])
    y = base.y + np.concatenate([[0.0], np.cumsum(0.5 * (np.sin(th[1:]) + np.sin(th[:-1])) * np.diff(s))])
    Y0 = np.vstack([th, finger.EI * dth, x, y])

    def rhs(s, Y, p):
        return np.vstack([Y[1] / finger.EI, p[0] * np.sin(Y[0]) - p[1] * np.cos(Y[0]), np.cos(Y[0]), np.sin(Y[0])])

    def bc(ya, yb, p):
        return np.array(
            [ya[0] - base.angle, ya[2] - base.x, ya[3] - base.y, yb[0] - drive.angle, yb[2] - drive.x, yb[3] - drive.y]
        )

    sol = solve_bvp(rhs, bc, s, Y0, p=guess_Q, tol=tol, max_nodes=100000)
    if not sol.success:
        raise RuntimeError(f"solve_bvp failed: {sol.message}")
    return sol


def cold_solve_benchmark(repeats: int = 30, bvp_repeats: int = 5) -> dict:
    """One cold solve (no guess) of the thesis's Model 2 finger at tol 1e-8 against solve_bvp at 1e-10."""
    finger = Finger(1.0, 1.0)
    base, drive = upper_supports(
        THESIS_CONFIG["model"], THESIS_CONFIG["y0"], THESIS_CONFIG["phi0"], 1.0 - THESIS_CONFIG["stroke"]
    )
    ref = solve_finger(finger, base, drive, tol=1e-13)
    s = np.linspace(0.0, 1.0, 2001)
    r = ref.at(s)

    def cold():
        _clear_caches()
        return solve_finger(finger, base, drive, tol=1e-8)

    t_cold, bend = _median_time(cold, repeats)
    t_cached, _ = _median_time(lambda: solve_finger(finger, base, drive, tol=1e-8), repeats)
    st = bend.at(s)
    err = float(np.max(np.hypot(st.x - r.x, st.y - r.y)))

    # The same cold guess the spectral solver starts from, handed to solve_bvp.
    sys = rod._system(finger.pieces(), (60,), True, True)
    u0 = rod._cold_guess(
        sys,
        float(np.arctan2(drive.y - base.y, drive.x - base.x)),
        float(np.hypot(drive.x - base.x, drive.y - base.y)),
        base.angle,
        drive.angle,
        1,
    )
    guess_theta = (sys.s, sys.theta(u0))
    t_bvp, sol = _median_time(lambda: _bvp(finger, base, drive, guess_theta, u0[-2:], 1e-10), bvp_repeats)
    Y = sol.sol(s)
    err_bvp = float(np.max(np.hypot(Y[2] - r.x, Y[3] - r.y)))
    return {
        "problem": "Model 2 (clamped-clamped), y0 = 0.1 L, phi0 = 23 deg, d = 0.15 L, element A",
        "spectral_cold_s": t_cold,
        "spectral_cached_grid_s": t_cached,
        "spectral_error_L": err,
        "spectral_nodes": bend.nodes,
        "spectral_newton_iterations": bend.iterations,
        "solve_bvp_s": t_bvp,
        "solve_bvp_error_L": err_bvp,
        "solve_bvp_nodes": int(sol.x.size),
        "speedup_vs_solve_bvp": t_bvp / t_cold,
    }


def sweep_benchmark(repeats: int = 5) -> dict:
    """Warm-started continuation along 200 strokes up to 0.4 L."""
    out = {}
    cases = {
        "y0 = 0, phi0 = 0, d in (0, 0.4]": (
            GripperConfig(Model.CLAMPED_CLAMPED, 0.0, 0.1, Finger(1.0, 1.0)),
            np.linspace(0.0, 0.4, 201)[1:],
        ),
        "thesis Model 2 (y0 = 0.1, phi0 = 23 deg), d in [0.01, 0.4]": (
            GripperConfig(finger=Finger(1.0, 1.0), **THESIS_CONFIG),
            np.linspace(0.01, 0.4, 200),
        ),
    }
    for name, (cfg, strokes) in cases.items():
        t, result = _median_time(lambda: stroke_sweep(cfg, strokes), repeats)
        out[name] = {
            "strokes": int(strokes.size),
            "seconds": t,
            "max_residual": float(max(u.residual for u, _ in result)),
        }
    return out


def fit_benchmark(repeats: int = 5) -> dict:
    """fit_ellipse(method="max-contact") at the default resolution (1601 samples per surface) on the
    thesis's cases: Models 1 and 2, y0 0 and 0.1, strokes 0.10-0.25, element A."""
    from .fit import fit_ellipse

    cases = [
        GripperConfig(model, y0, d, Finger(1.0, 1.0), phi0=phi)
        for model, phi in ((Model.CLAMPED_PINNED, None), (Model.CLAMPED_CLAMPED, np.radians(23.0)))
        for y0 in (0.0, 0.1)
        for d in (0.10, 0.15, 0.20, 0.25)
    ]
    out = {}
    runs: list[tuple[str, dict[str, Any]]] = [
        ("ellipse, max-contact", {"shape": "ellipse"}),
        ("circle, max-contact", {"shape": "circle"}),
        ("ellipse, thesis (mode 3, n = 5)", {"method": "thesis"}),
    ]
    for name, kw in runs:
        per_case = []
        for cfg in cases:
            upper, lower = bend_lines(cfg)
            t, fit = _median_time(lambda: fit_ellipse(upper, lower, **kw), repeats)
            per_case.append(t)
        out[name] = {"cases": len(cases), "median_s": float(np.median(per_case)), "max_s": float(np.max(per_case))}
    return out


def exact_grip_benchmark(repeats: int = 10) -> dict:
    """Issue 12's centred circle (unit rod, d = 0.15, y0 = 0, the largest centred circle, return
    stroke 0.01 L): the general exact grip (object held and free; median of ``repeats`` cold
    solves, after one untimed solve that loads its compiled kernels, whose time is reported as
    ``first_solve_s``), the centred closed construction, and the 160-element discrete grip as the
    baseline (one run), each with N_total and its error against the construction."""
    from .centred_circle import centred_circle_grip, largest_centred_radius
    from .contact import Ellipse
    from .exact_grip import solve_exact_grip
    from .grip import GripSettings, solve_grip

    config = GripperConfig(Model.CLAMPED_CLAMPED, 0.0, 0.15, Finger(1.0, 1.0, thickness=0.003))
    preload = -0.01
    radius = largest_centred_radius(config)
    circle = Ellipse((0.5 * (config.span - preload), 0.0), (radius, radius))
    first = time.perf_counter()
    solve_exact_grip(config, circle, preload, hold_pose=True)
    first = time.perf_counter() - first
    t_ref, ref = _median_time(lambda: centred_circle_grip(config, radius, preload, contact="arc"), repeats)
    out = {
        "problem": "centred circle, unit rod, d = 0.15, y0 = 0, return stroke 0.01 L",
        "N_reference": ref.normal_force_total,
        "repeats": repeats,
        "first_solve_s": first,
    }
    rows = [("construction (arc)", t_ref, ref)]
    for name, held in (("exact, object held", True), ("exact, object free", False)):
        t, g = _median_time(lambda: solve_exact_grip(config, circle, preload, hold_pose=held), repeats)
        rows.append((name, t, g))
    t, g = _median_time(
        lambda: solve_grip(config, circle, preload, settings=GripSettings(elements=160), method="discrete"), 1
    )
    rows.append(("discrete, 160 elements (baseline)", t, g))
    out["rows"] = [
        {
            "method": name,
            "seconds": t,
            "N_total": g.normal_force_total,
            "N_error_rel": g.normal_force_total / ref.normal_force_total - 1.0,
        }
        for name, t, g in rows
    ]
    out["speedup_vs_discrete_160"] = {r["method"]: rows[-1][1] / r["seconds"] for r in out["rows"][1:3]}
    return out


PARALLEL_FIT_TASKS = 1000
"""Bend-line + fit evaluations of ``parallel_fit_benchmark`` (issue 15's figure)."""


def bend_and_fit(geometry: tuple[str, float, float]) -> float:
    """One design evaluation, as a sweep task: the load condition of (model, y0, stroke) on the unit
    element-A finger and its ideal ellipse's contact length (L)."""
    from .fit import fit_ellipse

    model, y0, stroke = geometry
    phi0 = np.radians(23.0) if model == "clamped-clamped" else None
    upper, lower = bend_lines(GripperConfig(Model(model), y0, stroke, Finger(1.0, 1.0), phi0=phi0))
    return float(fit_ellipse(upper, lower).contact_length)


def parallel_fit_benchmark(tasks: int = PARALLEL_FIT_TASKS, jobs=(1, 2), repeats: int = 3) -> dict:
    """``tasks`` bend-line + fit evaluations (Models 1 and 2, y0 in [0, 0.15], d in [0.1, 0.25])
    through ``sweep`` with each of ``jobs``, the runs interleaved, ``repeats`` each: the median wall
    time per jobs, every run's, and the speed-up of each over the first (the baseline, same run).
    The results must agree whatever the jobs (checked)."""
    from .sweep import sweep

    side = int(np.ceil(np.sqrt(tasks / 2)))
    grid = [
        (model, float(y0), float(d))
        for model in ("clamped-clamped", "clamped-pinned")
        for y0 in np.linspace(0.0, 0.15, side)
        for d in np.linspace(0.10, 0.25, side)
    ][:tasks]
    walls: dict[int, list[float]] = {j: [] for j in jobs}
    first = None
    for _ in range(repeats):
        for j in jobs:
            t = time.perf_counter()
            out = sweep(bend_and_fit, grid, jobs=j)
            walls[j].append(time.perf_counter() - t)
            if first is None:
                first = out
            elif out != first:
                raise AssertionError(f"jobs={j} computed other contact lengths than jobs={jobs[0]}")
    median = {j: float(np.median(w)) for j, w in walls.items()}
    return {
        "tasks": len(grid),
        "seconds": median,
        "runs": walls,
        "speedup": {j: median[jobs[0]] / median[j] for j in jobs},
    }


def machine() -> dict:
    return {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "cpus": os.cpu_count(),
        "processor": platform.processor() or platform.machine(),
    }


def run_all() -> dict:
    bend_lines(GripperConfig(finger=Finger(1.0, 1.0), **THESIS_CONFIG))  # import-time costs out of the way
    return {
        "machine": machine(),
        "cold_solve": cold_solve_benchmark(),
        "sweep": sweep_benchmark(),
        "fit": fit_benchmark(),
        "exact_grip": exact_grip_benchmark(),
    }
