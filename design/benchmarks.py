"""Timings of the design search (scripts/benchmark_design.py)."""

from __future__ import annotations

import time

import numpy as np

from ..analytic.errors import BranchError, ConvergenceError, ParameterError
from ..analytic.grip import solve_grip
from .evaluate import evaluate
from .run import shipped_design
from .search import Variables, search


def evaluation_benchmark(samples: int = 40, seed: int = 0) -> dict:
    """Median wall time of ``evaluate`` over ``samples`` designs drawn uniformly from the
    circle-60mm space (both models), and of the exact grip alone for those that reach it."""
    problem = shipped_design("circle-60mm")
    rng = np.random.default_rng(seed)
    walls, grips, feasible, graded = [], [], 0, 0
    for i in range(samples):
        var = Variables.of(problem, problem.space.models[i % len(problem.space.models)], "symmetric")
        x = [rng.uniform(var.bounds[j].lo, var.bounds[j].hi) for j in var.free]
        design = var.design(x)
        t = time.perf_counter()
        e = evaluate(problem, design)
        walls.append(time.perf_counter() - t)
        feasible += e.feasible
        if e.placed is not None and "grip" not in e.violations:
            config = design.config(problem)
            try:
                t = time.perf_counter()
                solve_grip(config, e.placed, design.preload, problem.requirements.friction, method="exact")
                grips.append(time.perf_counter() - t)
                graded += 1
            except (ConvergenceError, BranchError, ParameterError):
                pass
    return {
        "samples": samples,
        "feasible": int(feasible),
        "graded": graded,
        "evaluation_median_s": float(np.median(walls)),
        "grip_median_s": float(np.median(grips)) if grips else float("nan"),
    }


def search_benchmark(jobs=(1, 2)) -> list[dict]:
    """The whole circle-60mm search (no MuJoCo) with each number of workers."""
    problem = shipped_design("circle-60mm")
    out = []
    for n in jobs:
        r = search(problem.with_search(jobs=n))
        out.append(
            {
                "jobs": n,
                "seconds": r.seconds,
                "evaluations": r.evaluations,
                "rate": r.rate,
                "contact_length": r.best.contact_length,
            }
        )
    return out
