"""Speed of the simulation (figures printed by scripts/benchmark_sim.py): wall time and real-time
factor of the default gripper's load condition and of a full grip with both pull tests, the median
of several runs; the analytic solution of the same load condition is timed in the same run as the
baseline. Targets (issue 4): load condition <= 10 s, full grip <= 30 s on the 2-core machine.
``validate_study``: wall time of the whole default validation study with its report (issue 5:
<= 10 minutes), the full grip timed in the same run as its baseline."""

from __future__ import annotations

import time

import numpy as np

from analytic.errors import ParameterError
from analytic.gripper import bend_lines

from .defaults import default_gripper
from .report import ideal_object
from .settings import SimSettings
from .simulate import simulate_grip

LOAD_TARGET_S = 10.0
GRIP_TARGET_S = 30.0
STUDY_TARGET_S = 600.0


def _runs(fn, repeats):
    walls, results = [], []
    for _ in range(repeats):
        t = time.perf_counter()
        results.append(fn())
        walls.append(time.perf_counter() - t)
    return walls, results


def _figures(walls, results) -> dict:
    k = int(np.argsort(walls)[len(walls) // 2])
    r = results[k]
    d = r.diagnostics
    return {"wall_s": float(np.median(walls)), "all_wall_s": [float(w) for w in walls],
            "simulated_s": d["simulated_time"], "steps": d["steps"],
            "stepping_wall_s": d["wall_time"], "real_time_factor": d["real_time_factor"]}


def run_all(repeats: int = 3, elements: int = 40) -> dict:
    cfg = default_gripper()
    settings = SimSettings(elements=elements)
    walls, _ = _runs(lambda: bend_lines(cfg), 5)
    out = {"elements": elements, "analytic_load_s": float(np.median(walls))}
    walls, results = _runs(lambda: simulate_grip(cfg, settings=settings), repeats)
    out["load"] = _figures(walls, results)
    obj, _ = ideal_object(cfg, "circle")
    L = cfg.finger.length
    walls, results = _runs(lambda: simulate_grip(cfg, obj, settings, preload=-0.005 * L), repeats)
    out["grip"] = _figures(walls, results)
    out["grip"]["normal_force_total"] = results[0].normal_force_total
    out["targets_s"] = {"load": LOAD_TARGET_S, "grip": GRIP_TARGET_S}
    return out


def validate_study(repeats: int = 3) -> dict:
    """The embedded default study, run ``repeats`` times into a scratch report each: the wall time of
    each run and of each case run in it, their medians, and the default circle grip with both pulls
    (the baseline, once before each study run)."""
    import tempfile
    from pathlib import Path

    from .study import load_study
    from .validate import run_study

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
        for r in report["results"]:
            cases.setdefault(f"{r['case']} {1e3 * r['preload']:+.2f} mm", []).append(r["wall_s"])
    return {"study_s": float(np.median(walls)), "all_study_s": walls, "baseline_grip_s": float(np.median(baselines)),
            "all_baseline_grip_s": baselines, "cases_s": {k: float(np.median(v)) for k, v in cases.items()},
            "target_s": STUDY_TARGET_S}
