"""The quasi-static protocol: ``simulate_grip(config, obj=None, ...)``.

Start from the analytic load condition at a smaller stroke, ramp the drive, let the gripper settle
(kinetic energy removed by a drag that vanishes at rest), measure. With an object: ramp to a stroke
at which the object is clear of both fingers, place it at its pose, ramp to the grip stroke
``d + preload``, settle, measure the grip, then run the two pull tests from that state
(out-of-plane along z, axial along -x: ``sim.pulls``)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..analytic.contact import inside_polygon, measure_contact, zone_polygon
from ..analytic.errors import ParameterError, require_finite
from ..analytic.grip import GripSettings, solve_grip
from ..analytic.gripper import GripperConfig, smallest_stroke
from ..analytic.placement import CLEAR_SEARCH_STEP_L, CLEAR_SEARCH_STEPS, clear_stroke, placement_overlap
from .errors import SimulationError
from .mesh import grip_grading
from .model import HELD_JOINTS, build_model
from .objects import GraspObject
from .pulls import pull_x, pull_z
from .results import GripResult
from .runtime import GripperSim
from .settings import SimSettings

GRADING_ELEMENTS = 80
"""Elements of the discrete analytic grip that grades a simulated mesh when none is given."""
Z_PULL_SINK_REL = 0.01
"""The z pull takes the object's armature off (its real inertia along z) unless N then moves by more
than this fraction of the grip's: MuJoCo's contact softness goes as the inverse weight of the
bodies in contact, and a light object would sink into the fingers (the default circle at 40
elements: -0.26%; a 3 mm circle near the drive end at 80: -39%; the default study's held rectangle
and triangle at 40: -3.2% and -2.8%)."""


def _check_placement(config: GripperConfig, obj: GraspObject, stroke: float, settings: SimSettings) -> None:
    """Refuse, before the run, an object that is not in the gripping zone or overlaps a finger where
    it is placed (MuJoCo would throw it out of the lens and measure nothing)."""
    t = config.finger.thickness
    depth, finger, inside = placement_overlap(config, obj.shape, stroke)
    c = obj.shape.centroid
    if not inside:
        raise ParameterError(
            "obj",
            f"{obj.shape.kind} centred at ({1e3 * c[0]:.4g}, {1e3 * c[1]:.4g}) mm",
            f"inside the gripping zone at the placement stroke {1e3 * stroke:.4g} mm",
        )
    if depth > settings.max_penetration_t * t:
        raise ParameterError(
            "obj",
            f"{obj.shape.kind} centred at ({1e3 * c[0]:.4g}, {1e3 * c[1]:.4g}) mm",
            f"clear of both fingers where it is placed: it overlaps the {finger} finger by "
            f"{1e3 * depth:.4g} mm at the placement stroke {1e3 * stroke:.4g} mm, and no stroke "
            f"within {CLEAR_SEARCH_STEPS * CLEAR_SEARCH_STEP_L:g} L clears it (smaller than the gripping "
            "zone? the ideal object of this gripper fits)",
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
    grading=None,
) -> GripResult:
    """Simulate the gripper of ``config`` (SI units): the load condition at ``config.stroke`` when
    ``obj`` is None, else the grip of ``obj`` at the stroke ``config.stroke + preload`` (m) and the
    pull tests ``pulls``: True for both, False for none, or a collection of "z" and "x".
    ``progress(phase, fraction)`` is called during long phases; ``recorder`` (sim.render.ClipRecorder)
    captures frames. ``hold_pose``: lock the object's x, y and yaw at its placed pose through the
    grip and the z pull (the -x pull frees x): the grip of an object held by a fixture or by
    friction, compared with ``analytic.solve_grip(hold_pose=True)``. ``grading``: with
    ``settings.mesh == "graded"``, the fingers' vertex densities (``sim.mesh.grip_grading`` of the
    analytic grip of the same object and preload); None: from the discrete analytic grip
    (``GRADING_ELEMENTS``), or for the load condition from its bend lines."""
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
    if settings.mesh == "graded" and grading is None and obj is not None:
        grading = grip_grading(
            solve_grip(
                config,
                obj.shape,
                preload,
                obj.friction,
                GripSettings(elements=GRADING_ELEMENTS),
                hold_pose=hold_pose,
                method="discrete",
            )
        )
    gm = build_model(config, obj, settings, grading)
    sim = GripperSim(gm, progress)
    sim.frames = recorder
    d_min = smallest_stroke(config)
    first = config.stroke
    if obj is not None:
        # docs/model.md's sequence: place the object where it is clear of both fingers; an object with
        # no such stroke is placed at d, where the ideal object touches without force.
        clear = clear_stroke(config, obj.shape, settings.clear_margin_L * L)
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
        # The pulls settle the grip again with friction on and start from that equilibrium. The x
        # pull keeps the object's armature: it is quasi-static and in the plane (the object's z is
        # locked), and the armature keeps the finger-object contact as stiff as in the grip (the
        # constraint softness goes as the inverse weight of the bodies in contact; without it a
        # light object sinks into the fingers: a 3 mm circle lost 17% of its N with only its z
        # armature off, 39% with all of it). The z pull moves the real object along z: its
        # armature comes off and the model's constants follow (mj_setConst), unless the object is
        # so light that N then falls by more than Z_PULL_SINK_REL (the circle above: -39%, and its
        # friction crept at 0.26 mu N): then it keeps its armature (that circle: 1.011 mu N).
        # pull_z.normal_force[0] is the N it starts from.
        sim.set_friction(True)
        timing = {}
        state = None
        if "x" in wanted:
            sim.drag = sim.finger_drag + sim.object_drag
            timing["settle_time_x_pull"] = sim.settle("settle before the x pull")
            sim.drag = sim.finger_drag.copy()
            state = sim.snapshot()
        if "z" in wanted:
            before = state if state is not None else sim.snapshot()
            sim.set_object_armature(0.0)
            sim.drag = sim.finger_drag + sim.object_drag
            timing["settle_time_z_pull"] = sim.settle("settle before the z pull")
            sink = sim.normal_force_total() / result.normal_force_total - 1.0
            timing["z_pull_armature"] = "off"
            if abs(sink) > Z_PULL_SINK_REL:
                sim.restore(before)
                sim.drag = sim.finger_drag + sim.object_drag
                timing["settle_time_z_pull"] = sim.settle("settle before the z pull (armature kept)")
                timing["z_pull_armature"] = (
                    f"kept: the object's own inertia made its contacts so soft that N moved by {sink:+.1%}"
                )
            sim.drag = sim.finger_drag.copy()
            result = replace(result, pull_z=pull_z(sim, result, settings))
            if state is not None:
                sim.restore(state)
        if "x" in wanted:
            result = replace(result, pull_x=pull_x(sim, result, settings))
        result = replace(result, diagnostics={**result.diagnostics, **timing})
    return replace(result, diagnostics={**result.diagnostics, **sim.timing()})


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
    depth, finger, _ = placement_overlap(config, sim.gm.obj.shape, grip_stroke)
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
    stroke = -sim.named.qpos("drive_x")
    centerlines = (lines[0][0], lines[1][0])
    arc_lengths = (lines[0][1], lines[1][1])
    delta_c = settings.delta_c_L * L
    diag.update(sim.timing())
    load = GripResult(
        config, settings, preload, stroke, centerlines, arc_lengths, drive, contacts, delta_c=delta_c, diagnostics=diag
    )
    if sim.gm.obj is None:
        return load
    pose = sim.object_pose()
    holder = None
    if sim.held:
        holder = tuple(float(sim.named.eq_force(f"{j}_lock").sum()) for j in HELD_JOINTS)
    c = sim.gm.obj.shape.centroid
    placed = sim.gm.obj.shape.moved(pose[0] - c[0], pose[1] - c[1], pose[2])
    up, lo = sim.surfaces()
    diag["object_in_zone"] = bool(inside_polygon(np.array([pose[:2]]), zone_polygon(up, lo))[0])
    cm = measure_contact(placed, up, lo, delta_c=delta_c, delta_p=settings.max_penetration_t * t_min, length_scale=L)
    loaded = contacts.normal_force > 0.0
    ext = []
    for k in (0, 1):
        s = contacts.s[(contacts.finger == k) & loaded]
        ext.append(float(np.ptp(s)) if len(s) else 0.0)
    diag["normal_force_std"] = float(np.std(normal_samples))
    return replace(
        load,
        contact=cm,
        contact_extent=(ext[0], ext[1]),
        normal_force_total=float(np.mean(normal_samples)),
        object_pose=pose,
        holder_force=holder,
        diagnostics=diag,
    )
