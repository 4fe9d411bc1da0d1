"""What a design search is asked: the object to grip (object 2), what the grip must reach, the strip,
the design space and the search's settings; validated at construction, readable from a ``[design]``
TOML file (``load_design``). Lengths in m, forces in N, stresses in Pa; keys ending in ``_L`` are
fractions of the finger length L, ``_deg`` degrees.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..analytic.catalogue import STRIPS
from ..analytic.contact import Ellipse, Polygon
from ..analytic.errors import ParameterError

SHAPES = ("circle", "ellipse", "rectangle", "triangle")
ARRANGEMENTS = ("symmetric", "transposed")
MAX_SEGMENTS = 3


@dataclass(frozen=True)
class TargetObject:
    """Object 2, the object the gripper must hold. shape: "circle" (``dimensions`` = (diameter,)),
    "ellipse" ((width, height): its axes along x and y as placed), "rectangle" ((width, height)) or
    "triangle" (``vertices``: three (x, y) about any origin, in m). Lengths in m."""

    shape: str
    dimensions: tuple[float, ...] = ()
    vertices: tuple[tuple[float, float], ...] = ()

    def __post_init__(self):
        if self.shape not in SHAPES:
            raise ParameterError("object.shape", self.shape, f"one of {SHAPES}")
        want = {"circle": 1, "ellipse": 2, "rectangle": 2, "triangle": 0}[self.shape]
        dims = tuple(float(d) for d in self.dimensions)
        if len(dims) != want or not all(math.isfinite(d) and d > 0 for d in dims):
            names = {"circle": "(diameter,)", "ellipse": "(width, height)", "rectangle": "(width, height)"}
            if self.shape != "triangle":
                raise ParameterError("object.dimensions", self.dimensions, f"{names[self.shape]} > 0 in m")
            raise ParameterError("object.dimensions", self.dimensions, "absent for a triangle (give vertices)")
        object.__setattr__(self, "dimensions", dims)
        if self.shape == "triangle":
            try:
                v = np.asarray(self.vertices, dtype=float)
            except (TypeError, ValueError):
                v = np.zeros(0)
            if v.shape != (3, 2) or not np.all(np.isfinite(v)):
                raise ParameterError("object.vertices", self.vertices, "three (x, y) vertices in m")
            a, b = v[1] - v[0], v[2] - v[0]
            area = 0.5 * abs(a[0] * b[1] - a[1] * b[0])
            if not area > 1e-6 * np.max(np.ptp(v, axis=0)) ** 2:
                raise ParameterError("object.vertices", self.vertices, "a triangle of non-zero area")
            object.__setattr__(self, "vertices", tuple(tuple(float(c) for c in p) for p in v))
        elif self.vertices:
            raise ParameterError("object.vertices", self.vertices, f"absent for a {self.shape}")

    @property
    def size(self) -> float:
        """Its largest extent (m)."""
        if self.shape == "triangle":
            v = np.asarray(self.vertices)
            return float(max(np.hypot(*(v[i] - v[j])) for i in range(3) for j in range(i)))
        return float(max(self.dimensions) if self.shape != "rectangle" else math.hypot(*self.dimensions))

    def placed(self, center, angle: float = 0.0) -> Ellipse | Polygon:
        """The object with its centre (centroid) at ``center`` (m), turned by ``angle`` (rad)."""
        cx, cy = float(center[0]), float(center[1])
        if self.shape in ("circle", "ellipse"):
            a, b = (0.5 * self.dimensions[0],) * 2 if self.shape == "circle" else (0.5 * d for d in self.dimensions)
            return Ellipse((cx, cy), (a, b), angle)
        if self.shape == "rectangle":
            w, h = 0.5 * self.dimensions[0], 0.5 * self.dimensions[1]
            local = np.array([[-w, -h], [w, -h], [w, h], [-w, h]])
        else:
            v = np.asarray(self.vertices, dtype=float)
            local = v - v.mean(axis=0)
        c, s = math.cos(angle), math.sin(angle)
        return Polygon(local @ np.array([[c, s], [-s, c]]) + np.array([cx, cy]))

    def to_dict(self) -> dict:
        out: dict = {"shape": self.shape}
        if self.shape == "triangle":
            out["vertices"] = [list(p) for p in self.vertices]
        elif self.shape == "circle":
            out["diameter"] = self.dimensions[0]
        else:
            out["width"], out["height"] = self.dimensions
        return out


@dataclass(frozen=True)
class Bounds:
    """A design variable's range [lo, hi] (lo == hi: fixed), in the unit its name says."""

    name: str
    lo: float
    hi: float

    def __post_init__(self):
        for v in (self.lo, self.hi):
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise ParameterError(self.name, (self.lo, self.hi), "finite numbers")
        if self.lo > self.hi:
            raise ParameterError(self.name, [self.lo, self.hi], "[lo, hi] with lo <= hi (contradictory bounds)")

    @property
    def fixed(self) -> bool:
        return self.lo == self.hi

    def check_within(self, lo: float, hi: float, unit: str = "") -> None:
        if self.lo < lo or self.hi > hi:
            raise ParameterError(self.name, [self.lo, self.hi], f"within [{lo:g}, {hi:g}]{unit}")


@dataclass(frozen=True)
class StripSpec:
    """The strip the fingers are cut from: its material (E in Pa, density in kg/m^3, yield strength
    in Pa) and its thickness, width and length (m; each fixed or a range)."""

    youngs_modulus: float
    density: float
    yield_strength: float
    thickness: Bounds
    width: Bounds
    length: Bounds
    material: str = "custom"

    def __post_init__(self):
        for name in ("youngs_modulus", "density", "yield_strength"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ParameterError(f"strip.{name}", v, "> 0")
        self.thickness.check_within(1e-5, 0.01, " m")
        self.width.check_within(1e-4, 0.2, " m")
        self.length.check_within(0.005, 2.0, " m")
        if not self.thickness.lo > 0:
            raise ParameterError("strip.thickness", self.thickness.lo, "> 0")


@dataclass(frozen=True)
class Requirements:
    """What the grip must reach: Coulomb friction ``friction`` (docs/model.md's F_z = mu N_total), the
    least holding force ``holding_force_z`` (N; None: any), the safety factor on the strip's yield
    strength (the peak bending stress of the gripped fingers at most yield / factor), how far a
    free object may turn from its placed pose (``max_turn_deg``: one that turns away is not held
    as designed) and the contact tolerance ``delta_c_L`` (docs/model.md's contact length; a fraction
    of L)."""

    friction: float = 0.5
    holding_force_z: float | None = None
    safety_factor: float = 1.0
    max_turn_deg: float = 3.0
    delta_c_L: float = 1e-3

    def __post_init__(self):
        if not (math.isfinite(self.friction) and 0.0 < self.friction <= 2.0):
            raise ParameterError("requirements.friction", self.friction, "in (0, 2]")
        if self.holding_force_z is not None and not (
            math.isfinite(self.holding_force_z) and self.holding_force_z >= 0.0
        ):
            raise ParameterError("requirements.holding_force_z", self.holding_force_z, ">= 0 N (or absent)")
        if not (math.isfinite(self.safety_factor) and self.safety_factor >= 1.0):
            raise ParameterError("requirements.safety_factor", self.safety_factor, ">= 1")
        if not (math.isfinite(self.max_turn_deg) and 0.0 < self.max_turn_deg <= 90.0):
            raise ParameterError("requirements.max_turn_deg", self.max_turn_deg, "in (0, 90]")
        if not (math.isfinite(self.delta_c_L) and 0.0 < self.delta_c_L <= 0.05):
            raise ParameterError("requirements.delta_c_L", self.delta_c_L, "in (0, 0.05]")


@dataclass(frozen=True)
class DesignSpace:
    """The bounds of the search: the models (1: clamped-pinned, 2: clamped-clamped) and
    arrangements tried, the base offset y0_L, Model 2's clamp angle phi0_deg, the stroke_L, the
    grip preload_L (the drive's move from the stroke to the grip stroke: < 0 a return stroke,
    which presses the fingers onto the object), and ``segments`` (0-3) reinforced segments, each
    with its start_L, length_L and stiffness factor within the bounds given."""

    models: tuple[int, ...] = (1, 2)
    arrangements: tuple[str, ...] = ("symmetric",)
    y0_L: Bounds = Bounds("space.y0_L", 0.0, 0.3)
    phi0_deg: Bounds = Bounds("space.phi0_deg", 0.0, 45.0)
    stroke_L: Bounds = Bounds("space.stroke_L", 0.05, 0.45)
    preload_L: Bounds = Bounds("space.preload_L", -0.01, -0.002)
    segments: int = 0
    segment_start_L: Bounds = Bounds("space.segment_start_L", 0.05, 0.8)
    segment_length_L: Bounds = Bounds("space.segment_length_L", 0.05, 0.3)
    segment_factor: Bounds = Bounds("space.segment_factor", 2.0, 50.0)

    def __post_init__(self):
        models = tuple(self.models)
        if not models or any(m not in (1, 2) for m in models) or len(set(models)) != len(models):
            raise ParameterError("space.models", self.models, "distinct models among 1 and 2")
        object.__setattr__(self, "models", models)
        arr = tuple(self.arrangements)
        if not arr or any(a not in ARRANGEMENTS for a in arr) or len(set(arr)) != len(arr):
            raise ParameterError("space.arrangements", self.arrangements, f"distinct values among {ARRANGEMENTS}")
        object.__setattr__(self, "arrangements", arr)
        self.y0_L.check_within(0.0, 0.5)
        self.phi0_deg.check_within(-60.0, 60.0, " deg")
        self.stroke_L.check_within(1e-3, 0.9)
        self.preload_L.check_within(-0.1, 0.1)
        if not isinstance(self.segments, int) or not 0 <= self.segments <= MAX_SEGMENTS:
            raise ParameterError("space.segments", self.segments, f"an integer in [0, {MAX_SEGMENTS}]")
        self.segment_start_L.check_within(0.0, 1.0)
        self.segment_length_L.check_within(1e-3, 1.0)
        if not self.segment_factor.lo > 0:
            raise ParameterError("space.segment_factor", self.segment_factor.lo, "> 0")
        if self.segments and self.segments * self.segment_length_L.lo > 1.0:
            raise ParameterError(
                "space.segment_length_L", self.segment_length_L.lo, f"such that {self.segments} segments fit in L"
            )


@dataclass(frozen=True)
class SearchSettings:
    """The search: differential evolution of ``population`` candidates per variable over at most
    ``generations`` (scipy's, seeded by ``seed``: the same seed, the same designs), then a local
    polish of the best (Nelder-Mead, ``polish_evaluations`` at most); ``jobs`` processes evaluate a
    generation (None: one per core)."""

    seed: int = 1
    population: int = 8
    generations: int = 25
    polish_evaluations: int = 120
    jobs: int | None = None

    def __post_init__(self):
        for name, lo in (("seed", 0), ("population", 4), ("generations", 1), ("polish_evaluations", 0)):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < lo:
                raise ParameterError(f"search.{name}", v, f"an integer >= {lo}")
        if self.jobs is not None and (not isinstance(self.jobs, int) or self.jobs < 1):
            raise ParameterError("search.jobs", self.jobs, "an integer >= 1 (or absent: one per core)")


@dataclass(frozen=True)
class DesignProblem:
    """A whole design question: object 2, the requirements, the strip, the space and the search."""

    target: TargetObject
    strip: StripSpec
    requirements: Requirements = field(default_factory=Requirements)
    space: DesignSpace = field(default_factory=DesignSpace)
    search: SearchSettings = field(default_factory=SearchSettings)
    name: str = "design"

    def with_search(self, **changes) -> "DesignProblem":
        return replace(self, search=replace(self.search, **changes))


_TOP_KEYS = {"name", "object", "requirements", "strip", "space", "search"}


def _bounds(table: dict, key: str, default: Bounds, where: str) -> Bounds:
    if key not in table:
        return default
    v = table[key]
    name = f"{where}.{key}"
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return Bounds(name, float(v), float(v))
    if isinstance(v, list) and len(v) == 2 and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        return Bounds(name, float(v[0]), float(v[1]))
    raise ParameterError(name, v, "a number (fixed) or [lo, hi]")


def _unknown(table: dict, known: set, where: str) -> None:
    extra = sorted(set(table) - known)
    if extra:
        raise ParameterError(f"{where}.{extra[0]}", table[extra[0]], f"one of {sorted(known)}", "unknown key")


def _table(data: dict, key: str, where: str) -> dict:
    v = data.get(key, {})
    if not isinstance(v, dict):
        raise ParameterError(f"{where}.{key}", v, "a table")
    return v


def problem_from_dict(data: dict, name: str = "design") -> DesignProblem:
    """The ``[design]`` table of a design file (``load_design``); an error names the file's key
    (``design.space.models``, not the dataclass's ``space.models``)."""
    try:
        return _problem_from_dict(data, name)
    except ParameterError as err:
        if err.parameter.startswith("design"):
            raise
        raise ParameterError(f"design.{err.parameter}", err.value, err.bound) from None


def _problem_from_dict(data: dict, name: str) -> DesignProblem:
    d = data.get("design")
    if not isinstance(d, dict):
        raise ParameterError("design", d, "a [design] table")
    _unknown(d, _TOP_KEYS, "design")
    o = _table(d, "object", "design")
    _unknown(o, {"shape", "diameter", "width", "height", "vertices"}, "design.object")
    shape = o.get("shape")
    dims: tuple = ()
    if shape == "circle":
        dims = (o.get("diameter"),)
    elif shape in ("ellipse", "rectangle"):
        dims = (o.get("width"), o.get("height"))
    if any(v is None or isinstance(v, bool) or not isinstance(v, (int, float)) for v in dims):
        raise ParameterError(f"design.object ({shape})", o, "its sizes in m: diameter, or width and height")
    if not isinstance(shape, str):
        raise ParameterError("design.object.shape", shape, f"one of {SHAPES}")
    target = TargetObject(shape, tuple(float(v) for v in dims), tuple(tuple(p) for p in o.get("vertices", ())))
    r = _table(d, "requirements", "design")
    _unknown(r, {f for f in Requirements.__dataclass_fields__}, "design.requirements")
    for k, v in r.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ParameterError(f"design.requirements.{k}", v, "a number")
    requirements = Requirements(**{k: float(v) for k, v in r.items()})
    s = _table(d, "strip", "design")
    _unknown(
        s, {"material", "youngs_modulus", "density", "yield_strength", "thickness", "width", "length"}, "design.strip"
    )
    material = s.get("material", "steel")
    if material not in STRIPS and material != "custom":
        raise ParameterError("design.strip.material", material, f"one of {sorted(STRIPS)} or custom")
    base = STRIPS.get(material, STRIPS["steel"])

    def number(key, default):
        v = s.get(key, default)
        if material == "custom" and key not in s:
            raise ParameterError(f"design.strip.{key}", None, "given for a custom material")
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ParameterError(f"design.strip.{key}", v, "a number")
        return float(v)

    strip = StripSpec(
        youngs_modulus=number("youngs_modulus", base.youngs_modulus),
        density=number("density", base.density),
        yield_strength=number("yield_strength", base.yield_strength),
        thickness=_bounds(
            s, "thickness", Bounds("design.strip.thickness", base.thickness, base.thickness), "design.strip"
        ),
        width=_bounds(s, "width", Bounds("design.strip.width", base.width, base.width), "design.strip"),
        length=_bounds(s, "length", Bounds("design.strip.length", base.length, base.length), "design.strip"),
        material=material,
    )
    sp = _table(d, "space", "design")
    _unknown(sp, {f for f in DesignSpace.__dataclass_fields__}, "design.space")
    defaults = DesignSpace()
    kw: dict = {}
    for key in ("models", "arrangements"):
        if key in sp:
            v = sp[key]
            kw[key] = tuple(v) if isinstance(v, list) else (v,)
    if "segments" in sp:
        kw["segments"] = sp["segments"]
    for key in ("y0_L", "phi0_deg", "stroke_L", "preload_L", "segment_start_L", "segment_length_L", "segment_factor"):
        kw[key] = _bounds(sp, key, replace(getattr(defaults, key), name=f"design.space.{key}"), "design.space")
    space = DesignSpace(**kw)
    se = _table(d, "search", "design")
    _unknown(se, {f for f in SearchSettings.__dataclass_fields__}, "design.search")
    search = SearchSettings(**se)
    return DesignProblem(target, strip, requirements, space, search, name=str(d.get("name", name)))


def load_design(path: str | Path) -> DesignProblem:
    """A design problem from a TOML file with a ``[design]`` table (docs/design.md)."""
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text())
    except OSError as err:
        raise ParameterError("design file", str(p), "a readable TOML file", str(err)) from None
    except tomllib.TOMLDecodeError as err:
        raise ParameterError("design file", str(p), "valid TOML", str(err)) from None
    return problem_from_dict(data, name=p.stem)
