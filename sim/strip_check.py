"""MuJoCo's curved strip out of the plane against the analytic one (issue 13): a strip bent into a
circular arc at rest (MuJoCo keeps a rod's reference curvature in qpos0), clamped at one end, a small
z force at the other. The finger's rod, its box section and twist joints, built alone; the answer
shows the element spacing a z pull needs before the simulated fingers' out-of-plane compliance is
converged."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..analytic.catalogue import DEFAULT_STRIP, Strip
from ..analytic.errors import ParameterError
from ..analytic.out_of_plane import CurvedStrip, StripSection
from .named import Named

POISSON = 0.3
"""The rod's Poisson ratio (the fingers' too: sim.model sets flex.poisson = 0.3)."""
SETTLE_STEPS = 30000
"""Most steps of the static solve."""
RAMP_STEPS = 2000
"""Steps over which the tip force rises to its value."""
VELOCITY_DECAY = 0.98
"""Factor on every velocity after each step: the static answer is what is measured."""
SETTLED_REL = 1e-9
"""The tip's z displacement has settled when it changes by less than this (relative) over 500 steps."""
MASS_SCALE = 1e4
"""Vertex masses scaled up (statics only), as the grip's quasi-static runs do."""


@dataclass(frozen=True)
class StripCheck:
    """One curved-strip check: ``elements`` over the arc, their ``spacing`` (m), the tip's z
    displacement in MuJoCo and in ``analytic.out_of_plane`` (m), their ``ratio`` and the steps the
    static solve took."""

    elements: int
    spacing: float
    simulated: float
    analytic: float
    steps: int

    @property
    def ratio(self) -> float:
        return self.simulated / self.analytic


def _model(strip: Strip, radius: float, arc: float, elements: int) -> tuple[mujoco.MjModel, float]:
    """The arc of ``radius`` and length ``arc`` (m) as a box-section rod of ``elements``, its first
    edge held by the fixed body "clamp" (centred on s = 0, as the fingers' clamps are), turning
    counter-clockwise from +x; returns the model and the element length."""
    spec = mujoco.MjSpec()
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_DISCRETE
    spec.option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    spec.option.tolerance = 1e-12
    spec.option.timestep = 1e-3
    spec.option.gravity = [0.0, 0.0, 0.0]
    t, w = strip.thickness, strip.width
    h = arc / elements
    s = (np.arange(elements + 2) - 0.5) * h
    points = np.stack([radius * np.sin(s / radius), radius * (1.0 - np.cos(s / radius)), 0.0 * s], axis=1)
    mass = strip.density * w * t * h * MASS_SCALE
    spec.worldbody.add_body(name="clamp")
    bodies, verts = [], []
    for i, p in enumerate(points):
        if i <= 1:
            bodies.append("clamp")
            verts += [float(v) for v in p]
            continue
        b = spec.worldbody.add_body(name=f"strip_{i}", pos=[float(v) for v in p])
        b.explicitinertial = True
        b.mass = mass
        b.inertia = [mass * t * t] * 3
        for axis in ([1, 0, 0], [0, 1, 0], [0, 0, 1]):
            b.add_joint(type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
        bodies.append(b.name)
        verts += [0.0, 0.0, 0.0]
    for e in range(1, elements + 1):  # the unclamped edges' twist joints, the last one "strip_twist"
        tb = spec.worldbody.add_body(name=f"strip_twist_{e}")
        tb.explicitinertial = True
        tb.mass = 1e-9
        tb.inertia = [mass * (t * t + w * w) / 12.0] * 3
        name = f"strip_twist_{e}" if e < elements else "strip_twist"
        tb.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=[1, 0, 0])
    flex = spec.add_flex()
    flex.name = "strip"
    flex.dim = 1
    flex.vertbody = bodies
    flex.vert = verts
    flex.elem = [k for e in range(elements + 1) for k in (e, e + 1)]
    flex.radius = 0.5 * t
    flex.young = strip.youngs_modulus
    flex.poisson = POISSON
    flex.section = mujoco.mjtFlexSection.mjFLEXSECTION_BOX
    flex.sectionsize = [0.5 * t, 0.5 * w]
    flex.contype = 0
    flex.conaffinity = 0
    edges = spec.add_equality(type=mujoco.mjtEq.mjEQ_FLEX, name="strip_edges", name1="strip")
    edges.solref = [2e-4, 1.0]
    edges.solimp = [0.9999, 0.9999, 0.001, 0.5, 2.0]
    return spec.compile(), h


def curved_strip_check(
    elements: int,
    radius: float = 0.030,
    angle: float = 0.5 * math.pi,
    force: float = 0.01,
    strip: Strip = DEFAULT_STRIP,
) -> StripCheck:
    """A circular arc of ``radius`` (m) over ``angle`` (rad) of ``strip`` as a MuJoCo rod of
    ``elements``, clamped at one end, under the tip z ``force`` (N); the tip's z displacement (the
    mean of the last two vertices, which straddle the tip) against the analytic strip's at the tip."""
    if not (isinstance(elements, int) and 2 <= elements <= 2000):
        raise ParameterError("elements", elements, "an integer in [2, 2000]")
    for name, v in (("radius", radius), ("angle", angle), ("force", force)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ParameterError(name, v, "a finite number > 0")
    arc = radius * angle
    model, h = _model(strip, radius, arc, elements)
    data = mujoco.MjData(model)
    named = Named(model, data)
    tip, before = model.body(f"strip_{elements + 1}").id, f"strip_{elements}"
    last = None
    for k in range(SETTLE_STEPS):
        data.xfrc_applied[tip, 2] = force * min(1.0, k / RAMP_STEPS)
        data.qvel[:] *= VELOCITY_DECAY
        mujoco.mj_step(model, data)
        if k % 500 == 0 and k > RAMP_STEPS:
            z = float(data.xpos[tip, 2])
            if last is not None and abs(z - last) <= SETTLED_REL * abs(z):
                break
            last = z
    simulated = 0.5 * (float(named.xpos(before)[2]) + float(data.xpos[tip, 2]))
    EI = strip.youngs_modulus * strip.width * strip.thickness**3 / 12.0
    sec = StripSection(strip.width, strip.thickness, POISSON)
    s = np.linspace(0.0, arc + 0.5 * h, 64)
    analytic = CurvedStrip(s, 1.0 / radius, EI * sec.lateral_ratio, EI * sec.torsion_ratio, ends=("clamped", "free"))
    w_tip = float(analytic.response([arc + 0.5 * h], [force], [0.0], samples=[arc]).w[0])
    return StripCheck(elements, h, simulated, w_tip, k + 1)
