"""The metric policy of a validation: how the simulated and the analytic grip of a case are
compared (which resolutions, extrapolated or not, when a pull-out counts as compared), and against
which target. Pure functions of the solvers' results: ``Metric`` values, no files."""

from __future__ import annotations

import math

import numpy as np

from ..analytic.grip import GripPrediction
from ..analytic.pullout import PulloutCurve, PulloutOutcome
from ..sim.results import GripResult
from .results import Metric
from .study import Targets

NEGLIGIBLE_PULLOUT_MU_N = 0.01
"""Both pull-out peaks below this fraction of mu N: the fingers push the object out by themselves,
F_x = 0 in both (relative differences of two near-zero forces mean nothing)."""


def rel(a, b) -> float | None:
    """a / b - 1 (None when either is missing; inf for a nonzero a against b = 0)."""
    if a is None or b is None:
        return None
    return float(a) / float(b) - 1.0 if b != 0 else (0.0 if a == 0 else float("inf"))


def extrapolate(values, elements) -> tuple[float, float | None]:
    """Richardson extrapolation of a discretised quantity to infinitely many elements, and the order
    used: with three or more resolutions refined by a constant ratio, the order observed on the
    finest three (when the differences keep their sign and the order lies in [0.5, 4]), else order
    2 from the finest two; one resolution gives its value (order None)."""
    v = [float(x) for x in values]
    if len(v) < 2:
        return v[-1], None
    r = elements[-1] / elements[-2]
    order = 2.0
    if len(v) >= 3 and abs(elements[-2] / elements[-3] - r) < 1e-9:
        d1, d2 = v[-2] - v[-3], v[-1] - v[-2]
        if d1 != 0.0 and d2 != 0.0 and (d1 > 0) == (d2 > 0):
            p = math.log(d1 / d2) / math.log(r)
            if 0.5 <= p <= 4.0:
                order = p
    return v[-1] + (v[-1] - v[-2]) / (r**order - 1.0), order


def monotone(values) -> bool:
    """Whether a quantity over refinements moves one way (fewer than three values: True)."""
    d = np.diff(np.asarray(values, dtype=float))
    return bool(np.all(d >= 0) or np.all(d <= 0))


def limit(values, elements) -> tuple[float, float | None, bool]:
    """(value, order, monotone): ``extrapolate``'s limit and order where the values converge
    monotonically; where they do not, the finest value, order None and False (a convergence that
    turns back is not extrapolated)."""
    if not monotone(values):
        return float(values[-1]), None, False
    value, order = extrapolate(values, elements)
    return value, order, True


def centerline_distance(sim: GripResult, grip: GripPrediction) -> float:
    """Largest distance (m) between the simulated centrelines and the analytic ones at the same s."""
    out = 0.0
    for pts, s, f in zip(sim.centerlines, sim.arc_lengths, grip.fingers):
        x = np.interp(s, f.s, f.points[:, 0])
        y = np.interp(s, f.s, f.points[:, 1])
        out = max(out, float(np.max(np.hypot(pts[:, 0] - x, pts[:, 1] - y))))
    return out


def compare(value: float | None, target: float, at: str, note: str = "", **details) -> Metric:
    """A metric that passes when ``value`` is a finite number within +-``target``."""
    ok = value is not None and math.isfinite(value) and abs(value) <= target
    return Metric(value, target, bool(ok), at, note, details)


def holding_force_metric(
    finest: GripResult,
    mu: float,
    n_sim: float,
    n_an: float,
    elements: int,
    target: float,
    out_of_plane: dict | None = None,
) -> Metric:
    """F_z: the finest simulation's z-pull force carried by Coulomb's law to the extrapolated N
    (F_z * N_extrapolated / N_finest) against the analytic prediction: the out-of-plane one
    (``out_of_plane["force_z"]``: mu N at slip with the twist's feedback) where it was solved, else
    the planar mu N (the basis says which and why). Details: the planar mu N, the sliding force
    against mu N of the grip (sliding_ratio) and against mu N where it was read (coulomb_ratio;
    normal_force_change, how far N had moved from the grip's)."""
    planar = mu * n_an
    fz_an, basis = planar, "mu N planar"
    if out_of_plane is not None and "force_z" in out_of_plane:
        fz_an, basis = out_of_plane["force_z"], "out-of-plane mu N at slip"
    elif out_of_plane is not None:
        basis = f"mu N planar (the out-of-plane prediction failed: {out_of_plane.get('error')})"
    sliding_ratio = fz_sim = coulomb_ratio = normal_change = None
    pz = finest.pull_z
    if pz is not None and pz.left_grip and finest.normal_force_total > 0:
        sliding_ratio = pz.value / (mu * finest.normal_force_total)
        fz_sim = pz.value * n_sim / finest.normal_force_total
        if pz.normal_force_at_value:  # Coulomb's law in MuJoCo, apart from the change of N during the pull
            coulomb_ratio = pz.value / (mu * pz.normal_force_at_value)
            normal_change = pz.normal_force_at_value / finest.normal_force_total - 1.0
    ratio = "n/a" if sliding_ratio is None else f"{sliding_ratio:.3f}"
    return compare(
        rel(fz_sim, fz_an),
        target,
        f"sim {elements} (z pull, sliding force / (mu N) = {ratio}) times extrapolated N, vs {basis}",
        sim=fz_sim,
        analytic=fz_an,
        analytic_planar=planar,
        sliding_ratio=sliding_ratio,
        coulomb_ratio=coulomb_ratio,
        normal_force_change=normal_change,
        criterion=pz.criterion if pz else None,
        outcome=pz.outcome.value if pz else None,
    )


def _at_equal_displacement(displacement, force, ref_displacement, ref_force, upto: float = math.inf) -> list:
    """(u, force interpolated at u, reference force) at each reference displacement u past the
    start and before ``upto`` that the curve (``displacement``, ``force``) reached, where the
    reference force is positive."""
    if not len(displacement):
        return []
    reach = float(np.max(displacement))
    order = np.argsort(displacement, kind="stable")
    return [
        (float(u), float(np.interp(u, displacement[order], force[order])), float(fr))
        for u, fr in zip(ref_displacement, ref_force)
        if 0.0 < u <= reach and u < upto and fr > 0.0
    ]


def pull_curves(sim: GripResult, pull_an: PulloutCurve, upto: float = math.inf) -> dict:
    """Both pull-out curves at the analytic steps past the start, before displacement ``upto``, that
    the simulated pull reached (the simulated force interpolated at the analytic displacement):
    how far apart the curves are where both followed the object, whether or not it came out."""
    out: dict[str, list[float]] = {"displacement": [], "sim": [], "analytic": [], "rel": []}
    p = sim.pull_x
    if p is None or len(p.displacement) < 2:
        return out
    for u, fs, fa in _at_equal_displacement(p.displacement, p.force, pull_an.displacement, pull_an.force, upto):
        out["displacement"].append(u)
        out["sim"].append(fs)
        out["analytic"].append(fa)
        out["rel"].append(fs / fa - 1.0)
    return out


def curve_disagreement(curve: PulloutCurve, reference: PulloutCurve) -> tuple[float, float] | None:
    """The largest relative difference curve / reference - 1 of two analytic pull-out curves, at the
    reference's displacements past its start that both reached (``curve``'s force interpolated),
    and where it is; None where they share no such displacement."""
    pairs = _at_equal_displacement(curve.displacement, curve.force, reference.displacement, reference.force)
    rels = [(f / fr - 1.0, u) for u, f, fr in pairs]
    return max(rels, key=lambda d: abs(d[0])) if rels else None


def _peaks_before(sim: GripResult, pull_an: PulloutCurve, upto: float) -> tuple[float, float]:
    """(simulated, analytic) peak pull force over the displacements below ``upto``."""
    p = sim.pull_x
    assert p is not None
    fs = p.force[p.displacement < upto]
    fa = pull_an.force[pull_an.displacement < upto]
    return (float(max(fs.max(), 0.0)) if len(fs) else 0.0), (float(fa.max()) if len(fa) else 0.0)


def pullout_metric(
    sim: GripResult,
    pull_an: PulloutCurve,
    mu_n: float,
    targets: Targets,
    at: str,
    yield_curvature: float = math.inf,
    grip_yields: bool = False,
) -> Metric:
    """F_x is a number to compare only when both say the object came out; an object that neither can
    pull through the base opening agrees in kind, and its "peak" is just where each stopped. An object
    that the fingers push out by themselves (both peaks below NEGLIGIBLE_PULLOUT_MU_N of mu N) has
    F_x = 0 in both. A jam is an analytic curve that ends at the base or in a jump. An analytic curve
    whose solver gave up is a failure, never an agreement, however high its force had climbed: a
    solver that stops proves nothing about the object. Curves and peaks are compared up to where the
    analytic path bends the strip to ``yield_curvature`` (1/length; its yield strength): past it the
    elastic strip of both models is no longer the real one (a grip already past it, ``grip_yields``,
    is compared whole, and the note says so; a grip within it whose pull-out starts past it, the
    sliding friction building up at the grip's pose, has nothing before yield to compare). So an
    analytic path followed to that point whose solver gave up only past it covers the whole compared
    range: it agrees where the simulated object does not come out before the yield displacement
    either (F_x is then bounded by the strip's strength), as a jam agrees where it stays in up to
    there. ``sim`` is the run whose x pull is compared, ``at`` says which."""
    sim_out = sim.pull_x is not None and sim.pull_x.left_grip
    an_out = pull_an.outcome.came_out
    note = f"sim: {sim.pull_x.criterion if sim.pull_x else 'no pull'}; analytic ({pull_an.method} grip): " + (
        f"{pull_an.outcome}" + (f" ({pull_an.reason})" if pull_an.reason else "")
    )
    f = pull_an.force
    j = pull_an.yield_index(yield_curvature)
    upto = math.inf
    if grip_yields:  # whatever the pulled path's own curvature says (a coarse discrete grip's is lower)
        note += "; the grip itself bends the strip past its yield strength (compared as an elastic strip)"
    elif j == 0:
        upto = float(pull_an.displacement[0])
        note += (
            "; the pull's sliding friction, building up at the grip's pose, bends the strip past its yield "
            "strength before the object moves (the grip itself is within it): nothing before yield to compare"
        )
    elif j is not None:
        upto = float(pull_an.displacement[j])
        note += f"; the analytic path reaches the strip's yield strength at {1e3 * upto:.3g} mm: compared before it"
    curve = pull_curves(sim, pull_an, upto)
    curve_note = (
        "; the curves at equal displacement, sim / analytic - 1: "
        + ", ".join(f"{r:+.0%} at {1e3 * u:.3g} mm" for u, r in zip(curve["displacement"], curve["rel"]))
        if curve["displacement"]
        else ""
    )
    sim_peak, an_peak = (
        _peaks_before(sim, pull_an, upto)
        if sim.pull_x is not None and math.isfinite(upto)
        else (sim.pullout_force_x, pull_an.peak)
    )
    details = {
        "sim": sim_peak,
        "analytic": an_peak,
        "sim_outcome": sim.pull_x.outcome.value if sim.pull_x else None,
        "analytic_outcome": pull_an.outcome.value,
        "analytic_method": pull_an.method,
        "yield_displacement": upto if math.isfinite(upto) else None,
        "curves": curve,
    }
    target = targets.pullout_force_rel
    sim_out_before = sim_out and (
        not math.isfinite(upto) or sim.pull_x is None or float(sim.pull_x.displacement[-1]) < upto
    )
    if math.isfinite(upto) and (not an_out and not pull_an.outcome.jammed or upto <= pull_an.displacement[0]):
        ok = not sim_out_before
        return Metric(
            None,
            target,
            ok,
            at,
            note
            + "; the analytic path was followed to the strip's yield strength and "
            + ("its solver gave up" if pull_an.outcome is PulloutOutcome.SOLVER else f"ended ({pull_an.outcome})")
            + " only past it, outside the compared range: "
            + (
                "neither lets the object out before the strip yields (F_x is bounded by the strip's strength, "
                "not by friction)"
                if ok
                else "the simulated object comes out before the strip yields, the analytic one does not"
            )
            + curve_note,
            details,
        )
    if not an_out and not pull_an.outcome.jammed:
        climbed = (
            f" after its force had climbed to {pull_an.peak:.3g} N ({pull_an.peak / f[0]:.3g} times its "
            "start; a jam is likely, not shown)"
            if len(f) >= 2 and f[0] > 0
            else ""
        )
        return Metric(
            None,
            target,
            False,
            at,
            note + f"; not compared: the analytic pull-out failed{climbed}, and a failed solver "
            "counts as a miss, never as agreement" + curve_note,
            details,
        )
    value: float | None
    if sim_out and an_out and max(sim_peak or 0.0, an_peak) <= NEGLIGIBLE_PULLOUT_MU_N * mu_n:
        value, ok = None, True
        note += "; both near 0 (below 1% of mu N): the fingers push the object out, it needs no pull"
    elif sim_out and an_out:
        value = rel(sim_peak, an_peak)
        ok = value is not None and abs(value) <= target
    else:
        value, ok = None, sim_out_before == an_out
        kept = (
            "both keep the object (the analytic pull jams: its force passes the jam force, the object wedged)"
            if pull_an.outcome is PulloutOutcome.JAMMED
            else "both keep the object (it cannot leave through the base opening)"
        )
        note += "; not compared: " + (kept if ok else "one solver lets the object out, the other does not")
    return Metric(value, target, bool(ok), at, note + curve_note, details)
