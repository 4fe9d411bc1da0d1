"""The pull tests from a settled grip: the out-of-plane pull along +z (holding force F_z) and the
axial pull-out along -x (F_x). One driver steps every pull; a pull says how it loads the object
(a spring whose end moves at a set speed, or a lock whose target moves: the prescribed pull of a
held object), what it measures and when it stops."""

from __future__ import annotations

import mujoco
import numpy as np

from ..analytic.pullout import JAM_FORCE  # a held object's x pull stops there, as the analytic pull-out
from .results import GripResult, PullOutcome, PullTest
from .runtime import GripperSim
from .settings import SimSettings

SAMPLE_EVERY = 10
"""A pull records its force and displacement every this many steps (and where it stops)."""
CHECK_EVERY = 200
"""A pull checks MuJoCo's warnings and reports progress every this many steps."""
RELEASE_STEPS = 50
"""Steps without any finger-object contact after which a pulled object counts as released."""
JUMP_SPEED = 10.0
"""A z-pulled object moving faster than this many times the pull spring's end has slipped at once
(stick-slip), not slid steadily (steady slides of the study circles peaked at 2.1-3.4 times it)."""
PULL_STIFFNESS_N = 20.0
"""The pull spring's default stiffness, in N_total / L: stiff enough that its end leads the object
by 5% of L at the grip's N_total, soft enough to follow a slip without a force spike."""
MIN_PULL_FORCE = 1e-3
"""N: the force scale of the default spring and z rate when the grip carries (almost) no force."""
PULL_Z_RATE_MU = 0.5
"""The z pull's default force rate, in (mu N_total) per second: the capacity is reached in 2 s."""
MIN_RATE_MU = 0.05
"""The friction coefficient the default z rate assumes at least (a frictionless grip still ramps)."""
BASE_EXIT_L = 0.02
"""An object counts as out of the grip once its right edge is this far (in L) past the base."""
PULL_PATH_MARGIN_L = 0.1
"""The x pull's default path: the object's width along x plus this much (in L)."""


class _SpringPull:
    """The object's centre pulled through a spring (N/m) whose end starts at the centre and moves
    at ``speed`` (m/s) along ``sign`` * axis ``axis``; ``stop(moved)`` says when it ends."""

    def __init__(self, sim: GripperSim, axis: int, sign: float, stiffness: float, speed: float, stop):
        self.sim, self.axis, self.sign, self.stiffness, self.speed, self._stop = sim, axis, sign, stiffness, speed, stop
        self.body = sim.m.body(sim.gm.object_body).id
        self.x0 = sim.d.xpos[self.body, axis]
        self.t0 = sim.d.time
        self.push = np.zeros(3)
        self.force = self.moved = 0.0

    def load(self, k: int) -> None:
        d = self.sim.d
        self.moved = self.sign * (d.xpos[self.body, self.axis] - self.x0)
        self.force = self.stiffness * (self.speed * (d.time - self.t0) - self.moved)
        self.push[self.axis] = self.sign * self.force
        d.xfrc_applied[self.body, :3] = self.push

    def after_step(self) -> None:
        pass

    def sample(self, k: int) -> tuple[float, float, float]:
        return self.sim.d.time - self.t0, self.force, self.moved

    def stop(self, k: int, forces: list) -> PullOutcome | None:
        return self._stop(self.moved)

    def finish(self) -> None:
        self.sim.d.xfrc_applied[self.body, :3] = 0.0


class _PrescribedPull:
    """The held object's x lock target moved along -x at ``speed`` (m/s); the force is the fingers'
    x force on the object that the lock balances: the lock's force along -x less the object's
    inertia (its armature, kept for the quasi-static pull, would otherwise add M v / dt where the
    lock starts moving), at each sample its mean over the steps since the last (the contacts chatter
    from step to step, and the peak of the raw force would read the chatter). Stops when the object
    is released, passed the base or jammed."""

    def __init__(self, sim: GripperSim, speed: float, right_edge: float, jam_force: float):
        self.sim, self.speed, self.right_edge, self.jam_force = sim, speed, right_edge, jam_force
        self.dt = sim.m.opt.timestep
        self.q0 = sim.named.target("object_x_lock")
        self.dof = sim.named.dof_adr("object_x")
        self.inertia = np.zeros(sim.m.nv)
        self.block: list[float] = []
        self.untouched = 0

    def moved(self, k: int) -> float:
        return self.speed * (k + 1) * self.dt

    def load(self, k: int) -> None:
        self.sim.named.set_target("object_x_lock", self.q0 - self.moved(k))

    def after_step(self) -> None:
        m, d = self.sim.m, self.sim.d
        mujoco.mj_mulM(m, d, self.inertia, d.qacc)  # the generalised inertial forces M qacc
        self.block.append(float(self.inertia[self.dof]) - float(self.sim.named.eq_force("object_x_lock").sum()))

    def sample(self, k: int) -> tuple[float, float, float]:
        force = float(np.mean(self.block))
        self.block.clear()
        return (k + 1) * self.dt, force, self.q0 - self.sim.named.qpos("object_x")

    def stop(self, k: int, forces: list) -> PullOutcome | None:
        self.untouched = 0 if self.sim.touching() else self.untouched + 1
        if self.untouched >= RELEASE_STEPS:
            return PullOutcome.RELEASED
        if self.right_edge - self.moved(k) < -BASE_EXIT_L * self.sim.L:
            return PullOutcome.PASSED_BASE
        if forces and forces[-1] > self.jam_force:
            return PullOutcome.JAMMED
        return None

    def finish(self) -> None:
        pass


def _drive(
    sim: GripperSim,
    pull,
    steps: int,
    phase: str,
    normals: list | None = None,
    heights: list | None = None,
    twists: list | None = None,
):
    """Step ``pull`` for at most ``steps`` steps: it loads the object before each step and says after
    it whether it has ended. Samples every SAMPLE_EVERY steps and where it ends: (time, force,
    displacement, outcome or None when it ran all its steps); ``normals``, when given, receives the
    total contact normal force at each sample (its mean over the steps since the last sample: the
    contacts of a sliding object chatter from step to step); ``heights``, when given, the fingers'
    vertex z (2, vertices) at each sample; ``twists`` their edge twists (``finger_twists``)."""
    times: list[float] = []
    forces: list[float] = []
    disp: list[float] = []
    block: list[float] = []
    outcome = None
    for k in range(steps):
        pull.load(k)
        sim.step()
        pull.after_step()
        if normals is not None:
            block.append(sim.normal_force_total())
        recorded = k % SAMPLE_EVERY == 0
        if recorded:
            _record(pull.sample(k), times, forces, disp, normals, block)
        outcome = pull.stop(k, forces)
        if outcome is not None and not recorded:
            _record(pull.sample(k), times, forces, disp, normals, block)
        if heights is not None and (recorded or outcome is not None):
            heights.append(sim.finger_heights())
        if twists is not None and (recorded or outcome is not None):
            twists.append(sim.finger_twists())
        if k % CHECK_EVERY == 0:
            sim.check_warnings(phase)
            sim.report(phase, k / steps)
        if outcome is not None:
            break
    pull.finish()
    sim.check_warnings(phase)
    return np.array(times), np.array(forces), np.array(disp), outcome


def _record(sample, times, forces, disp, normals, block) -> None:
    t, f, x = sample
    times.append(t)
    forces.append(f)
    disp.append(x)
    if normals is not None:
        normals.append(float(np.mean(block)))
        block.clear()


def _pull_stiffness(sim: GripperSim, grip: GripResult) -> float:
    return sim.settings.pull_stiffness or PULL_STIFFNESS_N * max(grip.normal_force_total, MIN_PULL_FORCE) / sim.L


def pull_z(sim: GripperSim, grip: GripResult, settings: SimSettings) -> PullTest:
    """Out-of-plane holding force: the time-mean spring force while the object slides through
    slide_window_L along +z (the sliding force equals the friction capacity; the force before it,
    while the object creeps, depends on the ramp rate). An object that sticks and slips (it jumps at
    over JUMP_SPEED times the pull speed, or stops again inside the window) reports the largest
    force before its first slip, the least force that made it slide."""
    mu = sim.gm.obj.friction
    rate = settings.pull_z_rate or PULL_Z_RATE_MU * max(mu, MIN_RATE_MU) * grip.normal_force_total
    k = _pull_stiffness(sim, grip)
    start, end = (w * sim.L for w in settings.slide_window_L)
    normals: list = []
    heights: list = []
    steps = int(round(settings.pull_z_time_limit / sim.m.opt.timestep))
    spring = _SpringPull(sim, 2, +1.0, k, rate / k, lambda moved: PullOutcome.SLID if moved > end else None)
    z0, twist0 = sim.finger_heights(), sim.finger_twists()
    twists: list | None = None if twist0 is None else []
    t, f, x, outcome = _drive(sim, spring, steps, "z pull", normals, heights, twists)
    stopped = outcome is not None
    n = np.array(normals)
    z = np.array(heights) - z0
    twist = None if twists is None else np.array(twists) - twist0

    def result(value_at, outcome, criterion):
        """value_at: the samples to average (the sliding window) or the index range whose largest force counts."""
        if isinstance(value_at, slice):
            i = int(np.argmax(f[value_at])) + (value_at.start or 0)
            value, n_at, z_at = float(f[i]), float(n[i]), z[i]
            twist_at = None if twist is None else twist[i]
        else:
            value, n_at, z_at = float(np.mean(f[value_at])), float(np.mean(n[value_at])), np.mean(z[value_at], axis=0)
            twist_at = None if twist is None else np.mean(twist[value_at], axis=0)
        return PullTest(
            "+z",
            t,
            f,
            x,
            value,
            outcome,
            criterion,
            rate,
            n,
            n_at,
            z_at,
            sim.finger_arc_lengths(),
            twist_at,
            sim.finger_twist_arc_lengths(),
        )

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
            PullOutcome.STICK_SLIP,
            f"stick-slip: the largest force before the object first jumped along z "
            f"(at over {JUMP_SPEED:g} times the pull speed, from {x[first]:.3g} m)",
        )
    if not stopped or np.count_nonzero(sliding) < 2:
        slipped = np.flatnonzero(x > start)
        if len(slipped) and int(slipped[0]) > 0:  # it slipped past the window's start and stuck again
            return result(
                slice(0, int(slipped[0])),
                PullOutcome.STICK_SLIP,
                f"stick-slip: the largest force before the object first "
                f"slipped past {start:.3g} m along z (it stuck again)",
            )
        return result(
            slice(0, len(f)),
            PullOutcome.NOT_SLID,
            f"did not slide {end:.3g} m along z within {settings.pull_z_time_limit:g} s: "
            "the largest force, a lower bound (raise pull_z_time_limit or pull_z_rate)",
        )
    return result(
        sliding, PullOutcome.SLID, f"mean spring force while the object slid from {start:.3g} to {end:.3g} m along z"
    )


def _lock_z(sim: GripperSim, on: bool) -> None:
    """Hold the object at its z during an in-plane pull (a free body escaped along z without it)."""
    sim.named.set_target("object_z_lock", sim.named.qpos("object_z"))
    sim.d.eq_active[sim.named.eq_id("object_z_lock")] = int(on)


def pull_x(sim: GripperSim, grip: GripResult, settings: SimSettings) -> PullTest:
    """Axial pull-out force along -x over the path, the object held at its z (the pull is in the
    plane). A free object is pulled by the spring and F_x is the spring's peak force; a held one
    (x, y and yaw locked) has its x lock's target moved at the pull speed and F_x is the lock's
    peak force along -x (y and yaw stay locked). The object has left the grip once its right edge
    is past the base (x < -BASE_EXIT_L L) or once no finger has touched it for RELEASE_STEPS steps
    (released inside the lens); a held object also stops once jammed (JAM_FORCE)."""
    L, obj = sim.L, sim.gm.obj
    speed = settings.pull_x_speed_L * L
    path = (settings.pull_x_path_L * L) if settings.pull_x_path_L else obj.shape.extent_x() + PULL_PATH_MARGIN_L * L
    right_edge = sim.named.xpos(sim.gm.object_body)[0] + 0.5 * obj.shape.extent_x()
    steps = int(round(path / speed / sim.m.opt.timestep))
    _lock_z(sim, True)
    if sim.held:
        pull = _PrescribedPull(sim, speed, right_edge, JAM_FORCE * grip.normal_force_total)
        how = (
            "peak force along -x over the path, x prescribed (the lock's less the object's inertia, "
            f"{SAMPLE_EVERY}-step means)"
        )
    else:
        untouched = [0]

        def stop(moved):
            untouched[0] = 0 if sim.touching() else untouched[0] + 1
            if untouched[0] >= RELEASE_STEPS:
                return PullOutcome.RELEASED
            return PullOutcome.PASSED_BASE if right_edge - moved < -BASE_EXIT_L * L else None

        pull = _SpringPull(sim, 0, -1.0, _pull_stiffness(sim, grip), speed, stop)
        how = "peak spring force over the path"
    normals: list = []
    t, f, x, outcome = _drive(sim, pull, steps, "x pull", normals)
    _lock_z(sim, False)
    outcome = outcome or PullOutcome.STILL_HELD
    words = {
        PullOutcome.RELEASED: "released: no finger touched it",
        PullOutcome.PASSED_BASE: "its right edge passed the base",
        PullOutcome.JAMMED: f"jammed: the pull force passed {JAM_FORCE:g} N_total, a lower bound",
        PullOutcome.STILL_HELD: "object still held at the end: a lower bound",
    }
    value = float(max(f.max(), 0.0)) if len(f) else 0.0
    return PullTest("-x", t, f, x, value, outcome, f"{how} ({words[outcome]})", speed, np.array(normals))
