"""MuJoCo's curved strip out of the plane against the analytic one (issue 13), the finger's rod (its
box section and twist joints) built alone. ``curved_strip_check``: a strip bent into a circular arc
at rest (MuJoCo keeps a rod's reference curvature in qpos0), clamped at one end, a small z force at
the other; it shows the element spacing a z pull needs before the simulated fingers' out-of-plane
compliance is converged. ``held_strip_check``: a strip straight at rest held bent into an arc
between two clamps, as the fingers are, a z force at mid-span; it checks the analytic strip's
prestress terms (the held moment turned by the twist and the tilt). ``bent_finger_check``: a
finger at its load condition (the bend line's moment and force), under a z force."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from ..analytic.catalogue import DEFAULT_STRIP, Strip
from ..analytic.errors import ParameterError
from ..analytic.gripper import GripperConfig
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
BEND_STEPS = 4000
"""Steps over which the far clamp of the held strip turns and moves to the arc's end."""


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


@dataclass(frozen=True)
class HeldStripCheck:
    """One held-strip check: ``elements``, their ``spacing`` (m), the z displacement under the load in
    MuJoCo, in the analytic strip held bent (``held``, with the prestress) and in the same arc curved
    at rest (``at_rest``) (m); ``profile_error``: the largest difference of the z displacement along
    the strip (every vertex between the clamps) from the held analytic strip's, over ``held``;
    ``shape_error``: the largest distance of a vertex from the arc after bending (m); the steps both
    static solves took; ``twist_error``: the largest difference of the edges' twist about their
    tangents (each twist joint's turn under the load, at the free edges' midpoints) from the held
    analytic strip's phi, over the analytic peak twist."""

    elements: int
    spacing: float
    simulated: float
    held: float
    at_rest: float
    profile_error: float
    shape_error: float
    steps: int
    twist_error: float

    @property
    def ratio(self) -> float:
        """MuJoCo over the analytic strip held bent."""
        return self.simulated / self.held


def _model(strip: Strip, points: np.ndarray, far_clamp: bool) -> mujoco.MjModel:
    """A box-section rod through ``points`` (elements + 2 vertices; the first edge held by the fixed
    body "clamp", centred on s = 0 as the fingers' clamps are). ``far_clamp``: the last edge is held
    by the mocap body "far_clamp" (at the edge's midpoint, its x axis along the edge), else free."""
    spec = mujoco.MjSpec()
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_DISCRETE
    spec.option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    spec.option.tolerance = 1e-12
    spec.option.timestep = 1e-3
    spec.option.gravity = [0.0, 0.0, 0.0]
    t, w = strip.thickness, strip.width
    elements = len(points) - 2
    h = float(np.linalg.norm(points[1] - points[0]))
    mass = strip.density * w * t * h * MASS_SCALE
    spec.worldbody.add_body(name="clamp")
    far = None
    if far_clamp:
        mid, edge = 0.5 * (points[-1] + points[-2]), points[-1] - points[-2]
        far = spec.worldbody.add_body(name="far_clamp", pos=[float(v) for v in mid], mocap=True)
        turn = math.atan2(edge[1], edge[0])
        far.quat = [math.cos(0.5 * turn), 0.0, 0.0, math.sin(0.5 * turn)]
    bodies, verts = [], []
    for i, p in enumerate(points):
        if i <= 1:
            bodies.append("clamp")
            verts += [float(v) for v in p]
            continue
        if far is not None and i >= elements:
            bodies.append("far_clamp")
            verts += [(-0.5 if i == elements else 0.5) * h, 0.0, 0.0]
            continue
        b = spec.worldbody.add_body(name=f"strip_{i}", pos=[float(v) for v in p])
        b.explicitinertial = True
        b.mass = mass
        b.inertia = [mass * t * t] * 3
        for axis in ([1, 0, 0], [0, 1, 0], [0, 0, 1]):
            b.add_joint(type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
        bodies.append(b.name)
        verts += [0.0, 0.0, 0.0]
    twisting = range(1, elements) if far is not None else range(1, elements + 1)
    for e in twisting:  # the unclamped edges' twist joints
        tb = spec.worldbody.add_body(name=f"strip_twist_{e}")
        tb.explicitinertial = True
        tb.mass = 1e-9
        tb.inertia = [mass * (t * t + w * w) / 12.0] * 3
        name = "strip_twist" if e == elements else f"strip_twist_{e}"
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
    return spec.compile()


def _arc(radius: float, s: np.ndarray) -> np.ndarray:
    """Points at arc lengths ``s`` of the circle of ``radius`` through the origin, tangent to +x
    there, turning counter-clockwise (a straight line where radius is infinite)."""
    if math.isinf(radius):
        return np.stack([s, 0.0 * s, 0.0 * s], axis=1)
    return np.stack([radius * np.sin(s / radius), radius * (1.0 - np.cos(s / radius)), 0.0 * s], axis=1)


def _settle(model, data, load, steps: int, watch: int) -> int:
    """Step with velocity decay, ``load(k)`` before each step, until body ``watch``'s z has settled
    (SETTLED_REL over 500 steps) after ``steps``; returns the steps taken."""
    last = None
    for k in range(SETTLE_STEPS):
        load(k)
        data.qvel[:] *= VELOCITY_DECAY
        mujoco.mj_step(model, data)
        if k % 500 == 0 and k > steps:
            z = float(data.xpos[watch, 2])
            if last is not None and abs(z - last) <= SETTLED_REL * abs(z):
                break
            last = z
    return k + 1


def _checked(elements, **positive):
    """ParameterError naming ``elements`` unless it is an integer in [2, 2000], or any other
    keyword unless it is a finite number > 0."""
    if not (isinstance(elements, int) and 2 <= elements <= 2000):
        raise ParameterError("elements", elements, "an integer in [2, 2000]")
    for name, v in positive.items():
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ParameterError(name, v, "a finite number > 0")


def _twist_joints(elements: int) -> list[str]:
    """The twist joints of a strip held by both clamps: its free edges 1 .. elements - 1."""
    return [f"strip_twist_{e}" for e in range(1, elements)]


def _z_under_force(model, data, named: Named, body: int, force: float) -> tuple[np.ndarray, np.ndarray, int]:
    """Ramp a z ``force`` (N) onto ``body`` of a strip held by both clamps from the settled state and
    settle again: the strip's vertex z displacements (m) and its free edges' twist (rad, each twist
    joint's turn about the edge's tangent) from the state before, and the steps the settle took."""
    joints = _twist_joints(len(named.flex_vertices("strip")) - 2)
    z0 = named.flex_vertices("strip")[:, 2].copy()
    phi0 = np.array([named.qpos(j) for j in joints])

    def load(k):
        data.xfrc_applied[body, 2] = force * min(1.0, k / RAMP_STEPS)

    steps = _settle(model, data, load, RAMP_STEPS, body)
    phi = np.array([named.qpos(j) for j in joints]) - phi0
    return named.flex_vertices("strip")[:, 2] - z0, phi, steps


def _profile_error(z: np.ndarray, response) -> float:
    """Largest difference of the simulated z (the free vertices) from the analytic response sampled
    at them, relative to the analytic z at the load."""
    return float(np.max(np.abs(z[2:-2] - response.w)) / abs(response.surface_z[0]))


def _twist_error(phi: np.ndarray, response) -> float:
    """Largest difference of the simulated twist (the free edges) from the analytic phi sampled at
    the edges' midpoints, relative to the analytic peak twist."""
    return float(np.max(np.abs(phi - response.phi)) / np.max(np.abs(response.phi)))


def _edge_midpoints(s_vertices: np.ndarray) -> np.ndarray:
    """Arc lengths of the free edges' midpoints (those of ``_twist_joints``)."""
    return 0.5 * (s_vertices[1:-2] + s_vertices[2:-1])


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
    _checked(elements, radius=radius, angle=angle, force=force)
    arc = radius * angle
    h = arc / elements
    model = _model(strip, _arc(radius, (np.arange(elements + 2) - 0.5) * h), far_clamp=False)
    data = mujoco.MjData(model)
    named = Named(model, data)
    tip, before = model.body(f"strip_{elements + 1}").id, f"strip_{elements}"

    def load(k):
        data.xfrc_applied[tip, 2] = force * min(1.0, k / RAMP_STEPS)

    steps = _settle(model, data, load, RAMP_STEPS, tip)
    simulated = 0.5 * (float(named.xpos(before)[2]) + float(data.xpos[tip, 2]))
    EI = strip.youngs_modulus * strip.width * strip.thickness**3 / 12.0
    sec = StripSection(strip.width, strip.thickness, POISSON)
    s = np.linspace(0.0, arc + 0.5 * h, 64)
    analytic = CurvedStrip(s, 1.0 / radius, EI * sec.lateral_ratio, EI * sec.torsion_ratio, ends=("clamped", "free"))
    w_tip = float(analytic.response([arc + 0.5 * h], [force], [0.0], samples=[arc]).w[0])
    return StripCheck(elements, h, simulated, w_tip, steps)


def held_strip_check(
    elements: int,
    radius: float = 0.030,
    angle: float = 0.5 * math.pi,
    force: float = 0.01,
    strip: Strip = DEFAULT_STRIP,
) -> HeldStripCheck:
    """A strip straight at rest, both end edges clamped, bent into a circular arc of ``radius`` (m)
    over ``angle`` (rad) by turning and moving its far clamp (through arcs of rising curvature: the
    uniform moment EI / radius, no force, at every stage), then a z ``force`` (N) at the vertex
    nearest mid-span. Its z displacement there against the analytic strip held bent (the prestress
    M = EI kappa in ``CurvedStrip``) and against the same arc curved at rest (no prestress)."""
    _checked(elements, radius=radius, angle=angle, force=force)
    arc = radius * angle
    h = arc / elements
    s_vertices = (np.arange(elements + 2) - 0.5) * h
    model = _model(strip, _arc(math.inf, s_vertices), far_clamp=True)
    data = mujoco.MjData(model)
    named = Named(model, data)
    far = int(model.body("far_clamp").mocapid[0])
    mid = elements // 2
    loaded = model.body(f"strip_{mid}").id

    def bend(k):
        c = min(1.0, k / BEND_STEPS) / radius  # the curvature of this stage
        end_angle = c * arc
        data.mocap_pos[far] = _arc(1.0 / c if c > 0 else math.inf, np.array([arc]))[0]
        data.mocap_quat[far] = [math.cos(0.5 * end_angle), 0.0, 0.0, math.sin(0.5 * end_angle)]

    steps = _settle(model, data, bend, BEND_STEPS, loaded)
    z, phi, more = _z_under_force(model, data, named, loaded, force)
    steps += more
    simulated = float(z[mid])
    bent = _arc(radius, s_vertices[1:-1])
    EI = strip.youngs_modulus * strip.width * strip.thickness**3 / 12.0
    sec = StripSection(strip.width, strip.thickness, POISSON)
    s = np.linspace(0.0, arc, 65)
    args = (s, 1.0 / radius, EI * sec.lateral_ratio, EI * sec.torsion_ratio)
    at = s_vertices[mid]
    free = s_vertices[2:-2]  # the vertices between the clamped edges
    strip_held = CurvedStrip(*args, moment=EI / radius)
    held = strip_held.response([at], [force], [0.0], samples=free)
    twisted = strip_held.response([at], [force], [0.0], samples=_edge_midpoints(s_vertices))
    at_rest = CurvedStrip(*args).response([at], [force], [0.0], samples=[at]).w[0]
    profile_error = _profile_error(z, held)
    shape_error = float(np.max(np.linalg.norm(named.flex_vertices("strip")[1:-1] - bent, axis=1)))
    return HeldStripCheck(
        elements,
        h,
        simulated,
        float(held.surface_z[0]),
        float(at_rest),
        profile_error,
        shape_error,
        steps,
        _twist_error(phi, twisted),
    )


def bent_finger_check(elements: int, at: float = 0.5, force: float = 0.01, config: GripperConfig | None = None):
    """The upper finger of ``config`` (default: the default gripper) at its load condition, both ends
    clamped: the rod built straight along its base angle, its vertices set on the analytic bend line
    and its far clamp at the drive, settled; then a z ``force`` (N) at the vertex nearest ``at`` L.
    Its z displacement there and along the finger against the analytic strip with the bend line's
    prestress (moment and force, as ``holding_force_z`` builds it) and against the same shape
    curved at rest. Returns a HeldStripCheck (``shape_error``: the settled rod's largest distance
    from the bend line, m)."""
    from types import SimpleNamespace

    from ..analytic.catalogue import default_gripper
    from ..analytic.gripper import bend_lines
    from ..analytic.out_of_plane import finger_strip

    _checked(elements, force=force)
    if not (isinstance(at, (int, float)) and 0.0 < at < 1.0):
        raise ParameterError("at", at, "a fraction of the finger's length in (0, 1)")
    cfg = default_gripper() if config is None else config
    if cfg.model != "clamped-clamped" or cfg.finger.reinforcements:
        raise ParameterError("config", cfg.model, "a clamped-clamped gripper with plain fingers")
    bend = bend_lines(cfg)[0]
    finger = cfg.finger
    L, h = finger.length, finger.length / elements
    s_vertices = (np.arange(elements + 2) - 0.5) * h
    base = np.array([bend.base.x, bend.base.y, 0.0])
    tangent = np.array([math.cos(bend.base.angle), math.sin(bend.base.angle), 0.0])
    strip = Strip("finger", finger.width, finger.thickness, L, finger.youngs_modulus, finger.density, 1e30)
    straight = base + s_vertices[:, None] * tangent
    model = _model(strip, straight, far_clamp=True)
    data = mujoco.MjData(model)
    named = Named(model, data)
    st = bend.at(np.clip(s_vertices, 0.0, L))
    bent = np.stack([st.x, st.y, 0.0 * st.x], axis=1)
    for i in range(2, elements):
        b = model.body(f"strip_{i}")
        adr = int(model.jnt_qposadr[model.body_jntadr[b.id]])
        data.qpos[adr : adr + 3] = bent[i] - straight[i]
    far = int(model.body("far_clamp").mocapid[0])
    end = bend.at(L)
    data.mocap_pos[far] = [end.x, end.y, 0.0]
    data.mocap_quat[far] = [math.cos(0.5 * end.theta), 0.0, 0.0, math.sin(0.5 * end.theta)]
    mid = int(np.argmin(np.abs(s_vertices[2:elements] - at * L))) + 2
    loaded = model.body(f"strip_{mid}").id
    steps = _settle(model, data, lambda k: None, RAMP_STEPS, loaded)
    settled = named.flex_vertices("strip").copy()
    z, phi, more = _z_under_force(model, data, named, loaded, force)
    steps += more
    sec = StripSection(finger.width, finger.thickness, POISSON)
    fg = SimpleNamespace(s=bend.s, M=bend.M, theta=bend.theta, base_force=bend.Q)
    held = finger_strip(finger, fg, sec)
    at_rest = finger_strip(finger, fg, replace(sec, prestressed=False))
    s_load = float(s_vertices[mid])
    on = s_vertices[2:-2]
    response = held.response([s_load], [force], [0.0], samples=on)
    twisted = held.response([s_load], [force], [0.0], samples=_edge_midpoints(s_vertices))
    rest = at_rest.response([s_load], [force], [0.0]).surface_z[0]
    profile_error = _profile_error(z, response)
    shape_error = float(np.max(np.linalg.norm(settled[2:-2] - bent[2:-2], axis=1)))
    return HeldStripCheck(
        elements,
        h,
        float(z[mid]),
        float(response.surface_z[0]),
        float(rest),
        profile_error,
        shape_error,
        steps,
        _twist_error(phi, twisted),
    )
