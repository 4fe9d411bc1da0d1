"""The quasi-static protocol and what the simulation measures.

``simulate_grip(config, obj=None, ...)``: start from the analytic load condition at a smaller stroke,
ramp the drive, let the gripper settle (kinetic energy removed by a drag that vanishes at rest),
measure. With an object: ramp to a stroke at which the object is clear of both fingers, place it
at its pose, ramp to the grip stroke ``d + preload``, settle, measure the grip, then run the two pull
tests from that state (out-of-plane along z, axial along -x).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import mujoco
import numpy as np

from ..analytic.contact import (
    Surface,
    finger_surfaces,
    inside_polygon,
    measure_contact,
    trim_at_crossings,
    zone_polygon,
)
from ..analytic.errors import ConvergenceError, ParameterError, require_finite
from ..analytic.gripper import GripperConfig, bend_lines
from .errors import SimulationError
from .model import HELD_JOINTS, FingerRod, GripperModel, build_model, inertia_about_z
from .named import Named, flex_id
from .objects import GraspObject
from .settings import SimSettings

WARNINGS = {int(getattr(mujoco.mjtWarning, n)): n for n in mujoco.mjtWarning.__members__ if n != "mjNWARNING"}


@dataclass
class Contacts:
    """Every finger-object contact: ``finger`` 0 upper / 1 lower, ``s`` arc length on that finger (m),
    ``point`` (K, 3) (m), ``normal`` (K, 3) unit normal from the finger to the object,
    ``normal_force`` and ``friction_force`` (K,) (N, from mj_contactForce), ``depth`` (K,) penetration (m)."""

    finger: np.ndarray
    s: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    normal_force: np.ndarray
    friction_force: np.ndarray
    depth: np.ndarray

    @classmethod
    def empty(cls) -> "Contacts":
        z = np.zeros(0)
        return cls(np.zeros(0, dtype=int), z, np.zeros((0, 3)), np.zeros((0, 3)), z, z, z)

    def __len__(self) -> int:
        return len(self.s)

    def to_dict(self) -> dict:
        return {k: getattr(self, k).tolist() for k in ("finger", "s", "point", "normal", "normal_force",
                                                         "friction_force", "depth")}


@dataclass
class PullTest:
    """A pull test: ``force`` (N) against ``displacement`` of the object (m) at ``time`` (s simulated);
    ``value``: the reported force (N; F_z: the mean sliding force, F_x: the peak); ``criterion``: how
    it was found; ``rate``: N/s or m/s of the ramp; ``left_grip``: the object slid (z) or came out (x).
    z pull only: ``normal_force``, the total contact normal force (N) at each sample, and
    ``normal_force_at_value``, that force where ``value`` was read (its mean over the sliding
    window, or at the largest force before a slip): friction pulls the fingers along z with the
    object, which changes N, so value / (mu normal_force_at_value) checks Coulomb's law apart from that."""

    direction: str
    time: np.ndarray
    force: np.ndarray
    displacement: np.ndarray
    value: float
    criterion: str
    rate: float
    left_grip: bool
    normal_force: np.ndarray | None = None
    normal_force_at_value: float | None = None

    def to_dict(self) -> dict:
        return {"direction": self.direction, "value": self.value, "criterion": self.criterion, "rate": self.rate,
                "left_grip": self.left_grip, "normal_force_at_value": self.normal_force_at_value,
                "time": self.time.tolist(), "force": self.force.tolist(), "displacement": self.displacement.tolist(),
                "normal_force": None if self.normal_force is None else self.normal_force.tolist()}


@dataclass
class GripResult:
    """What one simulated run measured (SI: m, N, rad, s).

    centerlines: (upper, lower) (N, 2) centreline points at ``arc_lengths`` (s from 0 at the base to L
    at the drive, the support points included). drive_force: x force the drive carriage exerts on the
    fingers (negative: pushing towards the base). stroke: the drive's actual stroke. contacts: every
    finger-object contact. contact_length / contact_lengths / contact_intervals: the geometric
    contact of the simulated surfaces (centreline offset by t/2, interpolated between vertices)
    within ``delta_c`` of the object at its simulated pose. contact_extent: per finger, the arc-length
    extent of the force-carrying contacts. normal_force_total: sum of the contact normal forces.
    holding_force_z: the z pull's mean sliding force (the largest force, a lower bound, when
    pull_z.left_grip is False: it did not slide in time); pullout_force_x: the -x pull's peak (None
    without an object or when not run).
    object_pose: (x, y, angle) of the object's centre (None without one). holder_force: (Fx, Fy, Mz)
    (N, N m about the object's centre) that the locks exert on an object whose pose is held
    (None when it is free). diagnostics: constraint
    errors, penetration, settling, wall time and real-time factor.
    """

    config: GripperConfig
    settings: SimSettings
    preload: float
    stroke: float
    centerlines: tuple[np.ndarray, np.ndarray]
    arc_lengths: tuple[np.ndarray, np.ndarray]
    drive_force: float
    contacts: Contacts
    contact_length: float = 0.0
    contact_lengths: tuple[float, float] = (0.0, 0.0)
    contact_intervals: tuple[list, list] = ([], [])
    contact_extent: tuple[float, float] = (0.0, 0.0)
    normal_force_total: float = 0.0
    holding_force_z: float | None = None
    pullout_force_x: float | None = None
    pull_z: PullTest | None = None
    pull_x: PullTest | None = None
    object_pose: tuple[float, float, float] | None = None
    holder_force: tuple[float, float, float] | None = None
    delta_c: float = 0.0
    diagnostics: dict = field(default_factory=dict)

    def summary(self) -> dict:
        """The scalar results (JSON-ready)."""
        return {
            "stroke": self.stroke, "preload": self.preload, "drive_force": self.drive_force,
            "contact_length": self.contact_length, "contact_lengths": list(self.contact_lengths),
            "contact_extent": list(self.contact_extent), "normal_force_total": self.normal_force_total,
            "holding_force_z": self.holding_force_z, "pullout_force_x": self.pullout_force_x,
            "object_pose": None if self.object_pose is None else list(self.object_pose),
            "holder_force": None if self.holder_force is None else list(self.holder_force),
            "contacts": len(self.contacts), "delta_c": self.delta_c, "diagnostics": self.diagnostics,
        }


def smallest_stroke(config: GripperConfig) -> float:
    """The least stroke at which both fingers fit between their supports (m)."""
    L = config.finger.length
    y = max(config.y0, config.lower.y0 if config.lower is not None else 0.0)
    return L - math.sqrt(max(L * L - y * y, 0.0))


class GripperSim:
    """A running simulation of a GripperModel: state, the protocol's phases and the checks."""

    def __init__(self, gm: GripperModel, progress=None):
        self.gm = gm
        self.m = gm.model
        self.d = mujoco.MjData(self.m)
        self.named = Named(self.m, self.d)
        self.settings = gm.settings
        self.L = gm.length
        self.progress = progress
        self.steps = 0
        self.wall = 0.0
        self._build_drag()
        self.frames = None

    def _build_drag(self):
        m, g = self.m, self.settings.drag
        mass = np.zeros(m.nv)
        for rod in self.gm.fingers:
            for i in rod.free_vertices:
                dofs = self.named.body_dofs(f"{rod.name}_{i}")
                mass[dofs] = m.body_mass[m.body(f"{rod.name}_{i}").id]
            for j in rod.twist_joints:
                b = m.jnt_bodyid[m.joint(j).id]
                mass[self.named.dof_adr(j)] = m.body_inertia[b][0]
            if rod.base_angle_eq is None:
                b = m.body(rod.base_support).id
                mass[self.named.dof_adr(rod.base_angle_joint)] = m.body_inertia[b][2]
        self.finger_drag = g * mass
        self.object_drag = np.zeros(m.nv)
        self.object_dofs = np.arange(0)
        if self.gm.object_body is not None:
            self.object_dofs = self.named.body_dofs(self.gm.object_body)
            b = m.body(self.gm.object_body).id
            arm = m.dof_armature[self.object_dofs]
            own = np.array([m.body_mass[b]] * 3 + [inertia_about_z(m, b)])
            self.object_drag[self.object_dofs] = g * (own + arm)
        self.drag = self.finger_drag.copy()
        self.held = False

    # -- state -------------------------------------------------------------------------------
    def start_from(self, config: GripperConfig, stroke: float) -> None:
        """Set the fingers onto the analytic load condition at ``stroke`` (m), at rest."""
        upper, lower = bend_lines(config.with_stroke(stroke))
        nm = self.named
        mujoco.mj_resetData(self.m, self.d)
        for rod, bend in zip(self.gm.fingers, (upper, lower)):
            p = rod.placement
            ref = rod.reference_xy()
            st = bend.at(np.clip(rod.s, 0.0, self.L))
            for i in rod.free_vertices:
                dofs = nm.body_dofs(f"{rod.name}_{i}")
                q0 = self.m.jnt_qposadr[self.m.dof_jntid[dofs[0]]]
                self.d.qpos[q0: q0 + 3] = [st.x[i] - ref[i, 0], st.y[i] - ref[i, 1], 0.0]
            nm.set_qpos(rod.base_mount_joint, p.y0)
            nm.set_target(rod.base_y_eq, p.y0)
            if rod.base_angle_eq is not None:
                nm.set_qpos(rod.base_angle_joint, p.base_angle)
                nm.set_target(rod.base_angle_eq, p.base_angle)
            else:
                turn = 0.0 if p.direction > 0 else math.pi
                nm.set_qpos(rod.base_angle_joint, _wrap(float(bend.at(0.0).theta) - turn))
        nm.set_qpos("drive_x", -stroke)
        nm.set_target("drive", -stroke)
        if self.gm.object_body is not None:
            self.set_object_contact(False)
            for j in ("object_x", "object_y", "object_z", "object_yaw"):
                nm.set_qpos(j, 0.0)
        mujoco.mj_forward(self.m, self.d)

    def hold_object(self, on: bool) -> None:
        """Lock (or free) the object's x, y and yaw at their current values."""
        self.held = on
        for j in HELD_JOINTS:
            self.named.set_target(f"{j}_lock", self.named.qpos(j))
            self.d.eq_active[self.named.eq_id(f"{j}_lock")] = int(on)

    def set_object_contact(self, on: bool) -> None:
        self.m.geom_conaffinity[self.m.geom(self.gm.object_geom).id] = 1 if on else 0

    def set_friction(self, on: bool) -> None:
        """Finger-object Coulomb friction on (the object's mu) or off (the in-plane grip settles
        frictionless: regularised friction never holds a tangential load, the object would creep)."""
        mu = self.gm.obj.friction if on else 0.0
        self.m.geom_friction[self.m.geom(self.gm.object_geom).id, 0] = mu
        for rod in self.gm.fingers:
            self.m.flex_friction[flex_id(self.m, rod.name), 0] = mu

    def snapshot(self) -> np.ndarray:
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        state = np.empty(mujoco.mj_stateSize(self.m, spec))
        mujoco.mj_getState(self.m, self.d, state, spec)
        return state

    def restore(self, state: np.ndarray) -> None:
        mujoco.mj_setState(self.m, self.d, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        self.d.xfrc_applied[:] = 0.0
        mujoco.mj_forward(self.m, self.d)

    # -- stepping ------------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        t0 = time.perf_counter()
        d = self.d
        for _ in range(n):
            d.qfrc_applied[:] = -self.drag * d.qvel
            mujoco.mj_step(self.m, d)
        self.steps += n
        self.wall += time.perf_counter() - t0
        if self.frames is not None:
            self.frames.maybe_capture(self)

    def check_warnings(self, phase: str) -> None:
        for k, name in WARNINGS.items():
            if self.d.warning[k].number > 0:
                raise SimulationError(
                    f"MuJoCo warning {name} during {phase}",
                    f"step {self.steps}",
                    _WARNING_ADVICE.get(name, "reduce the timestep or the load rate"),
                    float(self.d.warning[k].lastinfo),
                )
        if not np.all(np.isfinite(self.d.qpos)) or not np.all(np.isfinite(self.d.qvel)):
            raise SimulationError(
                f"non-finite state during {phase}", f"step {self.steps}", "reduce the timestep or raise mass_scale"
            )

    def ramp_drive(self, stroke_to: float, duration: float, phase: str) -> None:
        """Move the drive target smoothly (C1 ramp) to ``stroke_to`` over ``duration`` seconds."""
        nm = self.named
        start = -nm.target("drive")
        steps = max(1, int(round(duration / self.m.opt.timestep)))
        chunk = max(1, steps // 20)
        for k in range(1, steps + 1):
            u = k / steps
            u = u * u * (3.0 - 2.0 * u)
            nm.set_target("drive", -(start + (stroke_to - start) * u))
            self.step()
            if k % chunk == 0:
                self.check_warnings(phase)
                self._report(phase, k / steps)
        self.check_warnings(phase)

    def positions(self) -> np.ndarray:
        """World positions of every finger vertex and of the object's centre (m), stacked."""
        p = self.d.flexvert_xpos
        if self.gm.object_body is not None:
            p = np.vstack([p, self.d.xpos[self.m.body(self.gm.object_body).id]])
        return p.copy()

    def settle(self, phase: str) -> float:
        """Step until no vertex and not the object moved faster than settle_speed_L * L on average
        over a window of settle_steps steps; the simulated time it took (s). Speeds come from
        positions over the window: a barely touching light object chatters by ~1e-8 m from step to
        step without going anywhere, and the discrete integrator's qvel of a body held by
        contacts can carry an offset that never moves it."""
        s = self.settings
        limit = s.settle_speed_L * self.L
        window = s.settle_steps
        t0 = self.d.time
        max_steps = int(round(s.settle_time_limit / self.m.opt.timestep))
        previous = self.positions()
        speed, where = np.inf, 0
        for k in range(1, max_steps + 1):
            self.step()
            if k % window:
                continue
            now = self.positions()
            moved = np.max(np.abs(now - previous), axis=1)
            previous = now
            where = int(np.argmax(moved))
            speed = float(moved[where]) / (window * self.m.opt.timestep)
            if k % (4 * window) == 0:
                self.check_warnings(phase)
                self._report(phase, k / max_steps)
            if speed < limit:
                self.check_warnings(phase)
                return self.d.time - t0
        raise SimulationError(
            f"not settled after {s.settle_time_limit:g} s simulated during {phase}",
            self._point_name(where),
            "raise settle_time_limit or drag, or loosen settle_speed_L",
            speed,
        )

    def _point_name(self, index: int) -> str:
        """The finger vertex or the object that row ``index`` of ``positions`` belongs to."""
        for rod in self.gm.fingers:
            fid = flex_id(self.m, rod.name)
            adr, num = int(self.m.flex_vertadr[fid]), int(self.m.flex_vertnum[fid])
            if adr <= index < adr + num:
                return f"{rod.name} finger vertex {index - adr} (s = {rod.s[index - adr]:.4g} m)"
        return f"body '{self.gm.object_body}'"

    def timing(self) -> dict:
        """Steps taken, wall time spent stepping (s), simulated time (s) and their ratio."""
        simulated = self.steps * self.m.opt.timestep
        return {
            "steps": self.steps,
            "wall_time": self.wall,
            "simulated_time": simulated,
            "real_time_factor": simulated / max(self.wall, 1e-12),
        }

    def _report(self, phase, fraction):
        if self.progress is not None:
            self.progress(phase, fraction)

    # -- checks and measurements ---------------------------------------------------------------
    def check_constraints(self, phase: str) -> dict:
        """Edge stretch, support and drive errors; raises SimulationError past the settings' limits."""
        s, nm = self.settings, self.named
        out = {}
        for rod in self.gm.fingers:
            strain = nm.flex_edge_strain(rod.name)
            k = int(np.argmax(np.abs(strain)))
            out[f"{rod.name}_edge_strain"] = float(abs(strain[k]))
            if abs(strain[k]) > s.max_edge_strain:
                raise SimulationError(
                    f"edge {k} of the {rod.name} finger stretched by {strain[k]:.2e} during {phase}",
                    f"equality '{rod.name}_edges'",
                    "raise mass_scale or lower constraint_timeconst",
                    float(strain[k]),
                )
            joints = [(rod.base_y_eq, rod.base_mount_joint, self.L)]
            if rod.base_angle_eq is not None:
                joints.append((rod.base_angle_eq, rod.base_angle_joint, 1.0))
            for eq, joint, scale in joints:
                err = abs(nm.qpos(joint) - nm.target(eq)) / scale
                out[f"{eq}_error"] = err
                if err > s.max_support_error_L:
                    raise SimulationError(
                        f"support off its target by {err:.2e} (L or rad) during {phase}",
                        f"equality '{eq}'",
                        "raise mass_scale or lower constraint_timeconst",
                        err,
                    )
        err = abs(nm.qpos("drive_x") - nm.target("drive")) / self.L
        out["drive_error"] = err
        if err > s.max_support_error_L:
            raise SimulationError(
                f"drive off its target by {err:.2e} L during {phase}",
                "equality 'drive'",
                "lower constraint_timeconst or raise the carriage mass",
                err,
            )
        return out

    def check_branch(self, phase: str) -> None:
        for rod in self.gm.fingers:
            p = rod.placement
            pts, _ = self.centerline(rod)
            chord = pts[-1] - pts[0]
            rel = pts - pts[0]
            side = (chord[0] * rel[:, 1] - chord[1] * rel[:, 0]) / np.hypot(*chord)
            bow = float(np.mean(side)) * (1.0 if p.direction > 0 else -1.0)
            if bow * p.bow < 0:
                raise SimulationError(
                    f"the {rod.name} finger buckled onto the other branch during {phase}",
                    f"flex '{rod.name}'",
                    "raise start_fraction (start closer to the target stroke)",
                )

    def centerline(self, rod: FingerRod) -> tuple[np.ndarray, np.ndarray]:
        """(N, 2) centreline from the support point at s = 0 through the bending vertices to s = L."""
        v = self.named.flex_vertices(rod.name)[:, :2]
        pts = np.vstack([0.5 * (v[0] + v[1]), v[1:-1], 0.5 * (v[-2] + v[-1])])
        s = np.concatenate([[0.0], rod.s[1:-1], [self.L]])
        return pts, s

    def object_pose(self) -> tuple[float, float, float]:
        """(x, y) of the object's centre (m) and its rotation from the placed pose (rad)."""
        c, nm = self.gm.obj.center, self.named
        return float(c[0] + nm.qpos("object_x")), float(c[1] + nm.qpos("object_y")), nm.qpos("object_yaw")

    def touching(self) -> bool:
        """Whether any finger touches the object (a contact at or below zero distance)."""
        if self.gm.object_geom is None:
            return False
        og = self.m.geom(self.gm.object_geom).id
        c = self.d.contact
        if self.d.ncon == 0:
            return False
        return bool(np.any(((c.geom[:, 0] == og) | (c.geom[:, 1] == og)) & (c.dist <= 0.0)))

    def normal_force_total(self) -> float:
        """Sum of the finger-object contact normal forces now (N); what ``contacts()`` sums, cheaper."""
        if self.gm.object_geom is None or self.d.ncon == 0:
            return 0.0
        og = self.m.geom(self.gm.object_geom).id
        c = self.d.contact
        f6, total = np.zeros(6), 0.0
        for i in np.flatnonzero(((c.geom[:, 0] == og) | (c.geom[:, 1] == og)) & (np.max(c.flex, axis=1) >= 0)):
            mujoco.mj_contactForce(self.m, self.d, int(i), f6)
            total += f6[0]
        return float(total)

    def contacts(self) -> Contacts:
        m, d = self.m, self.d
        if self.gm.object_geom is None:
            return Contacts.empty()
        og = m.geom(self.gm.object_geom).id
        flex_ids = {flex_id(m, rod.name): k for k, rod in enumerate(self.gm.fingers)}
        rows = []
        f6 = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            if og not in (c.geom[0], c.geom[1]):
                continue
            side = 0 if c.flex[0] >= 0 else 1
            fid = int(c.flex[side])
            if fid not in flex_ids:
                continue
            k = flex_ids[fid]
            rod = self.gm.fingers[k]
            mujoco.mj_contactForce(m, d, i, f6)
            normal = np.array(c.frame[:3]) * (1.0 if side == 0 else -1.0)
            e = int(c.elem[side])
            v = self.named.flex_vertices(rod.name)
            a, b = v[e], v[e + 1]
            u = float(np.clip(np.dot(c.pos - a, b - a) / max(np.dot(b - a, b - a), 1e-300), 0.0, 1.0))
            s = float(np.clip(rod.s[e] + u * (rod.s[e + 1] - rod.s[e]), 0.0, self.L))
            rows.append((k, s, np.array(c.pos), normal, f6[0], math.hypot(f6[1], f6[2]), max(-c.dist, 0.0)))
        if not rows:
            return Contacts.empty()
        cols = list(zip(*rows))
        return Contacts(
            np.array(cols[0], dtype=int),
            np.array(cols[1]),
            np.array(cols[2]),
            np.array(cols[3]),
            np.array(cols[4]),
            np.array(cols[5]),
            np.array(cols[6]),
        )

    def surfaces(self) -> tuple[Surface, Surface]:
        (pu, su), (pl, sl) = (self.centerline(r) for r in self.gm.fingers)
        t_u = self.gm.fingers[0].placement.finger.thickness
        t_l = self.gm.fingers[1].placement.finger.thickness
        return trim_at_crossings(
            Surface.from_centerline(pu, su, pl, t_u, name="upper"),
            Surface.from_centerline(pl, sl, pu, t_l, name="lower"),
        )

    def drive_force(self) -> float:
        return float(np.sum(self.named.eq_force("drive")))


_WARNING_ADVICE = {
    "mjWARN_BADQACC": "the accelerations blew up: reduce the timestep or raise mass_scale",
    "mjWARN_CNSTRFULL": "too many constraints for the arena: raise memory in models/leafgrip.xml",
    "mjWARN_CONTACTFULL": "too many contacts for the arena: raise memory in models/leafgrip.xml",
    "mjWARN_INERTIA": "a body has a degenerate inertia: check the object's size and density",
}


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def clear_stroke(config: GripperConfig, obj: GraspObject, margin: float) -> float | None:
    """A stroke within 0.2 L of ``config.stroke`` at which ``obj`` lies inside the gripping zone and
    both finger surfaces clear it by at least ``margin`` (m), the nearest found; None when there is
    none (an ideal object that touches a finger in two places is pinched at every other stroke)."""
    L = config.finger.length
    d_min = smallest_stroke(config)
    step = 0.0025 * L
    for k in range(1, 81):
        for sign in (+1, -1):
            d = config.stroke + sign * k * step
            if not d_min + 1e-3 * L < d < 0.9 * L:
                continue
            try:
                upper, lower = bend_lines(config.with_stroke(d))
                su, sl = finger_surfaces(upper, lower)
            except (ConvergenceError, ParameterError):
                continue
            cm = measure_contact(obj.shape, su, sl, delta_c=margin, length_scale=L)
            if cm.min_clearance < margin:
                continue
            if np.all(inside_polygon(obj.outline_local() + obj.center, zone_polygon(su, sl))):
                return d
    return None


def placement_overlap(config: GripperConfig, obj: GraspObject, stroke: float) -> tuple[float, str, bool]:
    """How the object at its pose meets the analytic fingers of ``config`` at ``stroke`` (m), with
    no force between them: (deepest overlap (m, 0 when clear), the finger it overlaps, whether its
    centre lies inside the gripping zone)."""
    upper, lower = bend_lines(config.with_stroke(stroke))
    su, sl = finger_surfaces(upper, lower)
    cm = measure_contact(obj.shape, su, sl, length_scale=config.finger.length)
    k = int(np.argmin([c.min() for c in cm.clearances]))
    inside = bool(inside_polygon(obj.center[None, :], zone_polygon(su, sl))[0])
    return max(-cm.min_clearance, 0.0), ("upper", "lower")[k], inside


def _check_placement(config: GripperConfig, obj: GraspObject, stroke: float, settings: SimSettings) -> None:
    """Refuse, before the run, an object that is not in the gripping zone or overlaps a finger where
    it is placed (MuJoCo would throw it out of the lens and measure nothing)."""
    t = config.finger.thickness
    depth, finger, inside = placement_overlap(config, obj, stroke)
    c = obj.center
    if not inside:
        raise ParameterError(
            "obj",
            f"{obj.kind} centred at ({1e3 * c[0]:.4g}, {1e3 * c[1]:.4g}) mm",
            f"inside the gripping zone at the placement stroke {1e3 * stroke:.4g} mm",
        )
    if depth > settings.max_penetration_t * t:
        raise ParameterError(
            "obj",
            f"{obj.kind} centred at ({1e3 * c[0]:.4g}, {1e3 * c[1]:.4g}) mm",
            f"clear of both fingers where it is placed: it overlaps the {finger} finger by "
            f"{1e3 * depth:.4g} mm at the placement stroke {1e3 * stroke:.4g} mm, and no stroke "
            f"within 0.2 L clears it (smaller than the gripping zone? the ideal object of "
            f"this gripper fits)",
        )


def simulate_grip(
    config: GripperConfig,
    obj: GraspObject | None = None,
    settings: SimSettings = SimSettings(),
    preload: float = 0.0,
    pulls=True,
    progress=None,
    recorder=None,
    hold_pose: bool = False,
) -> GripResult:
    """Simulate the gripper of ``config`` (SI units): the load condition at ``config.stroke`` when
    ``obj`` is None, else the grip of ``obj`` at the stroke ``config.stroke + preload`` (m) and the
    pull tests ``pulls``: True for both, False for none, or a collection of "z" and "x".
    ``progress(phase, fraction)`` is called during long phases; ``recorder`` (sim.render.ClipRecorder)
    captures frames. ``hold_pose``: lock the object's x, y and yaw at its placed pose through the
    grip and the z pull (the -x pull frees x): the grip of an object held by a fixture or by
    friction, compared with ``analytic.solve_grip(hold_pose=True)``."""
    if not isinstance(config, GripperConfig):
        raise ParameterError("config", config, "a GripperConfig")
    preload = require_finite("preload", preload)
    wanted = {"z", "x"} if pulls is True else set() if pulls is False or pulls is None else set(pulls)
    if not wanted <= {"z", "x"}:
        raise ParameterError("pulls", pulls, 'True, False or a collection of "z" and "x"')
    L = config.finger.length
    grip_stroke = config.stroke + preload
    if obj is not None:
        d_min = smallest_stroke(config)
        if not d_min < grip_stroke < L:
            raise ParameterError("preload", preload, f"a grip stroke d + preload in ({d_min:.6g}, {L:g}) m")
    elif preload != 0.0:
        raise ParameterError("preload", preload, "0 without an object (the load condition)")
    gm = build_model(config, obj, settings)
    sim = GripperSim(gm, progress)
    sim.frames = recorder
    d_min = smallest_stroke(config)
    first = config.stroke
    if obj is not None:
        # docs/model.md's sequence: place the object where it is clear of both fingers; an object with
        # no such stroke is placed at d, where the ideal object touches without force.
        clear = clear_stroke(config, obj, settings.clear_margin_L * L)
        first = config.stroke if clear is None else clear
        if clear is None:
            _check_placement(config, obj, first, settings)
    d_start = d_min + settings.start_fraction * (first - d_min)
    sim.start_from(config, d_start)
    if recorder is not None:
        recorder.start(sim)
    diag = {"start_stroke": d_start}
    sim.ramp_drive(first, settings.ramp_time, "stroke ramp")
    diag["settle_time_load"] = sim.settle("load-condition settle")
    sim.check_branch("the stroke ramp")
    if obj is None:
        if hold_pose:
            raise ParameterError("hold_pose", hold_pose, "False without an object")
        return _measure(sim, config, settings, 0.0, diag)
    sim.hold_object(bool(hold_pose))
    diag["placement_stroke"] = first
    diag["placed_clear"] = first != config.stroke
    sim.set_object_contact(True)
    sim.set_friction(False)
    sim.drag = sim.finger_drag + sim.object_drag
    diag["settle_time_placed"] = sim.settle("object placement settle")
    sim.ramp_drive(grip_stroke, settings.ramp_time, "grip ramp")
    diag["settle_time_grip"] = sim.settle("grip settle")
    result = _measure(sim, config, settings, preload, diag)
    _check_grip(sim, config, result, grip_stroke)
    if wanted and result.normal_force_total > 0.0:
        sim.set_friction(True)
        sim.m.dof_armature[sim.object_dofs] = 0.0
        sim.drag = sim.finger_drag.copy()
        state = sim.snapshot()
        if "z" in wanted:
            result.pull_z = _pull_z(sim, result, settings)
            result.holding_force_z = result.pull_z.value
            sim.restore(state)
        if "x" in wanted:
            result.pull_x = (_pull_x_held if sim.held else _pull_x)(sim, result, settings)
            result.pullout_force_x = result.pull_x.value
    result.diagnostics.update(sim.timing())
    return result


def _check_grip(sim: GripperSim, config: GripperConfig, result: GripResult, grip_stroke: float) -> None:
    """The grip measured is a grip: the object is in the gripping zone and the fingers press on it.
    SimulationError otherwise, saying what happened and what to change (an object thrown out of the
    lens, or one the fingers never reach, would give numbers that mean nothing)."""
    pose = result.object_pose
    L = config.finger.length
    if not result.diagnostics["object_in_zone"]:
        raise SimulationError(
            f"the object left the gripping zone during the grip (its centre ended at "
            f"({1e3 * pose[0]:.4g}, {1e3 * pose[1]:.4g}) mm)",
            f"body '{sim.gm.object_body}'",
            f"raise the elements ({sim.settings.elements} now: a coarse finger can let it "
            "through), or make the preload smaller in size (the fingers squeezed it out)",
        )
    if result.normal_force_total > 0.0:
        return
    depth, finger, _ = placement_overlap(config, sim.gm.obj, grip_stroke)
    if depth > 0.0:
        raise SimulationError(
            f"no force between the fingers and the object, although the unloaded {finger} finger "
            f"overlaps it by {1e3 * depth:.4g} mm at the grip stroke (the analytic grip carries "
            "force)",
            f"body '{sim.gm.object_body}'",
            f"raise the elements ({sim.settings.elements} now) or lower contact_timeconst",
        )
    raise SimulationError(
        f"the fingers never touch the object at the grip stroke {1e3 * grip_stroke:.4g} mm "
        f"(preload {1e3 * (grip_stroke - config.stroke):+.4g} mm): there is no grip to measure",
        f"body '{sim.gm.object_body}'",
        f"use a preload that closes the fingers on the object (a negative one, "
        f"e.g. {-5e-3 * L * 1e3:.3g} mm, for an object in the middle of the lens; a positive one "
        "for an object that reaches the drive end)",
    )


def _measure(sim: GripperSim, config, settings, preload, diag) -> GripResult:
    """Measure the settled state; forces are averaged over measure_steps further steps."""
    L = sim.L
    diag = dict(diag)
    drive_samples, normal_samples = [], []
    for _ in range(settings.measure_steps):
        sim.step()
        drive_samples.append(sim.drive_force())
        if sim.gm.obj is not None:
            normal_samples.append(sim.normal_force_total())
    sim.check_warnings("the measurement")
    drive = float(np.mean(drive_samples))
    diag["drive_force_std"] = float(np.std(drive_samples))
    diag.update(sim.check_constraints("the measurement"))
    lines = [sim.centerline(r) for r in sim.gm.fingers]
    contacts = sim.contacts()
    t_min = min(r.placement.finger.thickness for r in sim.gm.fingers)
    penetration = float(contacts.depth.max()) if len(contacts) else 0.0
    diag["max_penetration"] = penetration
    if penetration > settings.max_penetration_t * t_min:
        k = int(np.argmax(contacts.depth))
        raise SimulationError(
            f"the object penetrates a finger by {penetration:.3g} m (> {settings.max_penetration_t:g} t)",
            f"{sim.gm.fingers[contacts.finger[k]].name} finger at s = {contacts.s[k]:.4g} m",
            "lower contact_timeconst or the timestep, or reduce the preload",
            penetration,
        )
    result = GripResult(
        config,
        settings,
        preload,
        -sim.named.qpos("drive_x"),
        (lines[0][0], lines[1][0]),
        (lines[0][1], lines[1][1]),
        drive,
        contacts,
        delta_c=settings.delta_c_L * L,
        diagnostics=diag,
    )
    result.diagnostics.update(sim.timing())
    if sim.gm.obj is None:
        return result
    pose = sim.object_pose()
    result.object_pose = pose
    if sim.held:
        result.holder_force = tuple(float(sim.named.eq_force(f"{j}_lock").sum()) for j in HELD_JOINTS)
    c = sim.gm.obj.center
    placed = sim.gm.obj.placed(pose[0] - c[0], pose[1] - c[1], pose[2])
    up, lo = sim.surfaces()
    result.diagnostics["object_in_zone"] = bool(inside_polygon(np.array([pose[:2]]), zone_polygon(up, lo))[0])
    cm = measure_contact(
        placed, up, lo, delta_c=result.delta_c, delta_p=settings.max_penetration_t * t_min, length_scale=L
    )
    result.contact_length = cm.contact_length
    result.contact_lengths = cm.contact_lengths
    result.contact_intervals = cm.contact_intervals
    loaded = contacts.normal_force > 0.0
    ext = []
    for k in (0, 1):
        s = contacts.s[(contacts.finger == k) & loaded]
        ext.append(float(np.ptp(s)) if len(s) else 0.0)
    result.contact_extent = (ext[0], ext[1])
    result.normal_force_total = float(np.mean(normal_samples))
    result.diagnostics["normal_force_std"] = float(np.std(normal_samples))
    return result


RELEASE_STEPS = 50
"""Steps without any finger-object contact after which a pulled object counts as released."""
JAM_FORCE = 10.0
"""A held object's x pull stops once its force passes this many times the grip's N_total: the
object is jammed (pushing a prescribed pose on into the fingers only builds force until they
buckle away, which the quasi-static comparison cannot follow)."""


JUMP_SPEED = 10.0
"""A z-pulled object moving faster than this many times the pull spring's end has slipped at once
(stick-slip), not slid steadily (steady slides of the study circles peaked at 2.1-3.4 times it)."""


def _object_push(sim: GripperSim, force: np.ndarray) -> None:
    sim.d.xfrc_applied[sim.m.body(sim.gm.object_body).id, :3] = force


def _pull(
    sim: GripperSim,
    axis: int,
    sign: float,
    stiffness: float,
    speed: float,
    duration: float,
    stop,
    phase: str,
    normals: list | None = None,
):
    """Pull the object's centre through a spring (N/m) whose end starts at the centre and moves
    at ``speed`` (m/s) along ``sign`` * axis ``axis``; sampled every 10 steps until ``stop(moved)``
    or ``duration`` (s). Returns (time, force along the pull, displacement along it, stopped);
    ``normals``, when given, receives the total contact normal force at each sample (its mean over
    the steps since the last sample: the contacts of a sliding object chatter from step to step)."""
    body = sim.m.body(sim.gm.object_body).id
    x0 = sim.d.xpos[body, axis]
    dt = sim.m.opt.timestep
    steps = int(round(duration / dt))
    times, forces, disp = [], [], []
    t0 = sim.d.time
    push = np.zeros(3)
    stopped = False
    block: list[float] = []
    for k in range(steps):
        moved = sign * (sim.d.xpos[body, axis] - x0)
        f = stiffness * (speed * (sim.d.time - t0) - moved)
        push[axis] = sign * f
        _object_push(sim, push)
        sim.step()
        if normals is not None:
            block.append(sim.normal_force_total())
        last = stop(moved)
        if k % 10 == 0 or last:
            times.append(sim.d.time - t0)
            forces.append(f)
            disp.append(moved)
            if normals is not None:
                normals.append(float(np.mean(block)))
                block = []
        if k % 200 == 0:
            sim.check_warnings(phase)
            sim._report(phase, k / steps)
        if last:
            stopped = True
            break
    _object_push(sim, np.zeros(3))
    return np.array(times), np.array(forces), np.array(disp), stopped


def _pull_stiffness(sim: GripperSim, grip: GripResult) -> float:
    return sim.settings.pull_stiffness or 20.0 * max(grip.normal_force_total, 1e-3) / sim.L


def _pull_z(sim: GripperSim, grip: GripResult, settings: SimSettings) -> PullTest:
    """Out-of-plane holding force: the time-mean spring force while the object slides through
    slide_window_L along +z (the sliding force equals the friction capacity; the force before it,
    while the object creeps, depends on the ramp rate). An object that sticks and slips (it jumps at
    over JUMP_SPEED times the pull speed, or stops again inside the window) reports the largest
    force before its first slip, the least force that made it slide."""
    mu = sim.gm.obj.friction
    rate = settings.pull_z_rate or 0.5 * max(mu, 0.05) * grip.normal_force_total
    k = _pull_stiffness(sim, grip)
    start, end = (w * sim.L for w in settings.slide_window_L)
    normals: list = []
    t, f, x, stopped = _pull(
        sim, 2, +1.0, k, rate / k, settings.pull_z_time_limit, lambda moved: moved > end, "z pull", normals
    )
    n = np.array(normals)

    def result(value_at, criterion, slid=True):
        """value_at: the samples to average (the sliding window) or the index range whose largest force counts."""
        if isinstance(value_at, slice):
            i = int(np.argmax(f[value_at])) + (value_at.start or 0)
            value, n_at = float(f[i]), float(n[i])
        else:
            value, n_at = float(np.mean(f[value_at])), float(np.mean(n[value_at]))
        return PullTest("+z", t, f, x, value, criterion, rate, slid, n, n_at)

    sliding = (x > start) & (x <= end)
    # steady sliding follows the spring's end (measured: 2.1-3.4 times its speed at most); an object that
    # outruns it by JUMP_SPEED has lost friction: it sticks and slips, and the window's mean is a transient
    speed = np.diff(x) / np.maximum(np.diff(t), 1e-300)
    before_end = speed[: int(np.argmax(x > end))] if stopped else speed
    jumps = np.flatnonzero(before_end > JUMP_SPEED * rate / k)
    if len(jumps):
        first = int(jumps[0])
        return result(
            slice(0, first + 1),
            f"stick-slip: the largest force before the object first jumped along z "
            f"(at over {JUMP_SPEED:g} times the pull speed, from {x[first]:.3g} m)",
        )
    if not stopped or np.count_nonzero(sliding) < 2:
        slipped = np.flatnonzero(x > start)
        if len(slipped) and int(slipped[0]) > 0:  # it slipped past the window's start and stuck again
            return result(
                slice(0, int(slipped[0])),
                f"stick-slip: the largest force before the object first "
                f"slipped past {start:.3g} m along z (it stuck again)",
            )
        return result(
            slice(0, len(f)),
            f"did not slide {end:.3g} m along z within {settings.pull_z_time_limit:g} s: "
            "the largest force, a lower bound (raise pull_z_time_limit or pull_z_rate)",
            slid=False,
        )
    return result(sliding, f"mean spring force while the object slid from {start:.3g} to {end:.3g} m along z")


def _lock_z(sim: GripperSim, on: bool) -> None:
    """Hold the object at its z during an in-plane pull (a free body escaped along z without it)."""
    sim.named.set_target("object_z_lock", sim.named.qpos("object_z"))
    sim.d.eq_active[sim.named.eq_id("object_z_lock")] = int(on)


def _pull_x(sim: GripperSim, grip: GripResult, settings: SimSettings) -> PullTest:
    """Axial pull-out force: the peak spring force while the spring end moves along -x over the
    path, the object held at its z (the pull is in the plane); the object has left the grip once
    its right edge is past the base (x < -0.02 L) or once no finger has touched it for
    RELEASE_STEPS steps (released inside the lens)."""
    L, obj = sim.L, sim.gm.obj
    speed = settings.pull_x_speed_L * L
    path = (settings.pull_x_path_L * L) if settings.pull_x_path_L else obj.extent_x() + 0.1 * L
    right_edge = sim.named.xpos(sim.gm.object_body)[0] + 0.5 * obj.extent_x()
    _lock_z(sim, True)
    untouched = [0]
    how = {"out": "its right edge passed the base"}

    def stop(moved):
        untouched[0] = 0 if sim.touching() else untouched[0] + 1
        if untouched[0] >= RELEASE_STEPS:
            how["out"] = "released: no finger touched it"
            return True
        return right_edge - moved < -0.02 * L

    t, f, x, left = _pull(sim, 0, -1.0, _pull_stiffness(sim, grip), speed, path / speed, stop, "x pull")
    _lock_z(sim, False)
    return PullTest(
        "-x",
        t,
        f,
        x,
        float(f.max()) if len(f) else 0.0,
        "peak spring force over the path"
        + (f" ({how['out']})" if left else " (object still held at the end: a lower bound)"),
        speed,
        bool(left),
    )


def _pull_x_held(sim: GripperSim, grip: GripResult, settings: SimSettings) -> PullTest:
    """Axial pull-out of an object whose pose is held: the x lock's target moves along -x at the
    pull speed over the path (y, yaw and z stay locked) and the pull force is the lock's force
    along -x; the object has left once its right edge is past the base or no finger has touched
    it for RELEASE_STEPS steps."""
    L, obj = sim.L, sim.gm.obj
    speed = settings.pull_x_speed_L * L
    path = (settings.pull_x_path_L * L) if settings.pull_x_path_L else obj.extent_x() + 0.1 * L
    right_edge = sim.named.xpos(sim.gm.object_body)[0] + 0.5 * obj.extent_x()
    dt = sim.m.opt.timestep
    steps = int(round(path / speed / dt))
    q0 = sim.named.target("object_x_lock")
    times, forces, disp = [], [], []
    untouched, left, how = 0, False, ""
    _lock_z(sim, True)
    for k in range(steps):
        moved = speed * (k + 1) * dt
        sim.named.set_target("object_x_lock", q0 - moved)
        sim.step()
        untouched = 0 if sim.touching() else untouched + 1
        if k % 10 == 0:
            times.append((k + 1) * dt)
            forces.append(-float(sim.named.eq_force("object_x_lock").sum()))
            disp.append(q0 - sim.named.qpos("object_x"))
        if k % 200 == 0:
            sim.check_warnings("x pull")
            sim._report("x pull", k / steps)
        if untouched >= RELEASE_STEPS or right_edge - moved < -0.02 * L:
            left = True
            how = "released: no finger touched it" if untouched >= RELEASE_STEPS else "its right edge passed the base"
            break
        if forces and forces[-1] > JAM_FORCE * grip.normal_force_total:
            how = f"jammed: the pull force passed {JAM_FORCE:g} N_total, a lower bound"
            break
    _lock_z(sim, False)
    sim.check_warnings("x pull")
    f = np.array(forces)
    return PullTest(
        "-x",
        np.array(times),
        f,
        np.array(disp),
        float(max(f.max(), 0.0)) if len(f) else 0.0,
        "peak lock force along -x over the path, x prescribed"
        + (f" ({how})" if how else " (object still held at the end)"),
        speed,
        left,
    )
