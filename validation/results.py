"""The typed result of a validation: ``CaseResult`` per case and preload, ``StudyReport`` for a
study. report.json (``StudyReport.to_json``, schema ``REPORT_SCHEMA``, documented in
docs/report-schema.md), summary.md and the terminal table (``validation.views``) are views of it.

SI units throughout (m, N, rad, s); relative differences are sim / analytic - 1."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..analytic.frozen import FrozenMap
from ..analytic.pullout import PulloutCurve
from ..analytic.rollover import RolloverCheck
from ..analytic.strength import StrengthCheck
from ..sim.results import PullTest

REPORT_SCHEMA = "leafgrip-report/6"
"""The version of report.json's layout: raised whenever a key changes meaning, moves or goes."""
REPORT_UNITS = {
    "length": "m (keys ending _L: fractions of the finger length L)",
    "force": "N",
    "moment": "N m",
    "angle": "rad (keys ending _deg: degrees)",
    "time": "s",
    "curvature": "1/m",
    "stress": "Pa",
    "relative": "sim / analytic - 1",
}
"""The units of report.json, written into it (its key ``units``)."""

METRICS = (
    "shape_L",
    "contact_length_upper",
    "contact_length_lower",
    "normal_force_total",
    "holding_force_z",
    "pullout_force_x",
)
"""The metrics of a case, in the order of the table; a study without pulls (``Study.quick``) has only
the first four (GRIP_METRICS)."""
GRIP_METRICS = METRICS[:4]
"""The metrics of the grip itself, without the pulls."""


def _frozen_map(value) -> FrozenMap:
    return FrozenMap(value or {})


@dataclass(frozen=True)
class Metric:
    """One comparison: ``value`` (sim / analytic - 1, or the shape distance in L; None when not
    compared), its ``target`` (the largest |value| that passes), ``passed``, ``at`` (the
    resolutions compared), ``note`` (why it was or was not compared) and ``details`` (the numbers
    behind it, by name: docs/report-schema.md lists them per metric)."""

    value: float | None
    target: float
    passed: bool
    at: str
    note: str = ""
    details: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "details", _frozen_map(self.details))

    def to_json(self) -> dict:
        out = {"value": self.value, "target": self.target, "pass": self.passed, "at": self.at}
        if self.note:
            out["note"] = self.note
        return {**out, **self.details}


@dataclass(frozen=True)
class SolverSide:
    """One solver's grips of a case over its resolutions (``elements`` per finger): the total normal
    force (N) at each and extrapolated (Richardson, with the ``order`` observed; None: one
    resolution, or a convergence that is not monotone), the (upper, lower) contact lengths (m) at
    each and extrapolated, the drive force (N), the object's pose (x, y, angle), and F_z (N) as
    this side reports it."""

    elements: tuple[int, ...]
    normal_force_total: tuple[float, ...]
    normal_force_extrapolated: float
    order: float | None
    contact_lengths: tuple[tuple[float, float], ...]
    contact_lengths_extrapolated: tuple[float, float]
    drive_force: tuple[float, ...]
    object_pose: tuple[tuple[float, float, float], ...]
    holding_force_z: float | None
    monotone: bool = field(default=True, kw_only=True)
    """Whether N_total moves one way over the resolutions; where not, ``normal_force_extrapolated``
    is the finest value (and ``order`` None): a convergence that turns back is not extrapolated."""

    def to_json(self) -> dict:
        return {
            "elements": list(self.elements),
            "normal_force_total": list(self.normal_force_total),
            "normal_force_extrapolated": self.normal_force_extrapolated,
            "order": self.order,
            "monotone": self.monotone,
            "contact_lengths": [list(c) for c in self.contact_lengths],
            "contact_lengths_extrapolated": list(self.contact_lengths_extrapolated),
            "drive_force": list(self.drive_force),
            "object_pose": [list(p) for p in self.object_pose],
            "holding_force_z": self.holding_force_z,
        }


@dataclass(frozen=True)
class DiscreteSide(SolverSide):
    """The discrete grip (``solve_grip(method="discrete")``) over the study's ``analytic_elements``:
    the independent cross-check of the exact grip, and the start of the pull-out; each grip's KKT
    residual. F_z = mu N extrapolated."""

    kkt_residual: tuple[float, ...]

    def to_json(self) -> dict:
        return {**super().to_json(), "kkt_residual": list(self.kkt_residual)}


@dataclass(frozen=True)
class AnalyticSide:
    """The analytic side: the exact grip (``solve_grip(method="exact")``): its total normal force
    (N), (upper, lower) contact lengths (m), drive force (N), the object's pose (x, y, angle),
    F_z = mu N (N), its ``contacts`` (per contact: finger, kind, feature, s_start, s_end in m,
    normal_force in N) and ``admissibility`` (the residuals it was accepted on); ``discrete``, the
    discrete grip beside it; ``reference``, what the metrics compare the simulation with: "exact",
    or "discrete" where the exact grip's equilibrium is unstable (a free object it finds balanced
    but that turns away when disturbed, ``admissibility['stable']`` False: the discrete grip and
    MuJoCo follow it to another state); ``pullout``: the pull-out curve compared (on the exact
    grip, or, where that could not be followed as far as the strip's yield strength, on the
    discrete grip at its coarsest resolution, ``pullout.method`` says which,
    ``pullout_exact_failure`` why; where that fails too, or its force strays from the exact path's
    by more than the F_x target where both were followed, the exact one, and
    ``pullout_discrete_failure`` says where the discrete one stopped and why, or by how much it
    strays); ``out_of_plane``: the exact grip
    pulled along z with the fingers' out-of-plane response (``analytic.holding_force_z``, first
    order: force_z, planar_force_z, z_slip (m), stiffness_z (N/m), max_twist (rad, per finger),
    slips in order (finger, s (m), normal_force (N), z (m), force_z (N)), torsion, poisson; or
    error: why it could not be solved)."""

    normal_force_total: float
    contact_lengths: tuple[float, float]
    drive_force: float
    object_pose: tuple[float, float, float]
    holding_force_z: float
    contacts: tuple[Mapping[str, Any], ...]
    admissibility: Mapping[str, Any]
    discrete: DiscreteSide
    reference: str
    pullout: PulloutCurve | None
    method: str = "exact"
    out_of_plane: Mapping[str, Any] = field(default_factory=dict)
    pullout_exact_failure: str = ""
    pullout_discrete_failure: str = ""

    def __post_init__(self):
        object.__setattr__(self, "admissibility", _frozen_map(self.admissibility))
        object.__setattr__(self, "out_of_plane", _frozen_map(self.out_of_plane))
        object.__setattr__(self, "contacts", tuple(_frozen_map(c) for c in self.contacts))

    def to_json(self) -> dict:
        return {
            "method": self.method,
            "reference": self.reference,
            "normal_force_total": self.normal_force_total,
            "contact_lengths": list(self.contact_lengths),
            "drive_force": self.drive_force,
            "object_pose": list(self.object_pose),
            "holding_force_z": self.holding_force_z,
            "contacts": [dict(c) for c in self.contacts],
            "admissibility": dict(self.admissibility),
            "discrete": self.discrete.to_json(),
            "pullout": None if self.pullout is None else self.pullout.to_dict(),
            "pullout_exact_failure": self.pullout_exact_failure,
            "pullout_discrete_failure": self.pullout_discrete_failure,
            "out_of_plane": dict(self.out_of_plane),
        }


@dataclass(frozen=True)
class SimulationSide(SolverSide):
    """The MuJoCo side: the finest run's pulls (``pull_z``; ``pull_x`` with its peak
    ``pullout_force_x``); the reported run (the first, ``reported_elements``) with both pulls: its
    F_z (``holding_force_z_reported``), its F_x (``pullout_force_x_reported``) and its diagnostics."""

    reported_elements: int
    holding_force_z_reported: float | None
    pullout_force_x: float | None
    pull_z: PullTest | None
    pull_x: PullTest | None
    diagnostics: Mapping[str, Any]
    pullout_force_x_reported: float | None = None
    refinement_failure: str = ""
    """Why the run's refinement (a finer simulation where the finest was not converged enough:
    ``validation.phases.refinement``) failed, the run then compared on the resolutions before it;
    "" where it did not fail or none was needed."""

    def __post_init__(self):
        object.__setattr__(self, "diagnostics", _frozen_map(self.diagnostics))

    def to_json(self) -> dict:
        return {
            **super().to_json(),
            "reported_elements": self.reported_elements,
            "holding_force_z_reported": self.holding_force_z_reported,
            "pullout_force_x": self.pullout_force_x,
            "pullout_force_x_reported": self.pullout_force_x_reported,
            "pull_z": None if self.pull_z is None else self.pull_z.to_dict(),
            "pull_x": None if self.pull_x is None else self.pull_x.to_dict(),
            "diagnostics": dict(self.diagnostics),
            "refinement_failure": self.refinement_failure,
        }


@dataclass(frozen=True)
class HolderForce:
    """What holds an object at its pose: the holder's (Fx, Fy, Mz) on the object (N, N m) by each
    solver, and the friction coefficient that would let the fingers' friction supply it."""

    analytic: tuple[float, float, float]
    simulation: tuple[float, float, float]
    mu_needed_analytic: float | None
    mu_needed_simulation: float | None

    def to_json(self) -> dict:
        return {
            "analytic": list(self.analytic),
            "simulation": list(self.simulation),
            "mu_needed_analytic": self.mu_needed_analytic,
            "mu_needed_simulation": self.mu_needed_simulation,
        }


def _rollover_json(r: RolloverCheck | None) -> dict | None:
    if r is None:
        return None
    return {
        "holds": bool(r.holds),
        "margin": r.margin,
        "friction_needed": r.friction_needed,
        "friction_available": r.friction_available,
        "moment_about_G": r.moment_about_G,
        "centroid": list(r.centroid),
    }


@dataclass(frozen=True)
class CaseResult:
    """One case of a study at one preload (m): every number of the comparison, or the ``error``
    that stopped it (then only case, preload and folder are set). ``object``: the ideal object
    (its fit's contact length and geometry); ``strength``: the bending stress checks by name;
    ``holder``: for an object held at its pose; ``rollover``: (analytic, simulation) non-rollover
    checks of a triangle (thesis eq. 33); ``files``: what was written into its ``folder``."""

    case: str
    preload: float
    folder: str = ""
    error: str | None = None
    shape: str = ""
    pose: str = ""
    friction: float = 0.0
    strip: str = ""
    object: Mapping[str, Any] = field(default_factory=dict)
    analytic: AnalyticSide | None = None
    simulation: SimulationSide | None = None
    drive_force_cross_check: Mapping[str, Any] = field(default_factory=dict)
    strength: Mapping[str, StrengthCheck] = field(default_factory=dict)
    metrics: Mapping[str, Metric] = field(default_factory=dict)
    holder: HolderForce | None = None
    rollover: tuple[RolloverCheck | None, RolloverCheck | None] | None = None
    files: tuple[str, ...] = ()
    wall_s: float = 0.0

    def __post_init__(self):
        for name in ("object", "drive_force_cross_check", "strength", "metrics"):
            object.__setattr__(self, name, _frozen_map(getattr(self, name)))
        object.__setattr__(self, "files", tuple(self.files))

    @property
    def passed(self) -> bool:
        """Every metric within its target (a failed case never passes)."""
        return self.error is None and all(m.passed for m in self.metrics.values())

    @property
    def notices(self) -> tuple[str, ...]:
        """What the physics of this run asks a reader to know, one line each (the report's and the
        terminal's notices, never Python warnings): a strip bent past its yield strength, a pull
        that stuck and slipped, never slid or still held the object (its force a lower bound), an
        analytic side that is not the exact grip, an analytic pull-out that stopped, a refinement
        that failed."""
        if self.error is not None:
            return ()
        out = [
            f"{name}: bent past the yield strength, {v.max_stress / 1e6:.0f} MPa at s = {1e3 * v.s_max:.1f} mm "
            f"against {v.yield_strength / 1e6:.0f} MPa (both models stay elastic)"
            for name, v in self.strength.items()
            if v.exceeded
        ]
        s, a = self.simulation, self.analytic
        if s is not None:
            for pull in (s.pull_z, s.pull_x):
                if pull is not None and pull.outcome.value in ("stick-slip", "not slid", "jammed", "still held"):
                    out.append(f"MuJoCo's {pull.direction} pull: {pull.outcome.value} ({pull.criterion})")
            if s.refinement_failure:
                out.append(
                    f"MuJoCo's refinement failed, compared on {list(s.elements)} elements: {s.refinement_failure}"
                )
        if a is not None:
            if a.reference != "exact":
                out.append("the analytic side is the discrete grip: the exact grip's equilibrium is unstable")
            if a.pullout_exact_failure:
                out.append(f"the exact pull-out could not be followed: {a.pullout_exact_failure}")
            if a.pullout_discrete_failure:
                out.append(
                    "the discrete pull-out tried in its place was not used (not followed either, or not "
                    f"trusted), so the exact one is compared: {a.pullout_discrete_failure}"
                )
            if a.pullout is not None and a.pullout.outcome.value not in ("path end", "released"):
                out.append(f"the analytic pull-out ({a.pullout.method} grip) ended: {a.pullout.outcome.value}")
        return tuple(out)

    def to_json(self) -> dict:
        if self.error is not None:
            return {
                "case": self.case,
                "preload": self.preload,
                "folder": self.folder,
                "error": self.error,
                "metrics": {},
                "pass": False,
                "files": list(self.files),
            }
        assert self.analytic is not None and self.simulation is not None
        out = {
            "case": self.case,
            "preload": self.preload,
            "folder": self.folder,
            "shape": self.shape,
            "pose": self.pose,
            "friction": self.friction,
            "strip": self.strip,
            "object": dict(self.object),
            "analytic": self.analytic.to_json(),
            "simulation": self.simulation.to_json(),
            "drive_force_cross_check": dict(self.drive_force_cross_check),
            "strength": {k: v.to_dict() for k, v in self.strength.items()},
            "metrics": {k: m.to_json() for k, m in self.metrics.items()},
            "files": list(self.files),
            "pass": self.passed,
            "notices": list(self.notices),
            "wall_s": self.wall_s,
        }
        if self.holder is not None:
            out["holder"] = self.holder.to_json()
        if self.rollover is not None:
            out["rollover"] = {
                "analytic": _rollover_json(self.rollover[0]),
                "simulation": _rollover_json(self.rollover[1]),
            }
        return out


@dataclass(frozen=True)
class StudyReport:
    """A study's report: its inputs (``study``), the package versions and machine, the simulation
    settings actually used, and a ``CaseResult`` per case and preload."""

    study: Mapping[str, Any]
    versions: Mapping[str, Any]
    settings: Mapping[str, Any]
    results: tuple[CaseResult, ...]
    schema: str = REPORT_SCHEMA

    def __post_init__(self):
        for name in ("study", "versions", "settings"):
            object.__setattr__(self, name, _frozen_map(getattr(self, name)))
        object.__setattr__(self, "results", tuple(self.results))

    @property
    def passed(self) -> bool:
        return all(r.passed for r in self.results)

    def to_json(self) -> dict:
        return {
            "schema": self.schema,
            "units": dict(REPORT_UNITS),
            "study": dict(self.study),
            "versions": dict(self.versions),
            "settings": dict(self.settings),
            "results": [r.to_json() for r in self.results],
            "pass": self.passed,
        }
