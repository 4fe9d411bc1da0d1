"""Cable fingers: the second discretisation of the simulated gripper, on MuJoCo 3.17's
``mujoco.elasticity.cable`` plugin (``SimSettings(fingers="cable")``).

MuJoCo 4.0 removed the plugin (and ``composite``; "superseded by 1D flexcomp with elasticity"),
and its flex rods with a box section and twist came in 4.0: so the flex fingers need mujoco >= 4
and the cable fingers mujoco 3.17, one codebase run in two environments (docs/cable.md).

A cable finger is a chain of ``elements + 1`` rigid bodies on ball joints, built like the flex
finger's vertices: the joints sit at the cell centres ``s_j = (j - 1/2) h`` (``h = L / elements``,
j = 1..elements), so that the first body, from -h/2 to h/2, is the clamped end edge centred on the
base support and the last, from L - h/2 to L + h/2, the one welded to the drive; every joint owns
the cell between its bodies' midpoints. The plugin's torque at joint j is
``-E I (omega - omega0) / l`` with l the distance between the bodies' origins (h) and omega the
joint's rotation vector (``flat``: the straight chain is stress-free), so the discrete curvature is
the joint's turn over h, as in the flex rod. The plugin takes E (``bend``), G (``twist``) and the
section from each body's first geom, a box of half sizes (h/2, t/2, w/2): I_z = w t^3 / 12 about
the strip's weak axis. A reinforced cell's factor k (``Finger.cell_stiffness``, the harmonic mean
over the cell) is given to its body as a stiffness box k^(1/4) times as thick and as wide: I_z
(w t^3), I_y (t w^3) and the plugin's torsion constant (homogeneous of degree 4 in the half sizes)
all scale by k, as the flex rod scales all of its bending and twist records. That box is the body's
first geom and collides with nothing; the body's second geom, a capsule of radius t/2 along the
body's axis, is the finger's surface (a flex rod's elements collide as the same capsules).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from ..analytic.errors import ParameterError
from .errors import SimulationError
from .model import Placement, add_base_equalities, add_base_support
from .settings import SimSettings

CABLE_PLUGIN = "mujoco.elasticity.cable"
CABLE_MUJOCO = "3.17"
"""The MuJoCo release whose elasticity plugin library holds CABLE_PLUGIN (the last one that has it)."""
CABLE_INSTALL = 'pip install ".[test]" "mujoco==3.17.0"'
ARMATURE = 4.0
"""Each ball joint's armature about each of its axes is this times the plugin's stiffness about that
axis over h, times dt^2 (kg m^2; ``apply_armature``): the plugin's torques are explicit, and a
joint's own inertia falls as h^3 while its stiffness grows as 1 / h, so without it the chain blew up
at 80 segments and dt = 1 ms in the plane, and at 40 out of it (the strip's strong axis is
(w / t)^2 = 1100 times stiffer) once a contact stirred z. With it no joint's own frequency exceeds
1 / (sqrt(ARMATURE) dt); at 1 the coupled modes still could: the fig. 5.8 triangle's reinforced
Model 1 finger grew a twist from round-off, threefold a step, after the placement's contacts
let go; at 4 it stays at 1e-21 m. Like ``mass_scale`` it changes the dynamics, not the equilibrium
measured."""
POISSON = 0.3
"""The strip's Poisson ratio: the twist modulus G = E / (2 (1 + nu)) (the flex rods take the same)."""


def mujoco_major() -> int:
    """The major version of the MuJoCo in use."""
    return int(str(mujoco.__version__).split(".")[0])


def check_backend(fingers: str) -> None:
    """Refuse a finger model this MuJoCo cannot build, naming the version it needs."""
    version = str(mujoco.__version__)
    if fingers == "cable" and mujoco_major() >= 4:
        raise ParameterError(
            "fingers",
            "cable",
            f"mujoco {CABLE_MUJOCO} (this is mujoco {version}: 4.0 removed the {CABLE_PLUGIN} plugin); "
            f"in a second environment: {CABLE_INSTALL}",
        )
    if fingers == "flex" and mujoco_major() < 4:
        raise ParameterError(
            "fingers",
            "flex",
            f"mujoco >= 4.0 (this is mujoco {version}: box-section, twisting flex rods came in 4.0); "
            'with this one use fingers="cable"',
        )


@dataclass
class CableRod:
    """One simulated cable finger, by name. ``bodies``: the chain from the base clamp body to the
    drive body (elements + 1); ``joints``: the ball joints of bodies 1..elements; ``s``: the
    reference arc length of each joint (m); ``surfaces``: the capsule geom of each body."""

    placement: Placement
    bodies: list[str]
    joints: list[str]
    s: np.ndarray
    surfaces: list[str]
    drive_weld: str
    base_support: str
    base_mount_joint: str
    base_angle_joint: str
    base_y_eq: str
    base_angle_eq: str | None

    @property
    def name(self) -> str:
        return self.placement.side

    @property
    def segment(self) -> float:
        """Length of every body (m)."""
        return float(self.s[1] - self.s[0])

    def node_s(self) -> np.ndarray:
        """Arc lengths of the centreline's nodes: the base support, the joints, the drive support."""
        return np.concatenate([[0.0], self.s, [self.placement.finger.length]])


def add_cable_finger(spec: mujoco.MjSpec, p: Placement, settings: SimSettings) -> CableRod:
    """The cable of one finger on the supports of ``p`` (the flex finger's mount, base hinge and
    drive: ``sim.model.add_base_support``), with ``settings.elements`` uniform cells."""
    f = p.finger
    L, t, w = f.length, f.thickness, f.width
    n = settings.elements
    h = L / n
    name = p.side
    spec.activate_plugin(CABLE_PLUGIN)
    plugin = spec.add_plugin(name=f"{name}_cable", plugin_name=CABLE_PLUGIN, active=True)
    G = f.youngs_modulus / (2.0 * (1.0 + POISSON))
    plugin.config = {"bend": repr(float(f.youngs_modulus)), "twist": repr(float(G)), "flat": "true", "vmax": "0"}
    mass = f.density * w * t * h * settings.mass_scale
    support = add_base_support(spec, p, h, mass)
    turn = [1.0, 0.0, 0.0, 0.0] if p.direction > 0 else [0.0, 0.0, 0.0, 1.0]  # the chain runs along +x or -x
    bodies, joints, surfaces = [], [], []
    parent, pos = support, [p.direction * -0.5 * h, 0.0, 0.0]
    for j in range(n + 1):
        b = parent.add_body(name=f"{name}_{j}", pos=pos)
        if j == 0:
            b.quat = turn
        else:
            joints.append(f"{name}_joint_{j}")
            b.add_joint(name=joints[-1], type=mujoco.mjtJoint.mjJNT_BALL)
        k = f.cell_stiffness(max(0.0, (j - 1) * h), min(L, j * h)) / f.EI if j else 1.0
        stiff = b.add_geom(name=f"{name}_stiffness_{j}", type=mujoco.mjtGeom.mjGEOM_BOX)
        stiff.size = [0.5 * h, 0.5 * t * k**0.25, 0.5 * w * k**0.25]
        stiff.pos = [0.5 * h, 0.0, 0.0]
        stiff.contype = stiff.conaffinity = 0
        stiff.group = 5
        stiff.density = 0.0
        surf = b.add_geom(name=f"{name}_surface_{j}", type=mujoco.mjtGeom.mjGEOM_CAPSULE)
        surf.fromto = [0.0, 0.0, 0.0, h, 0.0, 0.0]
        surf.size = [0.5 * t, 0.0, 0.0]
        surf.contype, surf.conaffinity, surf.condim = 1, 0, 3
        surf.density = 0.0
        surf.solref = [settings.contact_timeconst, 1.0]
        surf.solimp = settings.solimp
        surf.material = "finger"
        surfaces.append(surf.name)
        b.explicitinertial = True
        b.mass = mass
        b.ipos = [0.5 * h, 0.0, 0.0]
        b.inertia = [mass * (t * t + w * w) / 12.0, mass * (h * h + w * w) / 12.0, mass * (h * h + t * t) / 12.0]
        b.plugin.plugin_name = CABLE_PLUGIN
        b.plugin.name = plugin.name
        b.plugin.active = True
        bodies.append(b.name)
        parent, pos = b, [h, 0.0, 0.0]
    weld = spec.add_equality(
        type=mujoco.mjtEq.mjEQ_WELD, name=f"{name}_drive", name1=bodies[-1], name2=p.drive_carriage
    )
    weld.objtype = mujoco.mjtObj.mjOBJ_BODY
    # anchor: the carriage's origin (the drive support); relative pose: a zero quaternion, so that
    # the compiler takes the straight reference's (stroke 0); torque scale 1.
    weld.data[:11] = [0.0] * 10 + [1.0]
    weld.solref = [settings.constraint_timeconst, 1.0]
    weld.solimp = settings.solimp
    angle_eq = add_base_equalities(spec, p, settings)
    s = (np.arange(1, n + 1) - 0.5) * h
    return CableRod(
        p,
        bodies,
        joints,
        s,
        surfaces,
        weld.name,
        support.name,
        f"{name}_base_y",
        f"{name}_base_angle",
        f"{name}_base_y",
        angle_eq,
    )


def check_plugin(model: mujoco.MjModel, rods) -> None:
    """The compiled model has one cable plugin instance per finger on all of its bodies."""
    for rod in rods:
        ids = [model.body(b).id for b in rod.bodies]
        instances = {int(model.body_plugin[i]) for i in ids}
        if len(instances) != 1 or -1 in instances or np.any(np.diff(ids) != 1):
            raise SimulationError(
                f"the {rod.name} cable's bodies are not one plugin instance in a row",
                f"plugin '{rod.name}_cable'",
                f"build the cable on mujoco {CABLE_MUJOCO}",
            )


def plugin_stiffness(model: mujoco.MjModel, body: int, E: float, G: float) -> np.ndarray:
    """What the cable plugin computes for a body from its first geom (a box of half sizes (l, a, b)):
    (G J, E I_y, E I_z) about the body's x, y and z axes (N m^2)."""
    g = int(model.body_geomadr[body])
    a, b = float(model.geom_size[g, 1]), float(model.geom_size[g, 2])
    big, small = max(a, b), min(a, b)
    J = big * small**3 * (16.0 / 3.0 - 3.36 * small / big * (1.0 - small**4 / big**4 / 12.0))
    return np.array([J * G, (2 * b) ** 3 * 2 * a / 12.0 * E, (2 * a) ** 3 * 2 * b / 12.0 * E])


def apply_armature(model: mujoco.MjModel, rods, settings: SimSettings) -> None:
    """Each ball joint's armature about each axis: ARMATURE (stiffness / h) dt^2."""
    for rod in rods:
        f = rod.placement.finger
        G = f.youngs_modulus / (2.0 * (1.0 + POISSON))
        for j in rod.joints:
            jid = model.joint(j).id
            k = plugin_stiffness(model, int(model.jnt_bodyid[jid]), f.youngs_modulus, G) / rod.segment
            adr = int(model.jnt_dofadr[jid])
            model.dof_armature[adr : adr + 3] = ARMATURE * k * settings.timestep**2
