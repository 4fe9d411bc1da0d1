"""Validation studies as TOML: the cases, strips and targets, validated on load (every error names
its key and the problem before anything runs). Elements A-D and the Strip type are the catalogue's
(``leafgrip.analytic.catalogue``); a study names its own strips."""

from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

import numpy as np

from ..analytic.catalogue import ELEMENTS, Strip
from ..analytic.contact import Ellipse, Polygon
from ..analytic.errors import ParameterError, show
from ..analytic.finger import Reinforcement
from ..analytic.fit import axis_circle
from ..analytic.gripper import MODELS, GripperConfig, LowerFinger, bend_lines
from ..sim.settings import SimSettings

SHAPES = ("circle", "ellipse", "rectangle", "triangle")
"""Object shapes a study takes: the ideal object of each family (analytic.fit_ellipse,
fit_rectangle, fit_triangle)."""
POSES = ("free", "held")
"""How the object sits in the grip: "free" in the plane (its pose found by both solvers) or "held"
at its fitted pose (by a fixture, or by the friction that the in-plane grip leaves out; both
solvers then report the force the holder supplies)."""
RECTANGLE_GRIPS = ("transposed", "symmetric", "parallel")
STUDIES = Path(__file__).resolve().parent / "studies"
"""The studies shipped with leafgrip (package data), found by name."""
DEFAULT_STUDY = STUDIES / "default.toml"
MAX_NAME = 64
"""Longest case name: it names a folder of the report."""
MAX_RUNS = 100
"""Most runs (cases x preloads) one study may have: about two hours here at the default resolutions."""
ANALYTIC_SECONDS = (32.0, 0.04)
"""A run's analytic phase with the pulls (s): fixed (the exact grip, the exact pull-out and its
discrete fallback, the out-of-plane z pull) and per element of the discrete cross-check. Measured
on this project's 2-core machine (`leafgrip validate --jobs 1 --no-clips`, the default study, each
phase timed from its progress lines, tests beside it part of the time): 8 to 119 s a run (the
element-D rectangle's discrete pull-out 95 s), 43 s on average with the out-of-plane solve."""
PULLED_SIMULATION_SECONDS = (6.3, 0.367)
"""A MuJoCo grip with both pulls (s): fixed and per element per finger, measured as ANALYTIC_SECONDS
(9 to 33 s at 40 elements, 21 on average; 47 to 123 s at 160, 65 on average)."""
GRIP_SIMULATION_SECONDS = (0.7, 0.096)
"""A MuJoCo grip without pulls (s): fixed and per element per finger (6 to 15 s at 80 elements,
8.4 on average)."""
CABLE_SIMULATION_SECONDS = (90.0, 18.0, 2.5)
"""A MuJoCo grip on cable fingers (s): with both pulls and without, at 40 elements, and the power of
elements / 40 it grows with (the chain's dense mass matrix; measured on the default circle: 18 s
at 40, 107 s at 80 without pulls, 90 s at 40 with them)."""
QUICK_ANALYTIC_SECONDS = (3.3, 0.03)
"""A run's analytic phase without pulls (s): the exact grip and the discrete cross-check, fitted
with GRIP_SIMULATION_SECONDS to the quick look of the default study, 8 runs in 71 s one after
another (`leafgrip validate --quick --jobs 1`, the start included, alone; 38 s with --jobs 2)."""
QUICK_ELEMENTS = 40
"""Elements per finger of ``Study.quick`` (simulation and the discrete cross-check)."""


@dataclass(frozen=True)
class Targets:
    """Agreement targets: shape in L, the rest relative."""

    shape_L: float = 0.005
    contact_length_rel: float = 0.05
    normal_force_rel: float = 0.05
    holding_force_rel: float = 0.05
    pullout_force_rel: float = 0.10


@dataclass(frozen=True)
class Case:
    """One validation case: a gripper, its ideal object and the preloads (m; the study's TOML gives
    them as fractions of L, ``preloads_L``)."""

    name: str
    config: GripperConfig
    shape: str
    preloads: tuple[float, ...]
    strip: Strip
    friction: float = 0.5
    object_density: float = 1200.0
    pose: str = "free"
    rectangle_grip: str = "symmetric"
    clip: bool | None = None
    """Whether this case's runs render a clip; None: the study's ``clips``."""
    circle_at: float | None = None
    """shape "circle" only: instead of the ideal circle, the circle centred on the gripper axis at
    x = circle_at (m; the TOML's ``circle_at_L`` times L) that touches the nearer finger surface of the load condition
    (``analytic.axis_circle``: near the drive end it is small enough to leave through the base
    opening); None: the ideal circle."""
    simulation: SimSettings | None = None
    """The SimSettings of this case's runs (the study's with the case's [cases.simulation] table
    applied); None: the study's."""
    given: Ellipse | Polygon | None = None
    """Instead of the ideal object, this object as it is placed (m; the TOML's [cases.object]: a
    design's object 2, ``leafgrip design``); None: the ideal object of ``shape``."""


def run_folder(case_name: str, preload: float) -> str:
    """The report folder of one run: the case's name, then the preload in mm (3 decimals)."""
    return f"{case_name}/preload{1e3 * preload:+.3f}mm"


@dataclass(frozen=True)
class SimulationRun:
    """One simulation of a run: the MuJoCo grip at ``elements`` per finger, with both pulls or
    none (``pulls``), recording the clip (``clip``) or not."""

    elements: int
    pulls: bool
    clip: bool


@dataclass(frozen=True)
class Study:
    """A validation study: its cases, the resolutions of both sides (elements per finger), whether
    clips are rendered, the targets, and ``simulation``: the SimSettings every run starts from (its
    ``elements`` replaced by each resolution)."""

    cases: tuple[Case, ...]
    elements: int = 40
    convergence_elements: tuple[int, ...] = (80, 160)
    analytic_elements: tuple[int, ...] = (80, 160)
    pullout_steps: int = 20
    clips: bool = True
    refine_error: float = 0.02
    """A run simulates once more at twice its finest resolution (up to ``max_elements``) while its
    finest simulation's N_total is estimated further than this (relative) from its converged value
    (``validation.phases.refinement``: Richardson over the run's own resolutions)."""
    max_elements: int = 320
    """The finest resolution a run's refinement may reach (elements per finger; a study file's
    default: twice its finest, one refinement); the finest of ``elements`` and
    ``convergence_elements``: no refinement."""
    targets: Targets = field(default_factory=Targets)
    source: str = ""
    simulation: SimSettings = field(default_factory=SimSettings)
    quick_look: bool = False
    """Made by ``quick``: coarse, not converged (the report says so)."""
    pulls: bool = True
    """Whether each run pulls the object (F_z and F_x, both sides: most of a run's time); False
    (``quick``): the grip only, its shape, contact lengths and N_total."""

    def clips_of(self, case: Case) -> bool:
        """Whether ``case``'s runs render a clip: its own ``clip``, else the study's ``clips``."""
        return self.clips if case.clip is None else case.clip

    def only(self, names) -> "Study":
        """The same study with only the cases named (in the study's order); ParameterError naming
        ``case`` for a name the study does not have."""
        names = list(names)
        have = [c.name for c in self.cases]
        for name in names:
            if name not in have:
                raise ParameterError("case", name, f"one of the study's cases {have}")
        return replace(self, cases=tuple(c for c in self.cases if c.name in names))

    def without_clips(self) -> "Study":
        """The same study rendering no clips (``--no-clips``: a clip takes a minute or more)."""
        return replace(self, clips=False, cases=tuple(replace(c, clip=False) for c in self.cases))

    def with_fingers(self, fingers: str) -> "Study":
        """The same study on the finger model ``fingers`` (``SimSettings.fingers``: the study's and
        every case's own settings). A cable study is not refined past its finest resolution: a
        cable's bodies couple through its joints into a dense mass matrix, so 160 segments take
        minutes a grip and 320 would take hours (docs/cable.md)."""
        cases = tuple(
            c if c.simulation is None else replace(c, simulation=replace(c.simulation, fingers=fingers))
            for c in self.cases
        )
        finest = max((self.elements, *self.convergence_elements))
        return replace(
            self,
            simulation=replace(self.simulation, fingers=fingers),
            cases=cases,
            max_elements=min(self.max_elements, finest) if fingers == "cable" else self.max_elements,
        )

    def quick(self) -> "Study":
        """A first look (``--quick``): the grip only (no pulls: the z and x pulls and the analytic
        pull-out are three quarters of a run), QUICK_ELEMENTS simulated and solved once (no
        convergence runs, the discrete cross-check at the same resolution), no clips, each case at
        its first preload. Its numbers are not converged: a miss may be the resolution's, a pass
        is no proof."""
        return replace(
            self.without_clips(),
            elements=QUICK_ELEMENTS,
            convergence_elements=(),
            analytic_elements=(QUICK_ELEMENTS,),
            max_elements=QUICK_ELEMENTS,
            cases=tuple(replace(c, clip=False, preloads=c.preloads[:1]) for c in self.cases),
            quick_look=True,
            pulls=False,
        )

    def simulation_of(self, case: Case) -> SimSettings:
        """The SimSettings ``case``'s runs start from: its own, else the study's."""
        return self.simulation if case.simulation is None else case.simulation

    @property
    def runs(self) -> int:
        """Cases x preloads."""
        return sum(len(c.preloads) for c in self.cases)

    def estimated_seconds(self) -> float:
        """A rough wall time of the whole study on this project's 2-core machine (the sum of
        ``run_estimate`` over its runs)."""
        return sum(self.run_estimate(c) * len(c.preloads) for c in self.cases)

    def simulation_runs(self, case: Case, files: bool = False) -> tuple[SimulationRun, ...]:
        """A run's simulations in the order of its convergence study: the reported resolution
        (``elements``, with the study's pulls, and the clip where ``case`` has one and ``files``
        are made), then ``convergence_elements``, the finest with both pulls."""
        return simulation_plan(self.elements, self.convergence_elements, self.pulls, files and self.clips_of(case))

    def phase_estimates(self, case: Case) -> tuple[float, ...]:
        """Rough wall times (s) of a run's phases: its analytic phase, then each of its
        ``simulation_runs`` (``phase_seconds``; the same for every case)."""
        return phase_seconds(
            self.analytic_elements, self.simulation_runs(case), self.pulls, self.simulation_of(case).fingers
        )

    def run_estimate(self, case: Case) -> float:
        """A rough wall time (s) of one run of ``case``, its phases one after another (the default
        study's runs took from 0.4 to 1.6 times the mean, with no simple rule by case)."""
        return sum(self.phase_estimates(case))


def simulation_plan(elements: int, convergence_elements, pulls: bool, clip: bool) -> tuple[SimulationRun, ...]:
    """A run's simulations (``Study.simulation_runs``): ``elements`` with ``pulls`` and ``clip``,
    then each of ``convergence_elements`` without pulls, the finest with both."""
    last = len(convergence_elements) - 1
    return (
        SimulationRun(elements, pulls, clip),
        *(SimulationRun(n, i == last, False) for i, n in enumerate(convergence_elements)),
    )


def phase_seconds(analytic_elements, simulations, pulls: bool = True, fingers: str = "flex") -> tuple[float, ...]:
    """Rough wall times (s) of a run's phases on this project's 2-core machine, one after another:
    the analytic phase (ANALYTIC_SECONDS with the pulls, QUICK_ANALYTIC_SECONDS without, each
    fixed part plus seconds per element of the discrete cross-check) and each ``SimulationRun`` of
    ``simulations`` (PULLED_SIMULATION_SECONDS with both pulls, GRIP_SIMULATION_SECONDS without:
    fixed plus seconds per element; on cable fingers CABLE_SIMULATION_SECONDS)."""
    fixed, per_element = ANALYTIC_SECONDS if pulls else QUICK_ANALYTIC_SECONDS
    out = [fixed + per_element * sum(analytic_elements)]
    for sim in simulations:
        if fingers == "cable":
            pulled, grip, power = CABLE_SIMULATION_SECONDS
            out.append((pulled if sim.pulls else grip) * (sim.elements / 40.0) ** power)
            continue
        fixed, per_element = PULLED_SIMULATION_SECONDS if sim.pulls else GRIP_SIMULATION_SECONDS
        out.append(fixed + per_element * sim.elements)
    return tuple(out)


def run_seconds(elements: int, convergence_elements, analytic_elements, pulls: bool = True) -> float:
    """Rough wall time (s) of one run, its phases (``phase_seconds``) one after another."""
    return sum(phase_seconds(analytic_elements, simulation_plan(elements, convergence_elements, pulls, False), pulls))


def makespan(durations, workers: int) -> float:
    """The wall time of tasks of ``durations`` (s) on ``workers``, handed out longest first to the
    worker free first (as ``analytic.sweep`` does)."""
    free = [0.0] * max(1, workers)
    for d in sorted(durations, reverse=True):
        free[free.index(min(free))] += d
    return max(free)


def duration_text(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 2 * 3600:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


_STUDY_KEYS = {
    "elements",
    "convergence_elements",
    "analytic_elements",
    "pullout_steps",
    "clips",
    "refine_error",
    "max_elements",
}
_SIM_KEYS = {f.name for f in fields(SimSettings)} - {"elements"}
_STRIP_KEYS = {"width", "thickness", "length", "youngs_modulus", "density", "yield_strength"}
_CASE_KEYS = {
    "name",
    "model",
    "y0_L",
    "phi0_deg",
    "stroke_L",
    "element",
    "reinforcements",
    "arrangement",
    "shape",
    "preloads_L",
    "strip",
    "friction",
    "object_density",
    "pose",
    "clip",
    "rectangle_grip",
    "lower",
    "circle_at_L",
    "simulation",
    "object",
}
_LOWER_KEYS = {"model", "y0_L", "phi0_deg", "element", "reinforcements", "branch", "base_side"}
_REQUIRED_CASE = {"name", "model", "y0_L", "stroke_L", "shape", "preloads_L", "strip"}
RENAMED_KEYS = {
    "y0": "y0_L",
    "stroke": "stroke_L",
    "preloads": "preloads_L",
    "circle_at": "circle_at_L",
    "phi0": "phi0_deg",
}
"""Case keys renamed in leafgrip 0.3, their unit now in the name (``_L``: a fraction of the finger
length L; ``_deg``: degrees): the same numbers as before. The old key is refused with the new one."""


def _table(value, where: str, what: str) -> dict:
    """``value`` if it is a TOML table, else a ParameterError naming ``where``."""
    if not isinstance(value, dict):
        raise ParameterError(where, value, f"a table ({what})")
    return value


def _string(value, where: str, choices=None) -> str:
    if not isinstance(value, str):
        raise ParameterError(where, value, "a string" + (f", one of {choices}" if choices else ""))
    if choices is not None and value not in choices:
        raise ParameterError(where, value, f"one of {choices}")
    return value


def _integers(value, where: str, lo: int, hi: int) -> tuple[int, ...]:
    if not isinstance(value, list):
        raise ParameterError(where, value, f"a list of integers in [{lo}, {hi}], e.g. [80, 160]")
    return tuple(_check(n, f"{where}[{i}]", lo, hi, integer=True) for i, n in enumerate(value))


def _unknown(table: dict, allowed: set, where: str) -> None:
    for key in table:
        if key in RENAMED_KEYS and RENAMED_KEYS[key] in allowed:
            new = RENAMED_KEYS[key]
            unit = "a fraction of the finger length L" if new.endswith("_L") else "degrees"
            raise ParameterError(
                f"{where}.{key}" if where else key,
                table[key],
                f"given as {new} ({unit}, the same number: {new} = {show(table[key])})",
                "renamed in leafgrip 0.3",
            )
        if key not in allowed:
            near = difflib.get_close_matches(str(key), sorted(allowed), n=1)
            raise ParameterError(
                f"{where}.{key}" if where else key,
                table[key],
                f"one of the known keys {sorted(allowed)}",
                "unknown key" + (f"; did you mean {near[0]!r}?" if near else ""),
            )


def _number(table, key, where, lo=None, hi=None, integer=False, lo_open=False):
    return _check(table[key], f"{where}.{key}", lo, hi, integer, lo_open)


def _check(value, name, lo=None, hi=None, integer=False, lo_open=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (integer and not isinstance(value, int)):
        raise ParameterError(name, value, "an integer" if integer else "a number")
    if not math.isfinite(value):
        raise ParameterError(name, value, "finite")
    if lo is not None and (value <= lo if lo_open else value < lo):
        raise ParameterError(name, value, f"{'>' if lo_open else '>='} {lo:g}")
    if hi is not None and value > hi:
        raise ParameterError(name, value, f"<= {hi:g}")
    return value


def parse_study(data: dict, source: str = "") -> Study:
    """A Study from a parsed TOML document; ParameterError naming the key on any problem, found
    before anything runs: unknown keys, values of the wrong type or shape, bounds, infeasible
    geometry, case names that would not make distinct folders, too many runs."""
    _unknown(data, {"study", "targets", "strips", "cases", "simulation"}, "")
    st = _table(data.get("study", {}), "study", "[study] with elements, convergence_elements, ...")
    _unknown(st, _STUDY_KEYS, "study")
    elements = _number(st, "elements", "study", 4, 400, integer=True) if "elements" in st else 40
    conv = (
        _integers(st["convergence_elements"], "study.convergence_elements", 4, 400)
        if "convergence_elements" in st
        else (80, 160)
    )
    ana = (
        _integers(st["analytic_elements"], "study.analytic_elements", 8, 2000)
        if "analytic_elements" in st
        else (80, 160)
    )
    if not ana:
        raise ParameterError("study.analytic_elements", list(ana), "at least one resolution")
    steps = _number(st, "pullout_steps", "study", 1, 1000, integer=True) if "pullout_steps" in st else 20
    clips = st.get("clips", True)
    if not isinstance(clips, bool):
        raise ParameterError("study.clips", clips, "true or false")
    refine_error = _number(st, "refine_error", "study", 0, 1, lo_open=True) if "refine_error" in st else 0.02
    finest = max((elements, *conv))
    max_elements = (
        _number(st, "max_elements", "study", finest, 800, integer=True) if "max_elements" in st else 2 * finest
    )
    tg = _table(data.get("targets", {}), "targets", "[targets] with shape_L, normal_force_rel, ...")
    _unknown(tg, set(Targets.__dataclass_fields__), "targets")
    targets = Targets(**{k: _number(tg, k, "targets", 0, None, lo_open=True) for k in tg})
    simulation = _simulation(data.get("simulation", {}))
    strips = {}
    for name, table in _table(data.get("strips", {}), "strips", "[strips.NAME] tables").items():
        where = f"strips.{name}"
        _table(table, where, "of strip properties")
        _unknown(table, _STRIP_KEYS, where)
        missing = _STRIP_KEYS - set(table)
        if missing:
            raise ParameterError(f"{where}.{sorted(missing)[0]}", None, "given", "missing value")
        values = {k: _number(table, k, where, 0, None, lo_open=True) for k in _STRIP_KEYS}
        if values["thickness"] >= values["width"]:
            raise ParameterError(f"{where}.thickness", values["thickness"], f"< width {values['width']:g}")
        strips[name] = Strip(name, **values)
    cases_data = data.get("cases", [])
    if not isinstance(cases_data, list) or not all(isinstance(c, dict) for c in cases_data):
        raise ParameterError("cases", cases_data, "a list of [[cases]] tables")
    if not cases_data:
        raise ParameterError("cases", cases_data, "at least one [[cases]] table")
    cases, names = [], {}
    for i, c in enumerate(cases_data):
        where = f"cases[{i}]"
        _unknown(c, _CASE_KEYS, where)
        missing = _REQUIRED_CASE - set(c)
        if missing:
            raise ParameterError(f"{where}.{sorted(missing)[0]}", None, "given", "missing value")
        name = _case_name(c["name"], f"{where}.name")
        if name.lower() in names:
            raise ParameterError(
                f"{where}.name",
                name,
                f"unique among the cases (cases[{names[name.lower()]}] has it; "
                "names that differ only in case would share a folder)",
            )
        names[name.lower()] = i
        model = _string(c["model"], f"{where}.model", MODELS)
        strip = strips.get(_string(c["strip"], f"{where}.strip"))
        if strip is None:
            raise ParameterError(f"{where}.strip", c["strip"], f"one of the [strips] {sorted(strips)}")
        shape = _string(c["shape"], f"{where}.shape", SHAPES)
        segs = _segments(c, where)
        y0 = _number(c, "y0_L", where, 0.0, 0.5)
        stroke = _number(c, "stroke_L", where, 0.0, 0.6, lo_open=True)
        preloads = c["preloads_L"]
        if not isinstance(preloads, list) or not preloads:
            raise ParameterError(f"{where}.preloads_L", preloads, "a non-empty list of fractions of L")
        folders = {}
        for j, p in enumerate(preloads):
            _check(p, f"{where}.preloads_L[{j}]", -0.1, 0.1)
            folder = run_folder(name, p * strip.length)
            if folder in folders:
                raise ParameterError(
                    f"{where}.preloads_L[{j}]",
                    p,
                    f"at least 0.001 mm (in L: "
                    f"{1e-6 / strip.length:.3g}) from preloads_L[{folders[folder]}] = "
                    f"{preloads[folders[folder]]!r}",
                    f"both would be reported in {folder}",
                )
            folders[folder] = j
        phi0 = None
        if model == "clamped-clamped":
            phi0 = math.radians(_number(c, "phi0_deg", where, -60.0, 60.0) if "phi0_deg" in c else 0.0)
        elif "phi0_deg" in c:
            raise ParameterError(f"{where}.phi0_deg", c["phi0_deg"], "absent for the clamped-pinned model")
        friction = _number(c, "friction", where, 0.0, 2.0) if "friction" in c else 0.5
        density = _number(c, "object_density", where, 0.0, None, lo_open=True) if "object_density" in c else 1200.0
        pose = _string(c.get("pose", "free"), f"{where}.pose", POSES)
        rect_grip = _string(c.get("rectangle_grip", "symmetric"), f"{where}.rectangle_grip", RECTANGLE_GRIPS)
        clip = c.get("clip")
        if clip is not None and not isinstance(clip, bool):
            raise ParameterError(f"{where}.clip", clip, "true or false (absent: the study's clips)")
        circle_at = None
        if "circle_at_L" in c:
            if shape != "circle":
                raise ParameterError(f"{where}.circle_at_L", c["circle_at_L"], 'absent unless shape = "circle"')
            circle_at = _number(c, "circle_at_L", where, 0.0, 1.0, lo_open=True) * strip.length
        case_sim = _simulation(c["simulation"], simulation, f"{where}.simulation") if "simulation" in c else None
        given = _given_object(c["object"], shape, f"{where}.object") if "object" in c else None
        if given is not None and circle_at is not None:
            raise ParameterError(f"{where}.circle_at_L", c["circle_at_L"], "absent when [cases.object] is given")
        if "rectangle_grip" in c and shape != "rectangle":
            raise ParameterError(f"{where}.rectangle_grip", rect_grip, 'absent unless shape = "rectangle"')
        L = strip.length
        arrangement = _string(
            c.get("arrangement", "symmetric"), f"{where}.arrangement", ("symmetric", "transposed", "custom")
        )
        if ("lower" in c) != (arrangement == "custom"):
            raise ParameterError(
                f"{where}.lower", c.get("lower"), 'a [cases.lower] table exactly when arrangement = "custom"'
            )
        # The geometry first on the strip scaled to L = 1, so that an infeasible one is reported in the
        # key's own unit (a fraction of L), then on the strip itself.
        for on in (replace(strip, length=1.0), strip):
            lower = None if "lower" not in c else _lower_finger(c["lower"], f"{where}.lower", on)
            try:
                config = GripperConfig(
                    model=model,
                    y0=y0 * on.length,
                    stroke=stroke * on.length,
                    finger=on.finger(segs),
                    phi0=phi0,
                    arrangement=arrangement,
                    lower=lower,
                )
                for j, p in enumerate(preloads):
                    try:
                        config.with_stroke(config.stroke + p * on.length)
                    except ParameterError as err:
                        raise ParameterError(
                            f"preloads_L[{j}]",
                            p,
                            f"such that the grip stroke d + delta_d = {err.value:g} is {err.bound}",
                        ) from None
            except ParameterError as err:
                raise ParameterError(
                    f"{where}.{_case_key(err.parameter)}",
                    err.value,
                    err.bound + (" (lengths in L)" if on.length == 1.0 else " (lengths in m)"),
                    "infeasible geometry",
                ) from None
        if circle_at is not None:
            try:
                axis_circle(*bend_lines(config), circle_at)
            except ParameterError as err:
                detail = f"centre x = {circle_at:.4g} m"
                raise ParameterError(f"{where}.circle_at_L", c["circle_at_L"], err.bound, detail) from None
        cases.append(
            Case(
                name,
                config,
                shape,
                tuple(p * L for p in preloads),
                strip,
                friction,
                density,
                pose,
                rect_grip,
                clip,
                circle_at,
                case_sim,
                given,
            )
        )
    study = Study(
        cases=tuple(cases),
        elements=elements,
        convergence_elements=conv,
        analytic_elements=ana,
        pullout_steps=steps,
        clips=clips,
        refine_error=refine_error,
        max_elements=max_elements,
        targets=targets,
        source=source,
        simulation=simulation,
    )
    if study.runs > MAX_RUNS:
        raise ParameterError(
            "cases",
            f"{study.runs} runs (cases x preloads)",
            f"at most {MAX_RUNS} runs in one study",
            f"this one would take about {duration_text(study.estimated_seconds())} on 2 cores; "
            "split it into several studies",
        )
    return study


def _pair(value, where: str) -> tuple[float, float]:
    if (
        not isinstance(value, list)
        or len(value) != 2
        or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)
    ):
        raise ParameterError(where, value, "[x, y] in m")
    return float(value[0]), float(value[1])


def _given_object(value, shape: str, where: str) -> Ellipse | Polygon:
    """A case's [cases.object]: center_m, semi_axes_m and angle_deg for a circle or an ellipse,
    vertices_m (m, counter-clockwise or clockwise) for a rectangle or a triangle."""
    o = _table(value, where, "the object as placed")
    if shape in ("circle", "ellipse"):
        _unknown(o, {"center_m", "semi_axes_m", "angle_deg"}, where)
        for key in ("center_m", "semi_axes_m"):
            if key not in o:
                raise ParameterError(f"{where}.{key}", None, "given", "missing value")
        a, b = _pair(o["semi_axes_m"], f"{where}.semi_axes_m")
        if not (a > 0 and b > 0) or (shape == "circle" and abs(a - b) > 1e-12 * max(a, b)):
            raise ParameterError(
                f"{where}.semi_axes_m",
                o["semi_axes_m"],
                "two equal values > 0 for a circle" if shape == "circle" else "[a, b] > 0",
            )
        angle = math.radians(_number(o, "angle_deg", where, -360.0, 360.0)) if "angle_deg" in o else 0.0
        return Ellipse(_pair(o["center_m"], f"{where}.center_m"), (a, b), angle)
    _unknown(o, {"vertices_m"}, where)
    v = o.get("vertices_m")
    want = 4 if shape == "rectangle" else 3
    if not isinstance(v, list) or len(v) != want:
        raise ParameterError(f"{where}.vertices_m", v, f"{want} vertices [x, y] in m for a {shape}")
    return Polygon(np.array([_pair(p, f"{where}.vertices_m[{i}]") for i, p in enumerate(v)]))


def _case_name(name, where: str) -> str:
    """A case name that is a safe, portable folder name: letters, digits, '-', '_', '.', not
    starting with '.', at most MAX_NAME characters."""
    if not isinstance(name, str) or not name or not all(ch.isascii() and (ch.isalnum() or ch in "-_.") for ch in name):
        raise ParameterError(where, name, "a non-empty name of ASCII letters, digits, '-', '_', '.'")
    if name.startswith("."):
        raise ParameterError(where, name, "a name that does not start with '.' (it names a report folder)")
    if len(name) > MAX_NAME:
        raise ParameterError(where, f"{name[:20]}... ({len(name)} characters)", f"at most {MAX_NAME} characters")
    return name


def _simulation(table, base: SimSettings = SimSettings(), where: str = "simulation") -> SimSettings:
    """A [simulation] table (the study's, or a case's over the study's): SimSettings fields (not
    elements: the study's resolutions set it) replacing those of ``base``."""
    _table(table, where, "of SimSettings fields, e.g. settle_time_limit = 20.0")
    _unknown(table, _SIM_KEYS, where)
    values = {k: (tuple(v) if isinstance(v, list) else v) for k, v in table.items()}
    try:
        return replace(base, **values)
    except ParameterError as err:
        raise ParameterError(f"{where}.{err.parameter}", err.value, err.bound) from None
    except TypeError as err:
        raise ParameterError(where, table, "SimSettings fields with values of their types", str(err)) from None


def _segments(c: dict, where: str) -> tuple[Reinforcement, ...]:
    """The reinforced segments of a case or lower-finger table: ``element`` (A-D) or ``reinforcements``."""
    if "element" in c and "reinforcements" in c:
        raise ParameterError(f"{where}.reinforcements", c["reinforcements"], "absent when element is given")
    if "reinforcements" in c:
        try:
            return tuple(Reinforcement(*r) for r in c["reinforcements"])
        except (TypeError, ParameterError) as err:
            raise ParameterError(
                f"{where}.reinforcements", c["reinforcements"], "a list of [start, end, factor]", str(err)
            ) from None
    element = _string(c.get("element", "A"), f"{where}.element", tuple(sorted(ELEMENTS)))
    return tuple(Reinforcement(*r) for r in ELEMENTS[element])


def _lower_finger(table, where: str, strip: Strip) -> LowerFinger:
    """The lower finger of a custom arrangement, on the case's strip (y0_L in L, phi0_deg in degrees)."""
    _table(table, where, "of the lower finger's model, y0_L, phi0_deg, element")
    _unknown(table, _LOWER_KEYS, where)
    for key in ("model", "y0_L"):
        if key not in table:
            raise ParameterError(f"{where}.{key}", None, "given", "missing value")
    model = _string(table["model"], f"{where}.model", MODELS)
    y0 = _number(table, "y0_L", where, 0.0, 0.5)
    phi0 = None
    if model == "clamped-clamped":
        phi0 = math.radians(_number(table, "phi0_deg", where, -60.0, 60.0) if "phi0_deg" in table else 0.0)
    elif "phi0_deg" in table:
        raise ParameterError(f"{where}.phi0_deg", table["phi0_deg"], "absent for the clamped-pinned model")
    try:
        return LowerFinger(
            strip.finger(_segments(table, where)),
            model,
            y0 * strip.length,
            phi0,
            table.get("branch", 1),
            table.get("base_side", "left"),
        )
    except ParameterError as err:
        raise ParameterError(
            f"{where}.{_case_key(err.parameter.removeprefix('lower.'))}", err.value, err.bound
        ) from None


def _case_key(parameter: str) -> str:
    """The case key of a GripperConfig parameter (its TOML spelling)."""
    return {"stroke": "stroke_L", "y0": "y0_L", "phi0": "phi0_deg"}.get(parameter, parameter)


def load_study(path: str | Path | None = None) -> Study:
    """Read and validate a study file (None: the embedded default; a bare name such as
    "model2-y0-circle" that is not a file: the shipped study of that name)."""
    path = DEFAULT_STUDY if path is None else Path(path)
    if not path.exists() and path.parent == Path(".") and not path.suffix:
        path = STUDIES / f"{path.name}.toml"
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        shipped = ", ".join(sorted(p.stem for p in STUDIES.glob("*.toml")))
        raise ParameterError("config", str(path), f"an existing TOML file or a shipped study ({shipped})") from None
    except IsADirectoryError:
        raise ParameterError("config", str(path), "a TOML file, not a folder") from None
    except UnicodeDecodeError as err:
        raise ParameterError(
            "config", str(path), "a UTF-8 text file (TOML)", f"byte {err.start}: {err.reason}"
        ) from None
    except tomllib.TOMLDecodeError as err:
        raise ParameterError("config", str(path), "valid TOML", str(err)) from None
    return parse_study(data, str(path))
