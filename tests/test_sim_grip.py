"""Grips and pull tests of the simulated gripper (issue 4): equilibrium of the held object,
penetration, symmetry, contact measures, Coulomb scaling of the holding force, clear errors."""

import numpy as np
import pytest
import tolerances as tol
from simcases import L

from leafgrip.analytic import Finger, GripperConfig, ParameterError, Polygon, bend_lines, measure_contact
from leafgrip.analytic.catalogue import default_gripper
from leafgrip.sim import GraspObject, PullOutcome, SimSettings, SimulationError, simulate_grip
from leafgrip.sim.pulls import JUMP_SPEED, PULL_STIFFNESS_N
from leafgrip.sim.report import ideal_object

pytestmark = pytest.mark.slow  # every test simulates a grip (10-50 s each)

PRELOAD = -0.005 * L


@pytest.fixture(scope="module")
def circle_grip():
    cfg = default_gripper()
    obj, fit = ideal_object(cfg, "circle")
    return cfg, obj, fit, simulate_grip(cfg, obj, preload=PRELOAD, pulls=False)


def test_grip_holds_the_object_in_equilibrium(circle_grip):
    cfg, obj, _, r = circle_grip
    c = r.contacts
    assert len(c) >= 2 and r.normal_force_total > 0
    resultant = np.sum(c.normal_force[:, None] * c.normal, axis=0)
    assert np.hypot(*resultant[:2]) <= tol.SIM_OBJECT_BALANCE * r.normal_force_total
    assert np.all(c.friction_force <= tol.SIM_FRICTIONLESS * r.normal_force_total)  # settled frictionless
    assert r.diagnostics["max_penetration"] <= tol.SIM_PENETRATION_T * cfg.finger.thickness
    assert np.max(np.abs(c.point[:, 2])) <= tol.SIM_MID_WIDTH * cfg.finger.width  # on the mid-width line


def test_symmetric_grip_is_symmetric(circle_grip):
    _, obj, _, r = circle_grip
    x, y, angle = r.object_pose
    assert abs(y) < 1e-9 * L and abs(angle) < 1e-6
    assert r.contact_lengths[0] == pytest.approx(r.contact_lengths[1], rel=1e-6)
    up = r.contacts.normal_force[r.contacts.finger == 0].sum()
    lo = r.contacts.normal_force[r.contacts.finger == 1].sum()
    assert up == pytest.approx(lo, rel=1e-6)


def test_contact_measures_are_consistent(circle_grip):
    _, _, _, r = circle_grip
    c = r.contacts
    for k in (0, 1):
        s = c.s[c.finger == k]
        assert np.all((s >= 0) & (s <= L))
        intervals = r.contact_intervals[k]
        assert intervals, "geometric contact on every finger"
        # every force-carrying contact lies in (or within an element of) the geometric contact
        h = L / r.settings.elements
        for si in s:
            assert any(a - h <= si <= b + h for a, b in intervals)
    assert r.contact_length == pytest.approx(sum(r.contact_lengths))


def test_grip_result_does_not_depend_on_speedups(circle_grip):
    cfg, obj, _, ref = circle_grip
    for option in (
        {"contact_timeconst": 1e-2},
        {"object_mass_scale": 1e2},
        {"mass_scale": 1e4},
        {"start_fraction": 0.8},
    ):
        other = simulate_grip(cfg, obj, SimSettings(**option), preload=PRELOAD, pulls=False)
        assert other.normal_force_total == pytest.approx(ref.normal_force_total, rel=tol.SIM_GRIP_FORCE_REL), option


def _spring(r):
    """The z pull spring's stiffness (N/m) of a run with the default settings."""
    return PULL_STIFFNESS_N * r.normal_force_total / r.config.finger.length


@pytest.mark.slow
def test_holding_force_scales_with_friction():
    cfg = default_gripper()
    forces = {}
    for mu in (0.25, 0.5):
        obj, _ = ideal_object(cfg, "circle", friction=mu)
        r = simulate_grip(cfg, obj, preload=PRELOAD, pulls={"z"})
        assert r.pull_z is not None and r.pull_z.left_grip
        p = r.pull_z
        if p.outcome is PullOutcome.SLID:  # the mean force over the sliding window
            start, end = (w * cfg.finger.length for w in r.settings.slide_window_L)
            read = (p.displacement > start) & (p.displacement <= end)
        else:  # it held until its capacity and then slipped at once: the largest force before the slip
            assert p.outcome is PullOutcome.STICK_SLIP
            speed = np.diff(p.displacement) / np.diff(p.time)
            first = int(np.flatnonzero(speed > JUMP_SPEED * p.rate / _spring(r))[0])
            read = np.arange(len(p.force)) == int(np.argmax(p.force[: first + 1]))
        assert p.value == pytest.approx(np.mean(p.force[read]))
        assert r.holding_force_z == pytest.approx(mu * r.normal_force_total, rel=tol.SIM_SLIDING_FORCE_REL)
        # Coulomb's law where the force was read, with the normal force measured there
        assert len(p.normal_force) == len(p.force)
        # the pull's cheap normal-force sum starts near the grip's contacts() sum (re-settled at the
        # object's own inertia)
        assert p.normal_force[0] == pytest.approx(r.normal_force_total, rel=tol.SIM_PULL_START_REL)
        assert r.diagnostics["z_pull_armature"] == "off"  # its own inertia keeps its contacts stiff enough
        assert p.normal_force_at_value == pytest.approx(np.mean(p.normal_force[read]))
        assert r.holding_force_z == pytest.approx(mu * r.pull_z.normal_force_at_value, rel=tol.SIM_SLIDING_FORCE_REL)
        # friction drags both fingers along +z; their clamped end edges stay; the symmetric grip's alike
        z, s = p.finger_z, p.finger_s
        assert z.shape == s.shape == (2, r.settings.elements + 2)
        assert np.max(z) > 0 and np.max(np.abs(z[:, [0, 1, -2, -1]])) <= 1e-9 * np.max(z)
        assert np.max(np.abs(z[0] - z[1])) <= tol.SIM_PULL_MIRROR * np.max(z)
        # and twists them about their tangents, the mirrored fingers in opposite senses
        phi, phi_s = p.finger_twist, p.finger_twist_s
        assert phi.shape == phi_s.shape == (2, r.settings.elements - 1)
        assert np.all((phi_s > 0) & (phi_s < cfg.finger.length))
        assert np.max(np.abs(phi[0] + phi[1])) <= tol.SIM_PULL_MIRROR * np.max(np.abs(phi))
        assert np.max(np.abs(phi)) > 0
        forces[mu] = r.holding_force_z / r.normal_force_total
    assert forces[0.5] / forces[0.25] == pytest.approx(2.0, rel=tol.SIM_FRICTION_SCALING)


@pytest.mark.slow
def test_axial_pull_records_its_curve():
    cfg = default_gripper()
    obj, _ = ideal_object(cfg, "circle")
    r = simulate_grip(cfg, obj, preload=PRELOAD, pulls={"x"})
    p = r.pull_x
    assert p.direction == "-x" and len(p.force) > 10
    assert r.pullout_force_x == p.force.max() > 0
    assert np.all(np.diff(p.time) > 0)
    # the circle (diameter 2 r) is wider than the base opening 2 y0 - t: it cannot leave, and says so
    assert 2 * obj.shape.semi_axes[0] > 2 * cfg.y0
    assert p.outcome is PullOutcome.STILL_HELD and not p.left_grip


def _touching(cfg, outline):
    """The polygon ``outline`` (in L) scaled about its centroid until it touches a finger surface
    of the analytic load condition (bisection on the scale)."""
    upper, lower = bend_lines(cfg)
    v = np.asarray(outline) * L
    c = v.mean(axis=0)
    lo, hi = 0.1, 3.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        clear = measure_contact(Polygon(c + mid * (v - c)), upper, lower).min_clearance
        lo, hi = (mid, hi) if clear > 0 else (lo, mid)
    return Polygon(c + lo * (v - c))


@pytest.mark.parametrize("shape", ["ellipse", "rectangle"])
def test_other_shapes_grip(shape):
    """The ideal ellipse (an ellipsoid collider) and a touching rectangle (a mesh prism), both met on
    the strips' mid-width line as the analytic object is (a box would be met at both edges). (A
    triangle touching the curved fingers with its corners slides out of a frictionless grip;
    triangles are held by reinforced segments, issue 5's fig. 5.8 case. The smoke tests compile and
    step them.)"""
    cfg = default_gripper()
    if shape == "ellipse":
        obj, _ = ideal_object(cfg, "ellipse")
    else:
        obj = GraspObject(_touching(cfg, [[0.25, -0.1], [0.45, -0.1], [0.45, 0.1], [0.25, 0.1]]))
        assert obj.shape.kind == shape
    r = simulate_grip(cfg, obj, preload=PRELOAD, pulls=False)
    assert r.normal_force_total > 0
    assert r.diagnostics["max_penetration"] <= tol.SIM_PENETRATION_T * cfg.finger.thickness
    c = r.contacts
    resultant = np.sum(c.normal_force[:, None] * c.normal, axis=0)
    assert np.hypot(*resultant[:2]) <= tol.SIM_OBJECT_BALANCE * r.normal_force_total
    assert np.max(np.abs(c.point[:, 2])) <= tol.SIM_MID_WIDTH * cfg.finger.width


def test_missing_strip_properties_are_named():
    f = Finger(L, 1.0)
    cfg = GripperConfig(model="clamped-pinned", y0=0.0, stroke=0.1 * L, finger=f)
    with pytest.raises(ParameterError, match="finger.thickness"):
        simulate_grip(cfg)
    f = Finger.from_strip(L, 0.01, 3e-4, 2e11)
    with pytest.raises(ParameterError, match="finger.density"):
        simulate_grip(GripperConfig(model="clamped-pinned", y0=0.0, stroke=0.1 * L, finger=f))


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"elements": 2}, "elements"),
        ({"timestep": -1.0}, "timestep"),
        ({"drag": 2000.0}, "drag"),
        ({"start_fraction": 0.0}, "start_fraction"),
        ({"solimp_width": 0.5}, "solimp_width"),
    ],
)
def test_bad_settings_name_the_parameter(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        SimSettings(**kwargs)


def test_bad_preload_and_object():
    cfg = default_gripper()
    with pytest.raises(ParameterError, match="preload"):
        simulate_grip(cfg, preload=0.001)
    obj, _ = ideal_object(cfg, "circle")
    with pytest.raises(ParameterError, match="preload"):
        simulate_grip(cfg, obj, preload=-0.2)
    with pytest.raises(ParameterError, match="shape.vertices"):
        GraspObject(Polygon(np.array([[0, 0], [1, 1], [1, 0], [0, 1]]) * 0.01))
    with pytest.raises(ParameterError, match="friction"):
        GraspObject(obj.shape, friction=-1)


def test_no_settling_is_a_diagnosed_error():
    cfg = default_gripper()
    with pytest.raises(SimulationError) as err:
        simulate_grip(cfg, settings=SimSettings(settle_time_limit=0.05))
    e = err.value
    assert "not settled" in e.what and "finger vertex" in e.where and "settle_time_limit" in e.advice


@pytest.mark.slow
def test_held_pose_locks_report_the_holder_force_and_a_released_wedge():
    """The default study's fig. 5.8 triangle held at its fitted pose: the locks keep the pose, their
    force balances the finger contacts (force and moment about the centre), and the wedge, which
    the fingers push out of the lens, is released by the -x pull at once."""
    from leafgrip.analytic.polygon_fit import fit_triangle
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.shape == "triangle")
    obj = GraspObject(fit_triangle(*bend_lines(case.config)).geometry)
    r = simulate_grip(case.config, obj, preload=case.preloads[0], pulls={"x"}, hold_pose=True)
    assert r.normal_force_total > 0 and r.holder_force is not None
    assert np.hypot(*(np.array(r.object_pose[:2]) - obj.shape.centroid)) <= tol.SIM_HELD_POSE_L * L
    c = r.contacts
    on_object = c.normal_force[:, None] * c.normal[:, :2]
    arm = c.point[:, :2] - np.array(r.object_pose[:2])
    moment = np.sum(arm[:, 0] * on_object[:, 1] - arm[:, 1] * on_object[:, 0])
    holder = np.array(r.holder_force)
    assert np.hypot(*(holder[:2] + on_object.sum(axis=0))) <= tol.SIM_OBJECT_BALANCE * r.normal_force_total
    assert abs(holder[2] + moment) <= tol.SIM_OBJECT_BALANCE * r.normal_force_total * L
    assert np.max(np.abs(c.point[:, 2])) <= tol.SIM_MID_WIDTH * case.config.finger.width
    assert holder[0] > 0.5 * r.normal_force_total  # the fingers push it towards -x
    assert r.pull_x.outcome is PullOutcome.RELEASED and r.pull_x.left_grip
    assert r.pullout_force_x <= 0.01 * r.normal_force_total


def _inscribed_circle(cfg, x):
    """The circle centred on the gripper axis at ``x`` (m) that touches the load condition's finger
    surfaces: near the drive end of the lens it is small enough to leave through the base opening."""
    from leafgrip.analytic import Ellipse
    from leafgrip.analytic.gripper import contact_surface

    upper, lower = bend_lines(cfg)
    surface = contact_surface(upper, lower)
    r = float(np.min(np.hypot(surface[:, 0] - x, surface[:, 1])))
    return Ellipse((x, 0.0), (r, r), 0.0)


@pytest.mark.slow
def test_the_axial_pull_of_a_light_held_object_starts_from_its_grip():
    """A 3 mm circle near the drive end, held at its pose and loaded by a further stroke: its x pull
    starts from the grip's N and holder force. The finger-object contact's softness goes as the
    inverse weight of the bodies in contact, so a light object whose armature came off sank into
    the fingers before the pull (N 9.41 -> 5.77 N at 80 elements); the quasi-static x pull keeps it."""
    cfg = default_gripper()
    obj = GraspObject(_inscribed_circle(cfg, 0.76 * L), friction=0.0)
    settings = SimSettings(pull_x_speed_L=5e-4, pull_x_path_L=2e-3)
    r = simulate_grip(cfg, obj, settings, preload=0.005 * L, pulls={"x"}, hold_pose=True)
    p = r.pull_x
    assert r.holder_force[0] > 0.2 * r.normal_force_total  # the fingers push it towards -x
    start = slice(0, 5)  # the first 40 steps: the contacts chatter from step to step
    assert np.mean(p.normal_force[start]) == pytest.approx(r.normal_force_total, rel=tol.SIM_X_PULL_START_REL)
    assert np.mean(p.force[start]) == pytest.approx(-r.holder_force[0], rel=tol.SIM_X_PULL_START_REL)
    # pulled towards the wider lens it is pushed out: N and the push fall along the path
    assert p.normal_force[-1] < 0.95 * p.normal_force[0] and p.force[0] < p.force[-1] < 0


@pytest.mark.slow
def test_the_z_pull_of_a_light_object_keeps_its_armature():
    """The same 3 mm circle pulled along z: without its armature N fell by 39% and its friction crept
    at 0.26 mu N, so the z pull keeps the armature (Z_PULL_SINK_REL) and says so; it starts from the
    grip's N and slides at Coulomb's mu N. The default circle takes it off (test above)."""
    cfg = default_gripper()
    obj = GraspObject(_inscribed_circle(cfg, 0.76 * L), friction=0.5)
    r = simulate_grip(cfg, obj, preload=0.005 * L, pulls={"z"}, hold_pose=True)
    assert r.diagnostics["z_pull_armature"].startswith("kept")
    assert r.pull_z.normal_force[0] == pytest.approx(r.normal_force_total, rel=tol.SIM_PULL_START_REL)
    assert r.holding_force_z == pytest.approx(0.5 * r.pull_z.normal_force_at_value, rel=tol.SIM_SLIDING_FORCE_REL)


@pytest.mark.slow
def test_held_rectangle_jams_in_the_axial_pull():
    """The default study's element-D rectangle, held flush on the stiff segments: pushing its x on
    along -x only presses it into the fingers' curved parts, so the pull stops as jammed once the
    lock force passes JAM_FORCE times N_total, and says it is a lower bound."""
    from leafgrip.analytic.polygon_fit import fit_rectangle
    from leafgrip.sim.pulls import JAM_FORCE
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.shape == "rectangle")
    obj = GraspObject(fit_rectangle(*bend_lines(case.config), grip=case.rectangle_grip).geometry)
    r = simulate_grip(case.config, obj, preload=case.preloads[0], pulls={"x"}, hold_pose=True)
    assert r.pull_x.outcome is PullOutcome.JAMMED and not r.pull_x.left_grip
    assert r.pullout_force_x > JAM_FORCE * r.normal_force_total
    assert np.all(np.diff(r.pull_x.displacement) >= -1e-12)  # the prescribed x only moves along -x


@pytest.mark.slow
def test_a_jump_along_z_is_reported_as_stick_slip():
    """The default study's turned ellipse sticks while its contacts share the pull unevenly, then
    jumps along z: the pull says stick-slip and reports the force just before the jump, not the
    mean over the transient that crossed the sliding window."""
    from leafgrip.sim.pulls import JUMP_SPEED
    from leafgrip.validation.run import ideal_shape
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.shape == "ellipse")
    _, shape = ideal_shape(case, *bend_lines(case.config))
    r = simulate_grip(case.config, GraspObject(shape, friction=case.friction), preload=case.preloads[0], pulls={"z"})
    p = r.pull_z
    assert p.outcome is PullOutcome.STICK_SLIP and p.left_grip
    speed = np.diff(p.displacement) / np.diff(p.time)
    pull_speed = p.rate / _spring(r)
    first = int(np.flatnonzero(speed > JUMP_SPEED * pull_speed)[0])
    assert p.value == pytest.approx(p.force[: first + 1].max())
    assert p.normal_force_at_value == p.normal_force[int(np.argmax(p.force[: first + 1]))]
    assert p.displacement[first] < r.settings.slide_window_L[0] * L < p.displacement[first + 1]
