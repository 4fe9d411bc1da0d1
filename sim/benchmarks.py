"""Speed of the simulation (figures printed by scripts/benchmark_sim.py): wall time and real-time
factor of the default gripper's load condition and of a full grip with both pull tests, the median
of several runs; the analytic solution of the same load condition is timed in the same run as the
baseline. Targets (issue 4): load condition <= 10 s, full grip <= 30 s on the 2-core machine.
The whole validation study's benchmark is ``leafgrip.validation.benchmarks``."""

from __future__ import annotations

import time

import numpy as np

from ..analytic.catalogue import default_gripper
from ..analytic.gripper import bend_lines
from .protocol import simulate_grip
from .report import ideal_object
from .settings import SimSettings

LOAD_TARGET_S = 10.0
GRIP_TARGET_S = 30.0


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
    return {
        "wall_s": float(np.median(walls)),
        "all_wall_s": [float(w) for w in walls],
        "simulated_s": d["simulated_time"],
        "steps": d["steps"],
        "stepping_wall_s": d["wall_time"],
        "real_time_factor": d["real_time_factor"],
    }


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
