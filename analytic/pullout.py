"""The axial pull-out prediction: the gripped object moved quasi-statically along -x, the grip
solved at every step (``solve_grip`` with the object's x prescribed) with Coulomb sliding friction
fed back as surface loads until it settles."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .contact import Ellipse, Polygon
from .errors import ConvergenceError, ParameterError, require_finite
from .frozen import ReadOnlyArrays, TextEnum, freeze_arrays
from .grip import GripPrediction, GripSettings, solve_grip
from .gripper import GripperConfig


class PulloutOutcome(TextEnum):
    """How an analytic pull-out ended (``PulloutCurve.outcome``)."""

    PATH_END = "path end"
    """The object was pulled over the whole path."""
    RELEASED = "released"
    """The contact faded out, or the object came free while the fingers moved less than two steps."""
    BASE = "base"
    """The object reached the base supports: it cannot leave through an opening narrower than itself."""
    JUMP = "jump"
    """All contact lost at once under load while the fingers moved more: they snapped to another
    equilibrium, which a quasi-static pull cannot follow."""
    JAMMED = "jammed"
    """The pull force passed JAM_FORCE times the grip's N_total, the object still held: pushing its
    prescribed x on only builds force (the simulation's held pull stops alike); a lower bound on F_x."""
    SOLVER = "solver"
    """The grip could not be followed (``reason`` says why): a failure, never a result."""

    @property
    def came_out(self) -> bool:
        """The object left the grip (the peak is F_x)."""
        return self in (PulloutOutcome.PATH_END, PulloutOutcome.RELEASED)

    @property
    def jammed(self) -> bool:
        """The object cannot be pulled out (the curve ends at the base, in a jump or jammed by force)."""
        return self in (PulloutOutcome.BASE, PulloutOutcome.JUMP, PulloutOutcome.JAMMED)


JAM_FORCE = 10.0
"""A pull whose force passes this many times the grip's N_total (the grip before the pull, without
its sliding friction) is jammed: the object is wedged and pushing its x on only builds force. The
analytic pull-out and the simulation's held x pull (``sim.pulls``) stop at it alike."""
RELEASE_LOAD_FRACTION = 0.05
"""A step that loses all contact after N_total above this fraction of the path's largest is a jump
(when the fingers moved more than two steps), not a release."""


@dataclass(frozen=True)
class PulloutCurve(ReadOnlyArrays):
    """The axial pull-out prediction: the object moved quasi-statically along -x by ``displacement``
    (length, >= 0) from its grip pose, its y (and angle) free. ``form_force``: the x force of the
    contact pressure against the motion; ``friction_force``: the x force of Coulomb sliding friction
    (mu times the pressure at every contact, along the surface, opposing the slip), fed back into
    the grip at each step until it settles; ``force`` the sum (force needed to pull),
    ``normal_force`` N_total along the path.
    ``peak`` = max(force) = F_x. ``outcome``: how it ended (``PulloutOutcome``); ``reason`` says why.
    ``method``: the grip it was solved on ("exact" or "discrete"); ``max_curvature``: the largest
    |kappa| (1/length) of either finger at each step (None: not recorded), whence the bending stress
    E t |kappa| / 2 along the path. Arrays are read-only."""

    displacement: np.ndarray
    form_force: np.ndarray
    friction_force: np.ndarray
    normal_force: np.ndarray
    mu: float
    outcome: PulloutOutcome
    reason: str = ""
    method: str = "discrete"
    max_curvature: np.ndarray | None = None

    def __post_init__(self):
        object.__setattr__(self, "outcome", PulloutOutcome(self.outcome))
        freeze_arrays(self)

    @property
    def force(self) -> np.ndarray:
        return self.form_force + self.friction_force

    @property
    def peak(self) -> float:
        return float(self.force.max()) if len(self.force) else 0.0

    def to_dict(self) -> dict:
        return {
            "displacement": self.displacement.tolist(),
            "form_force": self.form_force.tolist(),
            "friction_force": self.friction_force.tolist(),
            "force": self.force.tolist(),
            "normal_force": self.normal_force.tolist(),
            "mu": self.mu,
            "peak": self.peak,
            "outcome": self.outcome.value,
            "reason": self.reason,
            "method": self.method,
            "max_curvature": None if self.max_curvature is None else self.max_curvature.tolist(),
        }

    def yield_index(self, curvature: float) -> int | None:
        """The first step whose ``max_curvature`` reaches ``curvature`` (1/length: the strip's
        2 yield / (E t)), or None where the path stays below it (or it was not recorded)."""
        if self.max_curvature is None:
            return None
        over = np.flatnonzero(self.max_curvature >= curvature)
        return int(over[0]) if len(over) else None


def _shape_change(a, b) -> float:
    """Largest centreline displacement between two grips of the same fingers at equal arc length
    (length; the exact grip samples its fingers anew each time)."""
    out = 0.0
    for fa, fb in zip(a.fingers, b.fingers):
        x = np.interp(fa.s, fb.s, fb.points[:, 0])
        y = np.interp(fa.s, fb.s, fb.points[:, 1])
        out = max(out, float(np.max(np.hypot(fa.points[:, 0] - x, fa.points[:, 1] - y))))
    return out


def _max_curvature(config: GripperConfig, grip) -> float:
    """The largest |kappa| (1/length) of either finger of a grip (exact: M / EI; discrete: the
    gradient of its unwrapped tangent angle)."""
    out = 0.0
    for k, f in enumerate(grip.fingers):
        if getattr(grip, "method", "discrete") == "exact":
            finger = config.finger if k == 0 or config.lower is None else config.lower.finger
            kappa = f.M / finger.stiffness_at(f.s)
        else:
            kappa = np.gradient(np.unwrap(f.theta), f.s)
        out = max(out, float(np.max(np.abs(kappa))))
    return out


def _pull_forces(grip) -> tuple[float, float]:
    """x force of the fingers on the object: (contact pressure, friction)."""
    if getattr(grip, "method", "discrete") == "exact":
        friction = -sum(float(c.friction_force[0]) for f in grip.fingers for c in f.contacts)
        return float(grip.object_resultant()[0][0]) - friction, friction
    form = friction = 0.0
    for f in grip.fingers:
        form -= float(f.contact_force[:, 0].sum())
        if f.surface_load is not None:
            friction -= float(f.surface_load[:, 0].sum())
    return form, friction


def _friction_loads(grip: GripPrediction, mu: float, motion: float) -> tuple[np.ndarray, np.ndarray]:
    """Coulomb sliding friction at every loaded node while the object moves along ``motion`` * x
    (-1: pulled out): mu times the contact pressure, along the surface tangent, opposing the object's
    slip; returned as the forces on the fingers (the object gets the opposite)."""
    out = []
    for f in grip.fingers:
        on_object = -f.contact_force
        n = np.hypot(*on_object.T)
        safe = np.where(n > 0, n, 1.0)
        tangent = np.column_stack([-on_object[:, 1], on_object[:, 0]]) / safe[:, None]
        against = -np.sign(motion) * np.sign(tangent[:, 0])  # the tangent's sense that opposes the slip
        out.append(-(mu * n * against)[:, None] * tangent)
    return out[0], out[1]


FRICTION_ITERATIONS = 40
"""Fixed-point iterations of the sliding friction loads per pull-out step."""
FRICTION_MAX_ITER = 2000
"""SLSQP iterations allowed to a pull-out step with friction loads (the rotated ellipse of the
default study needed more than the grip's 500)."""
FRICTION_TOL = 1e-4
"""The friction loads have converged when they change by less than this times mu N_total."""


def _loads_in_quarters(solve, loads, guess: GripPrediction, err: ConvergenceError) -> GripPrediction:
    """A large change of the friction loads at once: apply it in quarters from the last solution.
    If that fails too, the error says how far the loads got and what they did to the grip."""
    reached = guess
    for f in (0.25, 0.5, 0.75, 1.0):
        try:
            reached = solve(tuple(f * q for q in loads), reached)
        except ConvergenceError as again:
            got = (
                "not even a quarter of them could be applied"
                if f == 0.25
                else f"applied in quarters they got to {f - 0.25:.2f} of their value, where they had moved N_total "
                f"from "
                f"{guess.normal_force_total:.4g} to {reached.normal_force_total:.4g} and the object's angle from "
                f"{guess.object_pose[2]:.4g} to {reached.object_pose[2]:.4g} rad"
            )
            raise ConvergenceError(
                f"{err.message}; of the friction loads {got}; then: {again.message}", again.residual
            ) from again
    return reached


def _sliding_grip(config, shape, preload, mu, settings, shift, guess, hold_pose, motion) -> GripPrediction:
    """The grip at the prescribed shift with Coulomb sliding friction fed back: the friction loads of
    one solution are the dead loads of the next until they stop changing."""
    loads = (
        None
        if guess is None or len(guess.fingers[0].s) != settings.elements + 1
        else (_friction_loads(guess, mu, motion) if mu > 0 else None)
    )
    # the friction loads turn and shift the object: SLSQP may need more iterations than a grip
    patient = dataclasses.replace(settings, max_iter=max(settings.max_iter, FRICTION_MAX_ITER))

    def solve(loads, guess):
        return solve_grip(
            config,
            shape,
            preload,
            mu,
            patient,
            object_shift_x=shift,
            guess=guess,
            hold_pose=hold_pose,
            surface_loads=loads,
            method="discrete",
        )

    for _ in range(FRICTION_ITERATIONS):
        try:
            grip = solve(loads, guess)
        except ConvergenceError as err:
            if loads is None:
                raise
            grip = _loads_in_quarters(solve, loads, guess, err)
        if mu == 0.0:
            return grip
        new = _friction_loads(grip, mu, motion)
        change = max(float(np.max(np.abs(a - b))) for a, b in zip(new, loads)) if loads is not None else np.inf
        if change <= FRICTION_TOL * mu * max(grip.normal_force_total, 1e-300):
            return grip
        loads, guess = new, grip
    raise ConvergenceError(
        f"the sliding friction loads did not settle in {FRICTION_ITERATIONS} iterations (last change {change:.3g})",
        change,
    )


def pullout(
    config: GripperConfig,
    shape: Ellipse | Polygon,
    preload: float,
    mu: float = 0.5,
    settings: GripSettings = GripSettings(),
    steps: int = 20,
    path: float | None = None,
    grip: GripPrediction | None = None,
    back: bool = False,
    hold_pose: bool = False,
    method: str = "discrete",
) -> PulloutCurve:
    """Pull the gripped ``shape`` along -x over ``path`` (default its width along x) in ``steps``
    quasi-static steps, solving the grip at each with the object's x prescribed and Coulomb
    sliding friction acting. ``back``: then return along the same steps (for the reversibility
    check; the curve holds both). ``hold_pose``: the object's y and angle stay at the placed pose
    (an object held by a fixture). method: "discrete" (``solve_grip(method="discrete")`` at
    ``settings``, the friction fed back as surface loads until it settles; ``grip`` a discrete grip
    to start from) or "exact" (``exact_grip.exact_slides``: the friction inside the exact grip's
    Newton system, each step solved from the last; ``settings`` and ``grip`` unused). The path stops
    as ``jammed`` where its force passes JAM_FORCE times the grip's N_total (the exact path at the
    substep that passes it, the discrete one at the step)."""
    from .grip import GRIP_METHODS

    if not isinstance(steps, int) or steps < 1:
        raise ParameterError("steps", steps, "an integer >= 1")
    if method not in GRIP_METHODS:
        raise ParameterError("method", method, f"one of {GRIP_METHODS}")
    mu = require_finite("mu", mu)
    if mu < 0:
        raise ParameterError("mu", mu, ">= 0")
    start: Any = grip  # the grip pulled from: a GripPrediction, or the exact path's first step
    if method == "exact" and (grip is not None or settings != GripSettings()):
        raise ParameterError("grip" if grip is not None else "settings", "given", 'left out with method="exact"')
    if method == "discrete" and grip is None:
        start = solve_grip(config, shape, preload, mu, settings, hold_pose=hold_pose, method="discrete")
    if isinstance(shape, Ellipse):
        a, b = shape.semi_axes
        width = 2.0 * math.hypot(a * math.cos(shape.angle), b * math.sin(shape.angle))
    else:
        width = float(np.ptp(np.asarray(shape.vertices, dtype=float)[:, 0]))
    path = width if path is None else require_finite("path", path)
    if path <= 0:
        raise ParameterError("path", path, "> 0")
    us = np.linspace(0.0, path, steps + 1)
    if back:
        us = np.concatenate([us, us[-2::-1]])
    motions = [-1.0 if i == 0 or u >= us[i - 1] else 1.0 for i, u in enumerate(us)]
    slides = pending = None
    if method == "exact":
        from .exact_grip import exact_slides

        try:
            grip_n = solve_grip(config, shape, preload, mu, hold_pose=hold_pose, method="exact").normal_force_total
            slides = exact_slides(
                config, shape, preload, mu, -us, motions, hold_pose=hold_pose, jam_force=JAM_FORCE * grip_n
            )
            pending = next(slides)  # the first step (u = 0) is the grip pulled from
        except ConvergenceError as err:
            empty = np.zeros(0)
            return PulloutCurve(empty, empty, empty, empty, mu, PulloutOutcome.SOLVER, str(err), method, empty)
        start = pending[0]
    else:
        grip_n = start.normal_force_total
    shift0 = start.object_pose[0] - shape.centroid[0]
    disp: list[float] = []
    forms: list[float] = []
    frictions: list[float] = []
    normals: list[float] = []
    curvatures: list[float] = []
    outcome, reason, prev = PulloutOutcome.PATH_END, "", start
    last = start
    bases = [np.array([f.points[0, 0], f.points[0, 1]]) for f in start.fingers]
    for i, u in enumerate(us):
        motion = motions[i]
        if slides is not None or u > 0 or disp or mu > 0:
            try:
                if slides is not None:
                    prev, restarted = pending if pending is not None else next(slides)
                    pending = None
                    if restarted and prev.loaded and _shape_change(last, prev) > 2.0 * (us[1] - us[0]):
                        outcome = PulloutOutcome.JUMP
                        reason = (
                            f"the grip could not be followed past N_total = {normals[-1]:.4g}: solved afresh, the "
                            "fingers hold the object in another equilibrium, which a quasi-static pull cannot reach"
                        )
                        break
                else:
                    prev = _sliding_grip(config, shape, preload, mu, settings, shift0 - u, prev, hold_pose, motion)
            except ConvergenceError as err:
                outcome, reason = PulloutOutcome.SOLVER, str(err)
                break
        form, friction = _pull_forces(prev)
        jammed = form + friction > JAM_FORCE * grip_n
        if jammed and slides is not None:  # the exact path stops at the substep that passed it
            u = float(start.object_pose[0] - prev.object_pose[0])
        disp.append(u)
        forms.append(form)
        frictions.append(friction)
        normals.append(prev.normal_force_total)
        curvatures.append(_max_curvature(config, prev))
        if jammed:
            outcome = PulloutOutcome.JAMMED
            reason = (
                f"the pull force passed {JAM_FORCE:g} times the grip's N_total ({form + friction:.6g} > "
                f"{JAM_FORCE * grip_n:.6g}) at a displacement of {u:.4g}, the object still held; a lower bound"
            )
            break
        if len(disp) > 1 and not prev.loaded:
            if normals[-2] > RELEASE_LOAD_FRACTION * max(normals) and _shape_change(last, prev) > 2.0 * (us[1] - us[0]):
                outcome = PulloutOutcome.JUMP
                reason = (
                    f"all contact lost at once after N_total = {normals[-2]:.4g}: the fingers jumped to "
                    "another equilibrium, which a quasi-static pull cannot follow"
                )
                for values in (disp, forms, frictions, normals, curvatures):
                    values.pop()
            else:
                outcome = PulloutOutcome.RELEASED
            break
        last = prev
        held = prev.held_shape
        assert held is not None  # every solved grip holds its shape
        if min(float(held.signed_distance(p[None, :])[0]) for p in bases) <= 0.0:
            outcome, reason = PulloutOutcome.BASE, "the object reached the base supports"
            break
    return PulloutCurve(
        np.array(disp),
        np.array(forms),
        np.array(frictions),
        np.array(normals),
        mu,
        outcome,
        reason,
        method,
        np.array(curvatures),
    )
