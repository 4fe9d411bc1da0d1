"""The simulated gripper built in code with ``mujoco.MjSpec`` on the static scene of ``models/``.

Each finger is a raw 1D flex with box-section rod elasticity (discrete elastic rods): vertices at
the cell centres ``s_i = (i - 1/2) h``, ``h = L / elements`` (``mesh="uniform"``) or graded by the
analytic grip (``mesh="graded"``, ``sim.mesh``), plus one vertex outside each end mirrored about
the support, so that the clamped end edges are centred on the support points (a clamp made from an
edge acts at the edge's midpoint; docs/mujoco-rods.md). The free length between the supports is
then exactly L and every bending vertex owns the cell between its edges' midpoints. The two
vertices of each end edge belong to the support body (a clamp); a pinned base (Model 1) is a clamp
on a free hinge. Reinforced segments
scale the bending records of the vertices whose cells they cover (``apply_reinforcements``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from ..analytic.contact import signed_area
from ..analytic.errors import ParameterError
from ..analytic.finger import Finger
from ..analytic.gripper import Arrangement, GripperConfig, Model, bend_lines
from .errors import SimulationError
from .mesh import MeshGrading, load_condition_grading, uniform_vertices
from .named import flex_id
from .objects import GraspObject
from .settings import SimSettings

SCENE_FILE = "scene.xml"
REFERENCE_LENGTH = 0.1
"""The finger length (m) that the visual sizes and the camera of models/ are drawn for."""
SUPPORT_MASS = 1000.0
"""kg of each mount body: the prescribed-motion equalities stiffen with the mass they move."""
SUPPORT_INERTIA = 1000.0
"""kg m^2 of a clamped base's hinge body, for the same reason."""
RECORD = 10
"""Values per 1D bending record in mjModel.flex_bending (MuJoCo 4.0 changelog, item 17):
[v0, v1, v2, -1, k1, k2 - k1, |kb0|, jnt, kt, b]."""


def models_dir() -> Path:
    """The directory of the shipped MJCF: ``sim/models/`` when installed (package data, see
    pyproject.toml), ``models/`` beside ``sim/`` in a source checkout or an editable install."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "models", here.parent / "models"):
        if (candidate / SCENE_FILE).is_file():
            return candidate
    raise FileNotFoundError(
        f"no {SCENE_FILE} in {here / 'models'} or {here.parent / 'models'}: "
        "the MJCF of models/ was not installed with sim"
    )


def scene_path() -> Path:
    """``models/scene.xml``."""
    return models_dir() / SCENE_FILE


@dataclass(frozen=True)
class Placement:
    """Where a finger sits: ``side`` "upper"/"lower"; ``direction`` +1 when its arc length runs along +x
    (base on the left, on the frame), -1 when along -x (base on the right, on the drive carriage);
    ``y0`` the signed base offset (m); ``base_angle`` the base hinge's rotation from the finger's
    straight reference direction (rad, None: pinned, free hinge); ``branch`` +1 when the finger bows
    towards +y."""

    side: str
    finger: Finger
    model: str
    y0: float
    base_angle: float | None
    direction: int
    bow: int

    @property
    def base_carriage(self) -> str:
        return "frame" if self.direction > 0 else "drive"

    @property
    def drive_carriage(self) -> str:
        return "drive" if self.direction > 0 else "frame"


def placements(config: GripperConfig) -> tuple[Placement, Placement]:
    """The upper and lower finger placements of a configuration (docs/model.md arrangements)."""
    pinned = config.model is Model.CLAMPED_PINNED
    phi0 = None if pinned else float(config.phi0 or 0.0)
    upper = Placement("upper", config.finger, config.model, config.y0, phi0, +1, config.branch)
    if config.arrangement is Arrangement.SYMMETRIC:
        lower = Placement(
            "lower", config.finger, config.model, -config.y0, None if pinned else -phi0, +1, -config.branch
        )
    elif config.arrangement is Arrangement.TRANSPOSED:
        lower = Placement("lower", config.finger, config.model, -config.y0, phi0, -1, -config.branch)
    else:
        lw = config.lower
        lp = None if lw.model is Model.CLAMPED_PINNED else float(lw.phi0 or 0.0)
        if lw.base_side == "left":
            lower = Placement("lower", lw.finger, lw.model, -lw.y0, None if lp is None else -lp, +1, -lw.branch)
        else:
            lower = Placement("lower", lw.finger, lw.model, -lw.y0, lp, -1, -lw.branch)
    return upper, lower


def check_strip(finger: Finger, name: str) -> None:
    """The simulation needs a physical strip: t, w, E and density, consistent with EI."""
    for attr in ("thickness", "width", "youngs_modulus", "density"):
        value = getattr(finger, attr)
        if value is None or value <= 0:
            raise ParameterError(
                f"{name}.{attr}", value, "> 0 for the simulation (use Finger.from_strip(..., density=...))"
            )
    ei = finger.youngs_modulus * finger.width * finger.thickness**3 / 12.0
    if abs(ei - finger.EI) > 1e-9 * ei:
        raise ParameterError(f"{name}.EI", finger.EI, f"E w t^3 / 12 = {ei:.6g} for the simulated strip")
    if finger.width <= 2 * finger.thickness:
        raise ParameterError(
            f"{name}.width", finger.width, f"> 2 t = {2 * finger.thickness:g} (a strip bends about its weak axis)"
        )


@dataclass
class FingerRod:
    """One simulated finger, by name. ``s``: reference arc length of every vertex (m), the first and
    last outside [0, L]; ``vertex_bodies``: the body of each vertex (support bodies for the clamped
    end edges); ``dual``: length each vertex's mass stands for (m)."""

    placement: Placement
    s: np.ndarray
    vertex_bodies: list[str]
    dual: np.ndarray
    base_support: str
    base_mount_joint: str
    base_angle_joint: str
    base_y_eq: str
    base_angle_eq: str | None
    twist_joints: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.placement.side

    @property
    def free_vertices(self) -> list[int]:
        return list(range(2, len(self.s) - 2))

    def reference_xy(self) -> np.ndarray:
        """Straight reference (qpos0) positions of the vertices in world coordinates (m)."""
        L = self.placement.finger.length
        x = self.s if self.placement.direction > 0 else L - self.s
        return np.column_stack([x, np.zeros_like(x)])


@dataclass
class GripperModel:
    """The compiled simulated gripper: spec, model and the names of everything that is read or driven."""

    config: GripperConfig
    obj: GraspObject | None
    settings: SimSettings
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    fingers: tuple
    """The two fingers (upper, lower): ``FingerRod`` (flex) or ``sim.cable.CableRod``."""
    object_body: str | None = None
    object_geom: str | None = None

    @property
    def length(self) -> float:
        return self.config.finger.length


HELD_JOINTS = ("object_x", "object_y", "object_yaw")
"""The object's in-plane joints, locked at their placed values when the grip holds its pose."""


def _slide(body, name, axis):
    return body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)


def _joint_equality(spec, name, joint, settings):
    eq = spec.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, name=name, name1=joint)
    eq.data[:5] = 0.0
    eq.solref = [settings.constraint_timeconst, 1.0]
    eq.solimp = settings.solimp
    return eq


def add_base_support(spec: mujoco.MjSpec, p: Placement, h: float, pin_mass: float):
    """A finger's base support on its carriage: a mount sliding along y (``<side>_base_y``) and on
    it the support body turning about z (``<side>_base_angle``) that carries the clamped end edge
    (length h). A pin (Model 1) weighs ``pin_mass`` (kg, that of the edge it holds); a clamp,
    turned to phi0 by its equality (``add_base_equalities``), is heavy so that the equality is stiff."""
    f, name = p.finger, p.side
    mount = spec.body(p.base_carriage).add_body(name=f"{name}_base_mount")
    mount.explicitinertial = True
    mount.mass = SUPPORT_MASS
    mount.inertia = [1.0, 1.0, 1.0]
    _slide(mount, f"{name}_base_y", [0, 1, 0])
    support = mount.add_body(name=f"{name}_base")
    support.explicitinertial = True
    if p.base_angle is None:
        support.mass = pin_mass
        support.inertia = [pin_mass * h * h] * 3
    else:
        support.mass = SUPPORT_MASS
        support.inertia = [SUPPORT_INERTIA] * 3
    support.add_joint(name=f"{name}_base_angle", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    size = [0.5 * h, 2.0 * f.thickness, 0.6 * f.width]
    support.add_geom(default=spec.find_default("support"), name=f"{name}_base_clamp", size=size)
    return support


def add_base_equalities(spec: mujoco.MjSpec, p: Placement, settings: SimSettings) -> str | None:
    """The joint equalities that hold a base support at y0 (``<side>_base_y``) and, clamped, at
    phi0 (``<side>_base_angle``, whose name is returned; None for a pin)."""
    name = p.side
    _joint_equality(spec, f"{name}_base_y", f"{name}_base_y", settings)
    if p.base_angle is None:
        return None
    _joint_equality(spec, f"{name}_base_angle", f"{name}_base_angle", settings)
    return f"{name}_base_angle"


def _add_finger(spec: mujoco.MjSpec, p: Placement, settings: SimSettings, s: np.ndarray) -> FingerRod:
    """The flex of one finger with its vertices at the reference arc lengths ``s`` (m, n + 2 of
    them, ``sim.mesh``): each bending vertex has the mass of its cell (between its edges'
    midpoints), each end vertex half its end edge's, each twist joint the inertia of its edge."""
    f = p.finger
    L, t, w = f.length, f.thickness, f.width
    n = settings.elements
    edge = np.diff(s)
    h = float(edge[0])  # the clamped end edge, centred on its support (length 2 s_1)
    dual = np.concatenate([[0.5 * edge[0]], 0.5 * (edge[:-1] + edge[1:]), [0.5 * edge[-1]]])
    mass = f.density * w * t * dual * settings.mass_scale
    name = p.side
    support = add_base_support(spec, p, h, float(mass[0] + mass[1]))
    drive_body = spec.body(p.drive_carriage)
    drive_origin = L if p.drive_carriage == "drive" else 0.0
    bodies, verts = [], []
    for i, si in enumerate(s):
        x_world = si if p.direction > 0 else L - si
        if i <= 1:
            bodies.append(support.name)
            base_x = 0.0 if p.direction > 0 else L
            verts += [x_world - base_x, 0.0, 0.0]
        elif i >= n:
            bodies.append(drive_body.name)
            verts += [x_world - drive_origin, 0.0, 0.0]
        else:
            b = spec.worldbody.add_body(name=f"{name}_{i}", pos=[x_world, 0.0, 0.0])
            b.explicitinertial = True
            b.mass = float(mass[i])
            b.inertia = [float(mass[i] * (0.5 * t) ** 2)] * 3
            for axis in ([1, 0, 0], [0, 1, 0], [0, 0, 1]):
                _slide(b, "", axis)
            bodies.append(b.name)
            verts += [0.0, 0.0, 0.0]
    a, bhalf = 0.5 * t, 0.5 * w
    twist = []
    for e in range(1, n):
        me = f.density * w * t * edge[e] * settings.mass_scale
        tb = spec.worldbody.add_body(name=f"{name}_twist_{e}")
        tb.explicitinertial = True
        tb.mass = 1e-9
        tb.inertia = [me * (a * a + bhalf * bhalf) / 3.0] * 3
        tb.add_joint(name=f"{name}_twist_{e}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[1, 0, 0])
        twist.append(f"{name}_twist_{e}")
    flex = spec.add_flex()
    flex.name = name
    flex.dim = 1
    flex.vertbody = bodies
    flex.vert = verts
    flex.elem = [k for e in range(n + 1) for k in (e, e + 1)]
    flex.radius = a
    flex.young = f.youngs_modulus
    flex.poisson = 0.3
    flex.section = mujoco.mjtFlexSection.mjFLEXSECTION_BOX
    flex.sectionsize = [a, bhalf]
    flex.selfcollide = mujoco.mjtFlexSelf.mjFLEXSELF_NONE
    flex.contype = 1
    flex.conaffinity = 0
    flex.condim = 3
    flex.solref = [settings.contact_timeconst, 1.0]
    flex.solimp = settings.solimp
    flex.material = ["finger"]
    edges = spec.add_equality(type=mujoco.mjtEq.mjEQ_FLEX, name=f"{name}_edges", name1=name)
    edges.solref = [settings.constraint_timeconst, 1.0]
    edges.solimp = settings.solimp
    angle_eq = add_base_equalities(spec, p, settings)
    return FingerRod(
        p, s, bodies, dual, support.name, f"{name}_base_y", f"{name}_base_angle", f"{name}_base_y", angle_eq, twist
    )


def finger_vertices(
    config: GripperConfig, settings: SimSettings, grading: tuple[MeshGrading, MeshGrading] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The reference arc lengths (m) of the upper and lower finger's vertices: ``settings.elements``
    cells, uniform or graded (``build_model``)."""
    L, n = config.finger.length, settings.elements
    if settings.mesh == "uniform":
        if grading is not None:
            raise ParameterError("grading", "given", 'None with mesh = "uniform" (or mesh = "graded")')
        return uniform_vertices(n, L), uniform_vertices(n, L)
    if grading is None:
        grading = tuple(load_condition_grading(b) for b in bend_lines(config))
    pair = isinstance(grading, (tuple, list)) and len(grading) == 2
    if not pair or not all(isinstance(g, MeshGrading) for g in grading):
        raise ParameterError("grading", grading, "two MeshGrading (upper, lower)")
    for side, g in zip(("upper", "lower"), grading):
        if abs(g.length - L) > 1e-9 * L:
            raise ParameterError(f"grading ({side})", g.length, f"a density over the finger length {L:g} m")
    return grading[0].vertices(n), grading[1].vertices(n)


def _add_object(spec: mujoco.MjSpec, obj: GraspObject, depth: float, settings: SimSettings) -> tuple[str, str]:
    c = obj.shape.centroid
    body = spec.worldbody.add_body(name="object", pos=[float(c[0]), float(c[1]), 0.0])
    # The object moves in the plane (x, y, yaw) and along z; it does not tilt out of the plane:
    # the model is planar and the strips are as wide as the object.
    for name, axis in (("object_x", [1, 0, 0]), ("object_y", [0, 1, 0]), ("object_z", [0, 0, 1])):
        _slide(body, name, axis)
    body.add_joint(name="object_yaw", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    # Locks, off unless used: z while pulling along -x; x, y and yaw hold the object at its placed
    # pose (a fixture, or friction the in-plane model leaves out) when the grip is solved so.
    for joint in ("object_z", *HELD_JOINTS):
        _joint_equality(spec, f"{joint}_lock", joint, settings).active = False
    # Every object meets the rods on their mid-width line z = 0, as the analytic object does: MuJoCo
    # meets a cylinder, an ellipsoid or a mesh with the rod elements' capsules in their mid-plane,
    # a box with the box section's full width (contacts at both edges, z = +-w/2, which hold a
    # twisting strip: the element-D rectangle's fingers then twist 0.57 and move 0.52 of the
    # analytic response along z at 320 elements, 0.99 and 0.98 as a mesh prism; docs/simulation.md).
    # So a rectangle is a mesh prism, as a triangle is.
    kind = obj.shape.kind
    geom = body.add_geom(default=spec.find_default("object"), name="object")
    area = abs(signed_area(obj.shape.outline_local()))
    if kind == "circle":
        geom.type = mujoco.mjtGeom.mjGEOM_CYLINDER
        geom.size = [float(obj.shape.semi_axes[0]), 0.5 * depth, 0.0]
    elif kind == "ellipse":
        # The rod elements meet non-box geoms as capsules in their mid-plane z = 0, where an
        # ellipsoid much deeper than the strip is exactly the ellipse, and smooth (a mesh prism's
        # facets make the contact normals jump). Mass and inertia are those of the prism.
        a, b = obj.shape.semi_axes
        geom.type = mujoco.mjtGeom.mjGEOM_ELLIPSOID
        geom.size = [float(a), float(b), ELLIPSOID_DEPTH * depth]
        ang = float(obj.shape.angle)
        geom.quat = [np.cos(0.5 * ang), 0.0, 0.0, np.sin(0.5 * ang)]
        geom.group = 3
        _prism_inertia(body, obj, depth, area)
        _add_prism(spec, body, obj, depth, "object_visual", contype=0, conaffinity=0, density=0.0)
    else:
        geom.type = mujoco.mjtGeom.mjGEOM_MESH
        geom.meshname = _prism_mesh(spec, obj, depth)
    geom.density = 0.0 if kind == "ellipse" else obj.density
    geom.friction = [obj.friction, 0.005, 0.0001]
    geom.solref = [settings.contact_timeconst, 1.0]
    geom.solimp = settings.solimp
    return body.name, geom.name


def _prism_mesh(spec: mujoco.MjSpec, obj: GraspObject, depth: float) -> str:
    """A convex mesh of the object's cross-section extruded over ``depth`` (m), centred on z = 0."""
    v = obj.shape.outline_local()
    prism = np.concatenate([np.column_stack([v, np.full(len(v), z)]) for z in (-0.5 * depth, 0.5 * depth)])
    spec.add_mesh(name="object_prism", uservert=prism.ravel().tolist())
    return "object_prism"


def _add_prism(spec, body, obj, depth, name, **attrs):
    """A visual-only prism geom of the object (what the camera shows of an ellipsoid collider)."""
    g = body.add_geom(default=spec.find_default("object"), name=name)
    g.type = mujoco.mjtGeom.mjGEOM_MESH
    g.meshname = _prism_mesh(spec, obj, depth)
    for key, value in attrs.items():
        setattr(g, key, value)
    return g


ELLIPSOID_DEPTH = 10.0
"""Semi-axis along z of an elliptic object's ellipsoid, in strip widths: a z-slip of 0.5 mm changes
its mid-plane section of a 10 mm strip by (0.05 / 100)^2 / 2 = 1e-7 of the semi-axes."""


def _prism_inertia(body, obj: GraspObject, depth: float, area: float) -> None:
    """Explicit mass (kg) and inertia (kg m^2) of the object's prism of ``depth`` about its centre."""
    a, b = obj.shape.semi_axes
    mass = obj.density * area * depth
    body.explicitinertial = True
    body.mass = mass
    c, s = np.cos(obj.shape.angle), np.sin(obj.shape.angle)
    ixx_local, iyy_local = mass * (b * b / 4 + depth * depth / 12), mass * (a * a / 4 + depth * depth / 12)
    body.fullinertia = [
        c * c * ixx_local + s * s * iyy_local,
        s * s * ixx_local + c * c * iyy_local,
        mass * (a * a + b * b) / 4,
        0.0,
        0.0,
        c * s * (ixx_local - iyy_local),
    ]


def object_armature(model: mujoco.MjModel, body: str, mass_scale: float) -> np.ndarray:
    """Armature (kg, kg m^2) of the object's joints (x, y, z, yaw) that makes it mass_scale times
    heavier: a light object between mass-scaled fingers chatters from contact to contact (statics
    only; the pull tests take it off to pull the real object)."""
    b = model.body(body).id
    m = model.body_mass[b]
    return (mass_scale - 1.0) * np.array([m, m, m, inertia_about_z(model, b)])


def inertia_about_z(model: mujoco.MjModel, body: int) -> float:
    """Moment of inertia of a body about the world z axis through its centre of mass (kg m^2)."""
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, model.body_iquat[body])
    z_in_principal = R.reshape(3, 3)[2, :]
    return float(np.sum(model.body_inertia[body] * z_in_principal**2))


def _scale_static_parts(spec: mujoco.MjSpec, L: float) -> None:
    k = L / REFERENCE_LENGTH
    for name in ("frame_plate", "drive_plate"):
        g = spec.geom(name)
        g.size = (np.asarray(g.size) * k).tolist()
        g.pos = (np.asarray(g.pos) * k).tolist()
    cam = spec.camera("front")
    cam.pos = (np.asarray(cam.pos) * k).tolist()
    spec.body("drive").pos = [L, 0.0, 0.0]


def apply_reinforcements(model: mujoco.MjModel, rod: FingerRod) -> None:
    """Scale the bending records of the vertices covered by reinforced segments.

    Each bending vertex owns the cell between its edges' midpoints; its stiffness factor is the
    harmonic mean of EI(s)/EI over the cell (the cell's rotation under a uniform moment is exact).
    Checks the record layout against k1 = E I / (l0 + l1) before touching anything."""
    f = rod.placement.finger
    fid = flex_id(model, rod.name)
    adr = int(model.flex_bendingadr[fid])
    count = int(round(model.flex_bending[adr]))
    records = model.flex_bending[adr + 1 : adr + 1 + RECORD * count].reshape(count, RECORD)
    weak = f.youngs_modulus * f.width * f.thickness**3 / 12.0
    s = rod.s
    for r in records:
        if r[3] >= 0:
            raise SimulationError(
                "unexpected hinge-pair bending record",
                f"flex '{rod.name}'",
                "this MuJoCo version lays out mjModel.flex_bending differently; pin mujoco 4.0.x",
            )
        v = int(round(r[1]))
        expected = weak / (s[v + 1] - s[v - 1])
        if abs(r[4] - expected) > 1e-6 * expected:
            raise SimulationError(
                "bending record does not match E I / (l0 + l1)",
                f"flex '{rod.name}' vertex {v}",
                "this MuJoCo version stores rod stiffness differently; pin mujoco 4.0.x",
                float(r[4]),
            )
    if not f.reinforcements:
        return
    for j in range(count):
        v = int(round(records[j, 1]))
        lo = 0.5 * (s[v - 1] + s[v])
        hi = 0.5 * (s[v] + s[v + 1])
        factor = f.cell_stiffness(lo, hi) / f.EI
        base = adr + 1 + RECORD * j
        for k in (4, 5, 8):
            model.flex_bending[base + k] *= factor


def build_model(
    config: GripperConfig,
    obj: GraspObject | None = None,
    settings: SimSettings = SimSettings(),
    grading: tuple[MeshGrading, MeshGrading] | None = None,
) -> GripperModel:
    """The simulated gripper of ``config`` (SI units) holding ``obj`` (None: the load condition).
    With ``settings.mesh == "graded"`` the fingers' vertices follow ``grading`` (upper, lower;
    ``sim.mesh.grip_grading`` of the analytic grip), by default the load condition's curvature at
    ``config.stroke`` (``load_condition_grading``)."""
    if not isinstance(config, GripperConfig):
        raise ParameterError("config", config, "a GripperConfig")
    if obj is not None and not isinstance(obj, GraspObject):
        raise ParameterError("obj", obj, "a GraspObject or None")
    if not isinstance(settings, SimSettings):
        raise ParameterError("settings", settings, "a SimSettings")
    upper_p, lower_p = placements(config)
    check_strip(upper_p.finger, "finger")
    check_strip(lower_p.finger, "lower.finger")
    if abs(lower_p.finger.length - upper_p.finger.length) > 1e-12 * upper_p.finger.length:
        raise ParameterError(
            "lower.finger.length",
            lower_p.finger.length,
            f"= finger.length {upper_p.finger.length:g} (both fingers span the same supports)",
        )
    from .cable import add_cable_finger, apply_armature, check_backend, check_plugin

    check_backend(settings.fingers)
    spec = mujoco.MjSpec.from_file(str(scene_path()))
    spec.option.timestep = settings.timestep
    L = config.finger.length
    _scale_static_parts(spec, L)
    rods: tuple
    if settings.fingers == "cable":
        if grading is not None:
            raise ParameterError("grading", "given", "None for cable fingers (their bodies are equal)")
        # Euler: the plugin's torques are explicit under every integrator, and Euler lets the
        # cable's drag use the mass matrix of the step it acts in (mj_step1 / mj_step2, sim.runtime).
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
        rods = tuple(add_cable_finger(spec, p, settings) for p in (upper_p, lower_p))
    else:
        vertices = finger_vertices(config, settings, grading)
        rods = tuple(_add_finger(spec, p, settings, v) for p, v in zip((upper_p, lower_p), vertices))
    body = geom = None
    if obj is not None:
        body, geom = _add_object(spec, obj, obj.depth or config.finger.width, settings)
    try:
        model = spec.compile()
    except ValueError as exc:
        raise SimulationError("the generated model does not compile", "MjSpec.compile", str(exc)) from None
    if settings.fingers == "cable":
        check_plugin(model, rods)
        apply_armature(model, rods, settings)
        mujoco.mj_setConst(model, mujoco.MjData(model))
    else:
        for rod in rods:
            apply_reinforcements(model, rod)
    if body is not None:
        start = int(model.jnt_dofadr[model.joint("object_x").id])
        model.dof_armature[start : start + 4] = object_armature(model, body, settings.object_mass_scale)
        # Recompute the constraint weights (dof_invweight0 and friends) for the heavier object.
        bending = model.flex_bending.copy()
        mujoco.mj_setConst(model, mujoco.MjData(model))
        if settings.fingers == "flex" and not np.array_equal(bending, model.flex_bending):
            raise SimulationError(
                "mj_setConst changed the rod bending records",
                "mjModel.flex_bending",
                "this MuJoCo version recomputes them; pin mujoco 4.0.x",
            )
    return GripperModel(config, obj, settings, spec, model, rods, body, geom)
