"""Speed of the whole default validation study with its report (issue 5: <= 10 minutes), the
default circle grip with both pulls timed in the same run as its baseline (figures printed by
scripts/benchmark_validate.py); and the exact grip of every shipped case (scripts/exact_grip_table.py)."""

from __future__ import annotations

import time

import numpy as np

from ..analytic.catalogue import default_gripper
from ..analytic.errors import ConvergenceError, ParameterError
from ..analytic.gripper import bend_lines
from ..sim.protocol import simulate_grip
from ..sim.report import ideal_object
from ..sim.settings import SimSettings

STUDY_TARGET_S = 600.0
SLOW_PULL_TIME_LIMIT = 40.0
"""s: the z pull's time limit in ``out_of_plane_profiles`` when it is given its own (slower) rate."""


def validate_study(repeats: int = 3) -> dict:
    """The embedded default study, run ``repeats`` times into a scratch report each: the wall time of
    each run and of each case run in it, their medians, and the default circle grip with both pulls
    (the baseline, once before each study run)."""
    import tempfile
    from pathlib import Path

    from .run import run_study
    from .study import load_study

    cfg = default_gripper()
    obj, _ = ideal_object(cfg, "circle")
    study = load_study()
    if not isinstance(repeats, int) or repeats < 1:
        raise ParameterError("repeats", repeats, "an integer >= 1")
    walls, baselines, cases = [], [], {}
    for _ in range(repeats):
        t = time.perf_counter()
        simulate_grip(cfg, obj, SimSettings(elements=40), preload=-0.005 * cfg.finger.length)
        baselines.append(time.perf_counter() - t)
        with tempfile.TemporaryDirectory() as scratch:
            t = time.perf_counter()
            report = run_study(study, Path(scratch) / "report")
            walls.append(time.perf_counter() - t)
        for r in report.results:
            cases.setdefault(f"{r.case} {1e3 * r.preload:+.2f} mm", []).append(r.wall_s)
    return {
        "study_s": float(np.median(walls)),
        "all_study_s": walls,
        "baseline_grip_s": float(np.median(baselines)),
        "all_baseline_grip_s": baselines,
        "cases_s": {k: float(np.median(v)) for k, v in cases.items()},
        "target_s": STUDY_TARGET_S,
    }


def study_jobs(repeats: int = 3, jobs=(1, 2), quick: bool = True) -> dict:
    """The embedded default study (its quick look with ``quick``) with each of ``jobs`` worker
    processes (1 first: the serial baseline of the same run), the runs interleaved, ``repeats``
    each, into scratch reports: the median wall time per jobs, every run's, and the ratio of each
    to the serial one (issue 15's target: at most 0.6 with 2 jobs on 2 cores)."""
    import tempfile
    from pathlib import Path

    from .run import run_study
    from .study import load_study

    if not isinstance(repeats, int) or repeats < 1:
        raise ParameterError("repeats", repeats, "an integer >= 1")
    study = load_study().quick() if quick else load_study()
    walls: dict[int, list[float]] = {j: [] for j in jobs}
    for _ in range(repeats):
        for j in jobs:
            with tempfile.TemporaryDirectory() as scratch:
                t = time.perf_counter()
                run_study(study, Path(scratch) / "report", jobs=j)
                walls[j].append(time.perf_counter() - t)
    median = {j: float(np.median(w)) for j, w in walls.items()}
    return {
        "runs_per_study": sum(len(c.preloads) for c in study.cases),
        "quick": quick,
        "seconds": median,
        "all_seconds": walls,
        "ratio": {j: median[j] / median[jobs[0]] for j in jobs},
    }


def exact_grip_cases(repeats: int = 3, studies=("default", "model2-y0-circle")) -> list[dict]:
    """The exact grip of every case and preload of the shipped ``studies``, each solved ``repeats``
    times afresh (median wall time): what it touches with, N_total (N), contact lengths (m), drive
    force (N), the object's pose (m, rad), whether it is stable, and the seconds. The table of
    docs/validation.md, printed by scripts/exact_grip_table.py."""
    from ..analytic.grip import solve_grip
    from .run import ideal_shape
    from .study import load_study

    if not isinstance(repeats, int) or repeats < 1:
        raise ParameterError("repeats", repeats, "an integer >= 1")
    rows = []
    for name in studies:
        for case in load_study(name).cases:
            upper, lower = bend_lines(case.config)
            _, shape = ideal_shape(case, upper, lower)
            for preload in case.preloads:
                walls = []
                for _ in range(repeats):
                    t = time.perf_counter()
                    g = solve_grip(
                        case.config, shape, preload, case.friction, hold_pose=case.pose == "held", method="exact"
                    )
                    walls.append(time.perf_counter() - t)
                rows.append(
                    {
                        "case": case.name,
                        "pose": case.pose,
                        "preload_m": preload,
                        "contacts": [[c.kind for c in f.contacts] for f in g.fingers],
                        "N_total": g.normal_force_total,
                        "contact_lengths_m": tuple(g.contact_lengths),
                        "drive_force": g.drive_force,
                        "object_pose": tuple(g.object_pose),
                        "stable": g.admissibility.stable,
                        "seconds": float(np.median(walls)),
                        "all_seconds": walls,
                    }
                )
    return rows


DISCRETE_ELEMENTS = (80, 160, 320)
"""Resolutions of ``discrete_convergence_cases`` (SLSQP's default 500 iterations stop short at 320)."""
DISCRETE_MAX_ITER = 3000
"""SLSQP iterations allowed there (the Model 1 circle at 320 elements converges within them, 151 s)."""


def _discrete_runs(task) -> dict:
    """One grip of ``discrete_convergence_cases``: (study name, case name, preload, elements) -> its
    numbers."""
    from ..analytic.grip import GripSettings, solve_grip
    from .run import ideal_shape
    from .study import load_study

    name, case_name, preload, n = task
    case = next(c for c in load_study(name).cases if c.name == case_name)
    _, shape = ideal_shape(case, *bend_lines(case.config))
    t = time.perf_counter()
    try:
        g = solve_grip(
            case.config,
            shape,
            preload,
            case.friction,
            GripSettings(elements=n, max_iter=DISCRETE_MAX_ITER),
            hold_pose=case.pose == "held",
            method="discrete",
        )
    except ConvergenceError as err:
        return {"error": err.message, "seconds": time.perf_counter() - t}
    return {
        "N_total": g.normal_force_total,
        "contact_lengths_m": tuple(g.contact_lengths),
        "drive_force": g.drive_force,
        "kkt_residual": g.kkt_residual,
        "seconds": time.perf_counter() - t,
    }


def discrete_convergence_cases(
    studies=("default", "model2-y0-circle"),
    elements=DISCRETE_ELEMENTS,
    jobs: int | None = None,
    cases: tuple | None = None,
) -> list[dict]:
    """Every grip (case and preload) of the shipped ``studies`` (or of the cases named in ``cases``): the
    discrete grip at ``elements`` (increasing; SLSQP up to DISCRETE_MAX_ITER iterations; on
    ``jobs`` workers), extrapolated at its observed order where it converges monotonically
    (``metrics.limit``), beside the exact grip: N_total (N), contact lengths (m), drive force (N)
    each, and the discrete solves' errors and seconds. Issue 12's cross-check, printed by
    scripts/discrete_vs_exact.py."""
    from ..analytic.grip import GripSettings, solve_grip
    from ..analytic.sweep import sweep
    from .metrics import limit
    from .run import ideal_shape
    from .study import load_study

    elements = tuple(elements)
    if not elements:
        raise ParameterError("elements", elements, "at least one resolution")
    for n in elements:
        GripSettings(elements=n)  # (its own bounds, named)
    if any(b <= a for a, b in zip(elements, elements[1:])):
        raise ParameterError("elements", elements, "increasing resolutions (the extrapolation refines them)")
    every = [(name, case) for name in studies for case in load_study(name).cases]
    if cases is not None:
        known = {case.name for _, case in every}
        if unknown := [c for c in cases if c not in known]:
            raise ParameterError("cases", unknown, f"cases of the studies {tuple(studies)}: {sorted(known)}")
    grips = [(name, case, p) for name, case in every if cases is None or case.name in cases for p in case.preloads]
    tasks = [(name, case.name, preload, n) for name, case, preload in grips for n in elements]
    runs = sweep(_discrete_runs, tasks, jobs=jobs)
    rows = []
    for i, (name, case, preload) in enumerate(grips):
        _, shape = ideal_shape(case, *bend_lines(case.config))
        exact = solve_grip(case.config, shape, preload, case.friction, hold_pose=case.pose == "held", method="exact")
        mine = runs[i * len(elements) : (i + 1) * len(elements)]
        row = {
            "case": case.name,
            "preloads": len(case.preloads),
            "preload_m": preload,
            "elements": tuple(elements),
            "runs": mine,
            "exact": {
                "N_total": exact.normal_force_total,
                "contact_lengths_m": tuple(exact.contact_lengths),
                "drive_force": exact.drive_force,
            },
        }
        if all("error" not in r for r in mine):
            for key, values in (
                ("N_total", [r["N_total"] for r in mine]),
                ("contact_upper_m", [r["contact_lengths_m"][0] for r in mine]),
                ("contact_lower_m", [r["contact_lengths_m"][1] for r in mine]),
                ("drive_force", [r["drive_force"] for r in mine]),
            ):
                value, order, steady = limit(values, list(elements))
                row[key] = {"limit": value, "order": order, "monotone": steady}
        rows.append(row)
    return rows


def out_of_plane_cases(studies=("default", "model2-y0-circle")) -> list[dict]:
    """The exact grip of every case of the shipped ``studies`` (its first preload) pulled along z
    (``analytic.holding_force_z`` with its feedback): the planar mu N and, with the twist's moment
    alone (``"moment"``) and with the projection's shortening too (``"full"``), F_z (mu N at slip),
    the rise, the fixed point's iterations and time (one run), the object's z displacement at full
    slip, the fingers' largest twists, the pull at the first slip and the number of slip events, or
    the error where the feedback has no fixed point. The table of docs/validation.md, printed by
    scripts/out_of_plane_table.py."""
    from ..analytic.grip import solve_grip
    from ..analytic.out_of_plane import holding_force_z
    from .run import ideal_shape
    from .study import load_study

    rows = []
    for name in studies:
        for case in load_study(name).cases:
            upper, lower = bend_lines(case.config)
            _, shape = ideal_shape(case, upper, lower)
            preload = case.preloads[0]
            g = solve_grip(case.config, shape, preload, case.friction, hold_pose=case.pose == "held", method="exact")
            row = {"case": case.name, "preload_m": preload, "planar_force_z": case.friction * g.normal_force_total}
            for key, shortening in (("moment", False), ("full", True)):
                start = time.perf_counter()
                try:
                    h = holding_force_z(g, case.friction, shortening=shortening)
                except ConvergenceError as err:
                    row[key] = {"error": err.message, "seconds": time.perf_counter() - start}
                    continue
                row[key] = {
                    "force_z": h.force_z,
                    "rise": h.rise,
                    "normal_force_slip": h.normal_force_slip,
                    "feedback_iterations": h.feedback_iterations,
                    "seconds": time.perf_counter() - start,
                    "z_slip_m": h.z_slip,
                    "max_twist": h.max_twist,
                    "first_slip_force_z": h.slips[0].force_z,
                    "events": len(h.slips),
                }
            rows.append(row)
    return rows


def out_of_plane_profiles(
    case_name: str = "model1-y0.1-circle",
    elements=(40, 80, 160),
    study: str = "default",
    pull_z_rate=None,
    pull_z_time_limit=None,
    shortening: bool = True,
):
    """The fingers' z displacement along s during MuJoCo's z pull of one shipped case (its first
    preload) at each resolution in ``elements``, against the analytic out-of-plane response at full
    slip (``holding_force_z`` of the exact grip, with its feedback): per resolution, per finger,
    the simulated and analytic z where the analytic |w| peaks, the profile's largest difference over
    that peak (``sim.report.out_of_plane_profile``), the same of the twist phi (flex fingers), the
    simulated F_z and the time. Printed by
    scripts/out_of_plane_profile.py (docs/validation.md). ``pull_z_rate``: N/s of the z pull's force
    ramp (None: the default, ``SimSettings.pull_z_rate``); the fingers' z lags its static value at
    the default rate. ``pull_z_time_limit``: s the pull may take (None: SLOW_PULL_TIME_LIMIT with a
    rate of its own, else the default). ``shortening``: ``holding_force_z``'s (False: the twist's
    moment alone fed back, for a grip whose feedback with the shortening has no fixed point). Each
    row also holds MuJoCo's grip N_total (``normal_force``), on which its F_z's rise is read."""
    from ..analytic.grip import solve_grip
    from ..analytic.out_of_plane import holding_force_z
    from ..sim.objects import GraspObject
    from ..sim.report import out_of_plane_profile
    from .run import ideal_shape
    from .study import load_study

    cases = {c.name: c for c in load_study(study).cases}
    if case_name not in cases:
        raise ParameterError("case_name", case_name, f"a case of the {study} study: {sorted(cases)}")
    case = cases[case_name]
    slower = {} if pull_z_rate is None else {"pull_z_rate": pull_z_rate, "pull_z_time_limit": SLOW_PULL_TIME_LIMIT}
    if pull_z_time_limit is not None:
        slower["pull_z_time_limit"] = pull_z_time_limit
    if not isinstance(shortening, bool):
        raise ParameterError("shortening", shortening, "True or False")
    all_settings = [SimSettings(elements=n, **slower) for n in elements]  # (bad input named before any solve)
    _, shape = ideal_shape(case, *bend_lines(case.config))
    preload, held = case.preloads[0], case.pose == "held"
    grip = solve_grip(case.config, shape, preload, case.friction, hold_pose=held, method="exact")
    analytic = holding_force_z(grip, case.friction, shortening=shortening)
    obj = GraspObject(shape, density=case.object_density, friction=case.friction)
    rows = []
    for n, settings in zip(elements, all_settings):  # (a slower ramp needs longer to reach the capacity and slide)
        start = time.perf_counter()
        sim = simulate_grip(case.config, obj, settings, preload=preload, pulls={"z"}, hold_pose=held)
        profiles = out_of_plane_profile(sim.pull_z, analytic)
        fingers = []
        for p in profiles:
            i = int(np.argmax(np.abs(p["analytic"])))
            finger = {
                "s_peak": float(p["s"][i]),
                "simulated": float(p["simulated"][i]),
                "analytic": float(p["analytic"][i]),
                "error": p["error"],
            }
            if p["twist_error"] is not None:
                j = int(np.argmax(np.abs(p["twist_analytic"])))
                finger |= {
                    "twist_s_peak": float(p["twist_s"][j]),
                    "twist_simulated": float(p["twist_simulated"][j]),
                    "twist_analytic": float(p["twist_analytic"][j]),
                    "twist_error": p["twist_error"],
                }
            fingers.append(finger)
        rows.append(
            {
                "elements": n,
                "fingers": fingers,
                "force_z": sim.holding_force_z,
                "normal_force": sim.normal_force_total,
                "outcome": sim.pull_z.outcome.value,
                "seconds": time.perf_counter() - start,
            }
        )
    return {
        "case": case_name,
        "force_z_analytic": analytic.force_z,
        "force_z_planar": analytic.planar_force_z,
        "mu": case.friction,
        "shortening": shortening,
        "z_slip": analytic.z_slip,
        "pull_z_rate": pull_z_rate,
        "rows": rows,
    }
