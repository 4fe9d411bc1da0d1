"""The design search: for each model and arrangement of the space, scipy's differential evolution
over the free design variables (each generation's candidates evaluated on the sweep engine's
workers), then a local polish (Nelder-Mead) of the best feasible design; every evaluation kept for
the Pareto front of contact length, holding force and peak stress.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..analytic.errors import ParameterError
from ..analytic.sweep import machine_cores, sweep
from .evaluate import Design, Evaluation, evaluate
from .problem import Bounds, DesignProblem


@dataclass(frozen=True)
class Variables:
    """The design variables of one model and arrangement: their names and bounds in the order of
    the search's vector (fixed ones, lo == hi, are left out of it)."""

    model: int
    arrangement: str
    names: tuple[str, ...]
    bounds: tuple[Bounds, ...]

    @classmethod
    def of(cls, problem: DesignProblem, model: int, arrangement: str) -> "Variables":
        sp, st = problem.space, problem.strip
        pairs = [("y0_L", sp.y0_L)]
        if model == 2:
            pairs.append(("phi0_deg", sp.phi0_deg))
        pairs += [
            ("stroke_L", sp.stroke_L),
            ("preload_L", sp.preload_L),
            ("thickness", st.thickness),
            ("width", st.width),
            ("length", st.length),
        ]
        for k in range(sp.segments):
            pairs += [
                (f"segment{k}_start_L", sp.segment_start_L),
                (f"segment{k}_length_L", sp.segment_length_L),
                (f"segment{k}_factor", sp.segment_factor),
            ]
        return cls(model, arrangement, tuple(n for n, _ in pairs), tuple(b for _, b in pairs))

    @property
    def free(self) -> list[int]:
        return [i for i, b in enumerate(self.bounds) if not b.fixed]

    def design(self, x) -> Design:
        """The design at the free variables' values ``x`` (the fixed ones at their value)."""
        values = {n: b.lo for n, b in zip(self.names, self.bounds)}
        for i, v in zip(self.free, np.asarray(x, dtype=float)):
            b = self.bounds[i]
            values[self.names[i]] = float(min(max(v, b.lo), b.hi))
        k, segments = 0, []
        while f"segment{k}_start_L" in values:
            start = values[f"segment{k}_start_L"]
            segments.append((start, start + values[f"segment{k}_length_L"], values[f"segment{k}_factor"]))
            k += 1
        return Design(
            self.model,
            self.arrangement,
            values["y0_L"],
            values.get("phi0_deg", 0.0),
            values["stroke_L"],
            values["preload_L"],
            values["thickness"],
            values["width"],
            values["length"],
            tuple(sorted(segments)),
        )

    def vector(self, design: Design) -> np.ndarray:
        """The free variables of ``design`` (the inverse of ``design``)."""
        values = {
            "y0_L": design.y0_L,
            "phi0_deg": design.phi0_deg,
            "stroke_L": design.stroke_L,
            "preload_L": design.preload_L,
            "thickness": design.thickness,
            "width": design.width,
            "length": design.length,
        }
        for k, (a, b, f) in enumerate(design.segments):
            values |= {f"segment{k}_start_L": a, f"segment{k}_length_L": b - a, f"segment{k}_factor": f}
        return np.array([values[self.names[i]] for i in self.free])


def _evaluate_chunk(task) -> list[Evaluation]:
    """A worker's share of a generation: (problem, designs)."""
    problem, designs = task
    return [evaluate(problem, d) for d in designs]


@dataclass(frozen=True)
class DesignResult:
    """What the search found (SI): ``best`` (the best feasible design's evaluation with its grip, or
    where none is feasible the least infeasible one, ``feasible`` False, ``binding`` the
    requirement that binds); ``by_layout`` the best of each (model, arrangement) searched;
    ``front``: the feasible designs no other beats in contact length, holding force and peak
    stress at once (by contact length); ``evaluations`` made, ``seconds`` of wall time, and the
    evaluations per second per worker process (``rate``)."""

    problem: DesignProblem
    best: Evaluation
    by_layout: tuple[Evaluation, ...]
    front: tuple[Evaluation, ...]
    evaluations: int
    seconds: float
    jobs: int

    @property
    def feasible(self) -> bool:
        return self.best.feasible

    @property
    def binding(self) -> str | None:
        return None if self.feasible else self.best.binding

    @property
    def rate(self) -> float:
        return self.evaluations / self.seconds / self.jobs if self.seconds > 0 else math.inf


def pareto_front(evaluations) -> list[Evaluation]:
    """The feasible evaluations that no other feasible one matches or beats in contact length,
    holding force and peak stress at once (strictly in one), by contact length (longest first)."""
    feasible = [e for e in evaluations if e.feasible]
    pts = np.array([(e.contact_length, e.holding_force_z, -e.peak_stress) for e in feasible]).reshape(-1, 3)
    keep = []
    for i, p in enumerate(pts):
        dominated = np.any(np.all(pts >= p, axis=1) & np.any(pts > p, axis=1))
        if not dominated:
            keep.append(feasible[i])
    unique: dict = {}
    for e in keep:
        unique.setdefault((round(e.contact_length, 9), round(e.holding_force_z, 6), round(e.peak_stress, -3)), e)
    return sorted(unique.values(), key=lambda e: -e.contact_length)


def search(problem: DesignProblem, progress=None) -> DesignResult:
    """The best designs for ``problem`` (see the module docstring); ``progress(text)`` hears of each
    generation. Reproducible: the same problem and seed give the same designs whatever ``jobs``."""
    from scipy.optimize import differential_evolution, minimize

    if not isinstance(problem, DesignProblem):
        raise ParameterError("problem", problem, "a DesignProblem")
    settings = problem.search
    jobs = settings.jobs
    workers_n = jobs or machine_cores()
    say = progress or (lambda text: None)
    t0 = time.perf_counter()
    seen: list[Evaluation] = []

    def run(designs: list[Design]) -> list[Evaluation]:
        if workers_n > 1 and len(designs) > 1:  # two chunks per worker, one task each, back in order
            n = min(len(designs), 2 * workers_n)
            done = sweep(_evaluate_chunk, [(problem, designs[i::n]) for i in range(n)], jobs=workers_n)
            out: list = [None] * len(designs)
            for i, part in enumerate(done):
                out[i::n] = part
        else:
            out = [evaluate(problem, d) for d in designs]
        seen.extend(out)
        return out

    by_layout = []
    layouts = [(m, a) for m in problem.space.models for a in problem.space.arrangements]
    for n, (model, arrangement) in enumerate(layouts):
        var = Variables.of(problem, model, arrangement)
        free = var.free
        if not free:
            best = run([var.design([])])[0]
            by_layout.append(best)
            continue
        bounds = [(var.bounds[i].lo, var.bounds[i].hi) for i in free]
        generation = [0]

        def batch(func, xs, var=var):
            return [e.fitness for e in run([var.design(x) for x in xs])]

        tell = _teller(var, generation, seen, settings.generations, say)
        differential_evolution(
            lambda x: 0.0,  # (the workers' map, ``batch``, evaluates)
            bounds,
            popsize=settings.population,
            maxiter=settings.generations,
            seed=settings.seed + 1009 * n,
            workers=batch,
            updating="deferred",
            polish=False,
            init="sobol",
            tol=0.0,
            atol=0.0,
            callback=tell,
        )
        mine = [e for e in seen if e.design.model == model and e.design.arrangement == arrangement]
        by_layout.append(min(mine, key=lambda e: e.fitness))
    best = min(by_layout, key=lambda e: e.fitness)
    if best.feasible and settings.polish_evaluations:
        var = Variables.of(problem, best.design.model, best.design.arrangement)
        if var.free:
            lo = np.array([var.bounds[i].lo for i in var.free])
            hi = np.array([var.bounds[i].hi for i in var.free])

            def one(x):
                return run([var.design(np.clip(x, lo, hi))])[0].fitness

            say("local polish of the best design")
            x0 = var.vector(best.design)
            minimize(
                one,
                x0,
                method="Nelder-Mead",
                options={
                    "maxfev": settings.polish_evaluations,
                    "xatol": 1e-6,
                    "fatol": 1e-9,
                    "initial_simplex": _simplex(x0, lo, hi),
                },
            )
            best = min(
                (
                    e
                    for e in seen
                    if e.design.model == best.design.model and e.design.arrangement == best.design.arrangement
                ),
                key=lambda e: e.fitness,
            )
    best = evaluate(problem, best.design, keep_grip=True)
    return DesignResult(
        problem,
        best,
        tuple(by_layout),
        tuple(pareto_front(seen)),
        len(seen),
        time.perf_counter() - t0,
        workers_n,
    )


def _teller(var: Variables, generation: list, seen: list, generations: int, say):
    """differential_evolution's callback for one layout: tells ``say`` the best so far."""

    def tell(intermediate_result):
        generation[0] += 1
        mine = [e for e in seen if e.design.model == var.model and e.design.arrangement == var.arrangement]
        best_now = min(mine, key=lambda e: e.fitness)
        say(
            f"model {var.model} {var.arrangement}: generation {generation[0]} of {generations}, "
            f"best {_describe(best_now)}"
        )

    return tell


def _simplex(x0, lo, hi, fraction: float = 0.05) -> np.ndarray:
    """Nelder-Mead's first simplex: x0 and a step of ``fraction`` of each variable's range, inwards."""
    pts = [x0]
    for i in range(len(x0)):
        p = x0.copy()
        step = fraction * (hi[i] - lo[i])
        p[i] = p[i] + step if p[i] + step <= hi[i] else p[i] - step
        pts.append(p)
    return np.array(pts)


def _describe(e: Evaluation) -> str:
    if e.feasible:
        return (
            f"contact {1e3 * e.contact_length:.2f} mm, F_z {e.holding_force_z:.3g} N, "
            f"stress {e.peak_stress / 1e6:.0f} MPa"
        )
    return f"infeasible ({e.binding})"
