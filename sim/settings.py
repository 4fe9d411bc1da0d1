"""Settings of the simulated gripper: discretisation, solver, the quasi-static protocol, the pull tests.

Times in s (simulated), rates in N/s, lengths as fractions of the finger length L where the name
says ``_L`` (so one set of settings serves every strip size), everything else SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..analytic.contact import DELTA_C
from ..analytic.errors import ParameterError, require_finite, require_positive

MIN_ELEMENTS = 4
MAX_ELEMENTS = 400
MESHES = ("uniform", "graded")
FINGERS = ("flex", "cable")


def _positive(name, value):
    return require_positive(name, value)


@dataclass(frozen=True)
class SimSettings:
    """How the gripper is simulated and measured.

    fingers: "flex" (1D flex rods with box-section elasticity, mujoco >= 4) or "cable" (rigid bodies
    on ball joints with the mujoco.elasticity.cable plugin, mujoco 3.17: ``sim.cable``).
    elements: bending cells per finger over its free length L (the clamped edges are extra).
    mesh: "uniform" (cells of L / elements) or "graded" (cells sized by the analytic prediction of
    the same grip: small on the contact arcs and where the finger bends most; ``sim.mesh``).
    timestep: s. mass_scale: finger vertex masses are multiplied by this; it makes the soft edge
    and support constraints stiff (their compliance goes as 1 / mass) and slows the dynamics, so
    it is valid only for the quasi-static answers measured here (tests compare 1e4 and 1e5).
    object_mass_scale: the same for the object while the grip settles (taken off for the pulls).
    drag: 1/s, a mass-proportional velocity drag on the finger vertices, twist joints and pinned
    supports that removes the kinetic energy while settling; it vanishes at rest.
    constraint_timeconst, contact_timeconst: solref time constants (s) of the equalities and of
    finger-object contact (MuJoCo raises both to at least 2 timesteps; at 2 timesteps the grip
    contacts run a period-5 limit cycle around the right mean force, at 5 they are steady).
    solimp_width: impedance 1 - this. measure_steps: steps over which forces are averaged.
    start_fraction: the simulation starts from the analytic load condition at the stroke
    d_min + start_fraction (d_first - d_min) (d_min: the smallest feasible stroke, d_first: the first
    target) and finds its own equilibrium from there; ramp_time: s per stroke ramp.
    settle_speed_L: settled when every vertex and the object move slower than this (L/s) for
    settle_steps consecutive steps; settle_time_limit: s simulated per settle before giving up.
    max_penetration_t: the largest allowed finger-object penetration as a fraction of t.
    max_edge_strain, max_support_error_L: limits on the inextensible-edge and support constraints.
    delta_c_L: contact tolerance (fraction of L) for the geometric contact length.
    clear_margin_L: the object is placed at a stroke where both surfaces clear it by this (L).
    Pull tests: the object is pulled through a spring (pull_stiffness N/m; None: 20 N_total / L)
    whose end moves at constant speed. Along z the speed makes the force ramp at pull_z_rate N/s
    (None: 0.5 mu N_total per s) until the object has slid slide_window_L[1] (L); F_z is the
    time-mean pull force while it slides through slide_window_L (L): MuJoCo's friction is
    regularised, so the object creeps before it slides and the force at any one slip distance
    depends on the rate, while the steady sliding force is the friction capacity. Along -x the
    end moves at pull_x_speed_L (L/s) over pull_x_path_L (L; None: the object's extent along x
    plus 0.1 L) and the peak force is reported.
    """

    elements: int = 40
    mesh: str = "uniform"
    fingers: str = "flex"
    timestep: float = 1e-3
    mass_scale: float = 1e5
    object_mass_scale: float = 1e3
    drag: float = 10.0
    constraint_timeconst: float = 2e-4
    contact_timeconst: float = 5e-3
    solimp_width: float = 1e-4
    start_fraction: float = 0.5
    ramp_time: float = 1.0
    settle_speed_L: float = 1e-5
    settle_steps: int = 50
    measure_steps: int = 100
    settle_time_limit: float = 10.0
    max_penetration_t: float = 0.1
    max_edge_strain: float = 1e-4
    max_support_error_L: float = 1e-5
    delta_c_L: float = DELTA_C
    clear_margin_L: float = 2e-3
    pull_stiffness: float | None = None
    pull_z_rate: float | None = None
    slide_window_L: tuple[float, float] = (0.01, 0.02)
    pull_z_time_limit: float = 8.0
    pull_x_speed_L: float = 0.05
    pull_x_path_L: float | None = None

    def __post_init__(self):
        if not isinstance(self.elements, int) or isinstance(self.elements, bool):
            raise ParameterError("elements", self.elements, "an integer")
        if not MIN_ELEMENTS <= self.elements <= MAX_ELEMENTS:
            raise ParameterError("elements", self.elements, f"between {MIN_ELEMENTS} and {MAX_ELEMENTS}")
        if self.mesh not in MESHES:
            raise ParameterError("mesh", self.mesh, " or ".join(f'"{m}"' for m in MESHES))
        if self.fingers not in FINGERS:
            raise ParameterError("fingers", self.fingers, " or ".join(f'"{m}"' for m in FINGERS))
        if self.fingers == "cable" and self.mesh != "uniform":
            raise ParameterError("mesh", self.mesh, '"uniform" for cable fingers (their bodies are equal)')
        for name in (
            "timestep",
            "mass_scale",
            "object_mass_scale",
            "constraint_timeconst",
            "contact_timeconst",
            "ramp_time",
            "settle_speed_L",
            "settle_time_limit",
            "max_penetration_t",
            "max_edge_strain",
            "max_support_error_L",
            "delta_c_L",
            "clear_margin_L",
            "pull_z_time_limit",
            "pull_x_speed_L",
        ):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))
        if self.timestep > 1e-2:
            raise ParameterError("timestep", self.timestep, "<= 0.01 s")
        drag = require_finite("drag", self.drag)
        if drag < 0 or drag * self.timestep >= 1.0:
            raise ParameterError(
                "drag", self.drag, f">= 0 and < 1 / timestep = {1 / self.timestep:g} 1/s", "the drag is explicit"
            )
        object.__setattr__(self, "drag", drag)
        w = require_finite("solimp_width", self.solimp_width)
        if not 0.0 < w < 0.1:
            raise ParameterError("solimp_width", self.solimp_width, "in (0, 0.1)")
        f = require_finite("start_fraction", self.start_fraction)
        if not 0.0 < f < 1.0:
            raise ParameterError("start_fraction", self.start_fraction, "in (0, 1)")
        for name in ("settle_steps", "measure_steps"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 1:
                raise ParameterError(name, getattr(self, name), "an integer >= 1")
        window = tuple(self.slide_window_L) if isinstance(self.slide_window_L, (tuple, list)) else ()
        window = tuple(float(v) for v in window if isinstance(v, (int, float)) and not isinstance(v, bool))
        if len(window) != 2 or not all(map(math.isfinite, window)) or not 0.0 < window[0] < window[1] <= 0.1:
            raise ParameterError("slide_window_L", self.slide_window_L, "(start, end) with 0 < start < end <= 0.1")
        object.__setattr__(self, "slide_window_L", window)
        for name in ("pull_z_rate", "pull_stiffness", "pull_x_path_L"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _positive(name, getattr(self, name)))

    @property
    def solimp(self) -> list[float]:
        """MuJoCo solimp of the equalities and contacts."""
        return [1.0 - self.solimp_width, 1.0 - self.solimp_width, 0.001, 0.5, 2.0]
