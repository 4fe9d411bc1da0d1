"""A running simulation of a ``GripperModel``: its state, stepping with the settling drag, the
drive ramp, settling, the constraint and branch checks, and what is read from it by name
(centrelines, contacts, forces). The protocol (``sim.protocol``) and the pulls (``sim.pulls``)
drive it; ``snapshot``/``restore`` cover every model field they change."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import mujoco
import numpy as np

from ..analytic.contact import Surface, trim_at_crossings
from ..analytic.gripper import GripperConfig, bend_lines
from .cable import CableRod
from .errors import SimulationError
from .model import HELD_JOINTS, FingerRod, GripperModel, inertia_about_z
from .named import Named, flex_id
from .results import Contacts

WARNINGS = {int(getattr(mujoco.mjtWarning, n)): n for n in mujoco.mjtWarning.__members__ if n != "mjNWARNING"}

PROTOCOL_MODEL_FIELDS = ("eq_data", "geom_conaffinity", "geom_friction", "flex_friction", "dof_armature")
"""The model fields the protocol changes while it runs (equality targets: the drive, the supports,
the object's locks; contact on or off; friction on or off; the object's armature): a snapshot
saves them with the state, a restore puts them back."""

RAMP_CHECKS = 20
"""A ramp checks for warnings and reports progress this many times."""
SETTLE_CHECK_WINDOWS = 4
"""A settle checks for warnings and reports progress every this many of its speed windows."""


@dataclass(frozen=True)
class Snapshot:
    """The state of a GripperSim: MuJoCo's integration state (positions, velocities, warm start,
    active equalities, time), the protocol's model fields and the drag and hold in force."""

    state: np.ndarray
    model_fields: dict
    drag: np.ndarray
    held: bool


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
        self.cable = any(isinstance(rod, CableRod) for rod in gm.fingers)
        """Cable fingers: the drag acts as -g M qvel (a chain's joint rates move every body outboard of
        them, so a drag on each joint's own rate alone leaves the finger's slow modes undamped)."""
        self.surface_geoms = {
            self.m.geom(g).id: (k, j)
            for k, rod in enumerate(gm.fingers)
            if isinstance(rod, CableRod)
            for j, g in enumerate(rod.surfaces)
        }
        """A cable finger's capsule geoms: geom id -> (finger, body index)."""
        self._build_drag()
        self.frames = None

    def _build_drag(self):
        m, g = self.m, self.settings.drag
        mass = np.zeros(m.nv)
        for rod in self.gm.fingers:
            if isinstance(rod, CableRod):  # (``step`` drags these dofs by -g M qvel: only which matters)
                for j in rod.joints:
                    b = m.jnt_bodyid[m.joint(j).id]
                    about = float(np.max(m.body_inertia[b]) + m.body_mass[b] * np.sum(m.body_ipos[b] ** 2))
                    mass[self.named.dof_adr(j) + np.arange(3)] = about
            else:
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
            self.object_own_inertia = np.array([m.body_mass[b]] * 3 + [inertia_about_z(m, b)])
            self.object_drag[self.object_dofs] = g * (self.object_own_inertia + arm)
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
            if isinstance(rod, CableRod):
                self._pose_cable(rod, bend)
            else:
                ref = rod.reference_xy()
                st = bend.at(np.clip(rod.s, 0.0, self.L))
                for i in rod.free_vertices:
                    dofs = nm.body_dofs(f"{rod.name}_{i}")
                    q0 = self.m.jnt_qposadr[self.m.dof_jntid[dofs[0]]]
                    self.d.qpos[q0 : q0 + 3] = [st.x[i] - ref[i, 0], st.y[i] - ref[i, 1], 0.0]
            nm.set_qpos(rod.base_mount_joint, p.y0)
            nm.set_target(rod.base_y_eq, p.y0)
            if rod.base_angle_eq is not None:
                nm.set_qpos(rod.base_angle_joint, p.base_angle)
                nm.set_target(rod.base_angle_eq, p.base_angle)
            elif isinstance(rod, CableRod):
                nm.set_qpos(rod.base_angle_joint, self._cable_angles(rod, bend)[0])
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

    def _cable_angles(self, rod: CableRod, bend) -> np.ndarray:
        """Each cable body's angle from its straight reference (rad) on the bend line: the first
        body's the base clamp's (or, pinned, its chord's from s = 0 to the first joint), every
        other's that of the chord between its joint and the next (the last: to s = L)."""
        p = rod.placement
        turn = 0.0 if p.direction > 0 else math.pi
        st = bend.at(rod.node_s())
        chords = np.arctan2(np.diff(st.y), np.diff(st.x)) - turn
        first = p.base_angle if p.base_angle is not None else chords[0]
        return np.unwrap(np.concatenate([[first], chords[1:]]))

    def _pose_cable(self, rod: CableRod, bend) -> None:
        """Ball joints turned so that the cable follows the bend line ``bend`` (each joint turns by
        the difference of its bodies' chord angles, about z)."""
        angles = self._cable_angles(rod, bend)
        for joint, turn in zip(rod.joints, np.diff(angles)):
            self.named.set_qpos(joint, [math.cos(0.5 * turn), 0.0, 0.0, math.sin(0.5 * turn)])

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
            if isinstance(rod, CableRod):
                for g in rod.surfaces:
                    self.m.geom_friction[self.m.geom(g).id, 0] = mu
            else:
                self.m.flex_friction[flex_id(self.m, rod.name), 0] = mu

    def set_object_armature(self, armature) -> None:
        """The object's dof armature (kg, kg m^2 for yaw; 0: its own inertia only), with the model's
        constants that depend on it (the inverse weights that scale constraint softness) computed
        anew, on a scratch MjData so that the state is untouched, and its settling drag to match."""
        self.m.dof_armature[self.object_dofs] = armature
        mujoco.mj_setConst(self.m, mujoco.MjData(self.m))
        self.object_drag[self.object_dofs] = self.settings.drag * (self.object_own_inertia + armature)

    def snapshot(self) -> Snapshot:
        """The state now, with every model field the protocol changes (PROTOCOL_MODEL_FIELDS)."""
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        state = np.empty(mujoco.mj_stateSize(self.m, spec))
        mujoco.mj_getState(self.m, self.d, state, spec)
        fields = {name: getattr(self.m, name).copy() for name in PROTOCOL_MODEL_FIELDS}
        return Snapshot(state, fields, self.drag.copy(), self.held)

    def restore(self, snap: Snapshot) -> None:
        """Back to ``snap``: state, model fields (and the constants derived from the armature), drag,
        hold; no applied force."""
        armature_changed = not np.array_equal(self.m.dof_armature, snap.model_fields["dof_armature"])
        for name, value in snap.model_fields.items():
            getattr(self.m, name)[...] = value
        if armature_changed:
            mujoco.mj_setConst(self.m, mujoco.MjData(self.m))
        mujoco.mj_setState(self.m, self.d, snap.state, mujoco.mjtState.mjSTATE_INTEGRATION)
        self.drag = snap.drag.copy()
        self.held = snap.held
        self.d.xfrc_applied[:] = 0.0
        mujoco.mj_forward(self.m, self.d)

    # -- stepping ------------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        t0 = time.perf_counter()
        d = self.d
        if self.cable:  # mass-proportional in world space: -g M(q) qvel on the dragged dofs, with M
            # at this step's q (mj_step1 computes it; mj_step2 takes the force and integrates)
            rate = self.settings.drag * (self.drag > 0.0)
            Mv = np.empty(self.m.nv)
            for _ in range(n):
                mujoco.mj_step1(self.m, d)
                mujoco.mj_mulM(self.m, d, Mv, d.qvel)
                d.qfrc_applied[:] = -rate * Mv
                mujoco.mj_step2(self.m, d)
        else:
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
        chunk = max(1, steps // RAMP_CHECKS)
        for k in range(1, steps + 1):
            u = k / steps
            u = u * u * (3.0 - 2.0 * u)
            nm.set_target("drive", -(start + (stroke_to - start) * u))
            self.step()
            if k % chunk == 0:
                self.check_warnings(phase)
                self.report(phase, k / steps)
        self.check_warnings(phase)

    def nodes(self, rod) -> np.ndarray:
        """World positions (N, 3) of a finger's nodes (m): a flex finger's vertices; a cable's
        base support point, joints and drive support point (``CableRod.node_s``)."""
        if not isinstance(rod, CableRod):
            return self.named.flex_vertices(rod.name)
        m, d = self.m, self.d
        ids = [m.body(b).id for b in rod.bodies]
        half = 0.5 * rod.segment
        ends = [d.xpos[i] + half * d.xmat[i].reshape(3, 3)[:, 0] for i in (ids[0], ids[-1])]
        return np.vstack([ends[0], d.xpos[ids[1:]], ends[1]])

    def node_s(self, rod) -> np.ndarray:
        """Reference arc lengths of the rows of ``nodes`` (m)."""
        return rod.node_s() if isinstance(rod, CableRod) else rod.s

    def finger_heights(self) -> np.ndarray:
        """Each finger's (upper, lower) node z (2, nodes; m)."""
        return np.stack([self.nodes(rod)[:, 2] for rod in self.gm.fingers])

    def finger_arc_lengths(self) -> np.ndarray:
        """Each finger's node reference arc lengths (2, nodes; m from its base)."""
        return np.stack([self.node_s(rod) for rod in self.gm.fingers])

    def finger_twists(self) -> np.ndarray | None:
        """Each flex finger's edge twist angles (2, free edges; rad, right-handed about the edge's
        tangent towards the drive): the twist joints' positions, measured from the edge's
        time-parallel reference frame, so that their change between two states is the edges' turn
        about their tangents (to first order in the tangents' tilt). None for cable fingers."""
        if any(isinstance(rod, CableRod) for rod in self.gm.fingers):
            return None
        return np.stack([[self.named.qpos(j) for j in rod.twist_joints] for rod in self.gm.fingers])

    def finger_twist_arc_lengths(self) -> np.ndarray | None:
        """Reference arc lengths (2, free edges; m) of ``finger_twists``: the edges' midpoints."""
        if any(isinstance(rod, CableRod) for rod in self.gm.fingers):
            return None
        return np.stack([0.5 * (rod.s[1:-2] + rod.s[2:-1]) for rod in self.gm.fingers])

    def positions(self) -> np.ndarray:
        """World positions of every finger node and of the object's centre (m), stacked."""
        p = np.vstack([self.nodes(rod) for rod in self.gm.fingers])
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
            if k % (SETTLE_CHECK_WINDOWS * window) == 0:
                self.check_warnings(phase)
                self.report(phase, k / max_steps)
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
        """The finger node or the object that row ``index`` of ``positions`` belongs to."""
        adr = 0
        for rod in self.gm.fingers:
            s = self.node_s(rod)
            if adr <= index < adr + len(s):
                kind = "node" if isinstance(rod, CableRod) else "vertex"
                return f"{rod.name} finger {kind} {index - adr} (s = {s[index - adr]:.4g} m)"
            adr += len(s)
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

    def report(self, phase, fraction):
        if self.progress is not None:
            self.progress(phase, fraction)

    # -- checks and measurements ---------------------------------------------------------------
    def check_constraints(self, phase: str) -> dict:
        """Edge stretch, support and drive errors; raises SimulationError past the settings' limits."""
        s, nm = self.settings, self.named
        out = {}
        for rod in self.gm.fingers:
            if isinstance(rod, CableRod):  # inextensible: the weld to the drive is what can give
                drive_end = self.nodes(rod)[-1]
                carriage = self.named.xpos(rod.placement.drive_carriage)
                err = float(np.hypot(*(drive_end[:2] - carriage[:2]))) / self.L
                out[f"{rod.name}_drive_weld_error"] = err
                if err > s.max_support_error_L:
                    raise SimulationError(
                        f"the {rod.name} cable's end is off the drive by {err:.2e} L during {phase}",
                        f"equality '{rod.drive_weld}'",
                        "raise mass_scale or lower constraint_timeconst",
                        err,
                    )
            strain = np.zeros(1) if isinstance(rod, CableRod) else nm.flex_edge_strain(rod.name)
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
        """(N, 2) centreline from the support point at s = 0 through the bending vertices (a cable's
        joints) to s = L."""
        if isinstance(rod, CableRod):
            return self.nodes(rod)[:, :2], rod.node_s()
        v = self.named.flex_vertices(rod.name)[:, :2]
        pts = np.vstack([0.5 * (v[0] + v[1]), v[1:-1], 0.5 * (v[-2] + v[-1])])
        s = np.concatenate([[0.0], rod.s[1:-1], [self.L]])
        return pts, s

    def object_pose(self) -> tuple[float, float, float]:
        """(x, y) of the object's centre (m) and its rotation from the placed pose (rad)."""
        c, nm = self.gm.obj.shape.centroid, self.named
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
        if self.cable:
            finger = np.isin(c.geom[:, 0], list(self.surface_geoms)) | np.isin(c.geom[:, 1], list(self.surface_geoms))
        else:
            finger = np.max(c.flex, axis=1) >= 0
        for i in np.flatnonzero(((c.geom[:, 0] == og) | (c.geom[:, 1] == og)) & finger):
            mujoco.mj_contactForce(self.m, self.d, int(i), f6)
            total += f6[0]
        return float(total)

    def contacts(self) -> Contacts:
        m, d = self.m, self.d
        if self.gm.object_geom is None:
            return Contacts.empty()
        og = m.geom(self.gm.object_geom).id
        flex_ids = {} if self.cable else {flex_id(m, rod.name): k for k, rod in enumerate(self.gm.fingers)}
        rows = []
        f6 = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            if og not in (c.geom[0], c.geom[1]):
                continue
            if self.cable:
                side = 0 if int(c.geom[0]) in self.surface_geoms else 1
                hit = self.surface_geoms.get(int(c.geom[side]))
                if hit is None:
                    continue
                k, j = hit
                rod = self.gm.fingers[k]
                mujoco.mj_contactForce(m, d, i, f6)
                normal = np.array(c.frame[:3]) * (1.0 if side == 0 else -1.0)
                b = m.body(rod.bodies[j]).id
                along = float(np.dot(c.pos - d.xpos[b], d.xmat[b].reshape(3, 3)[:, 0]))
                s = float(np.clip((j - 0.5) * rod.segment + along, 0.0, self.L))
                rows.append((k, s, np.array(c.pos), normal, f6[0], math.hypot(f6[1], f6[2]), max(-c.dist, 0.0)))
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
