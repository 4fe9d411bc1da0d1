"""The analytic grip condition (issue 5, first part): zero force at delta_d = 0 with the ideal object,
the object's balance, the drive force as the stroke derivative of the stored energy, refinement."""

import numpy as np
import pytest
import tolerances as tol

from leafgrip.analytic import ParameterError, bend_lines, fit_ellipse, measure_contact
from leafgrip.analytic.catalogue import default_gripper
from leafgrip.analytic.grip import GripSettings, solve_grip
from leafgrip.analytic.pullout import pullout

CFG = default_gripper()
L = CFG.finger.length
PRELOAD = -0.005 * L


@pytest.fixture(scope="module")
def circle():
    upper, lower = bend_lines(CFG)
    return fit_ellipse(upper, lower, shape="circle").ellipse


@pytest.fixture(scope="module")
def grip(circle):
    return solve_grip(CFG, circle, PRELOAD, settings=GripSettings(elements=80), method="discrete")


def test_the_return_stroke_loads_the_circle(grip):
    assert grip.loaded and grip.normal_force_total > 1.0
    assert grip.kkt_residual <= GripSettings().kkt_tol
    assert grip.holding_force_z == pytest.approx(0.5 * grip.normal_force_total)
    assert grip.contact_lengths[0] == pytest.approx(grip.contact_lengths[1], rel=1e-6)
    assert abs(grip.object_pose[1]) < 1e-9 * L


def test_object_is_in_equilibrium(grip, circle):
    force, moment = grip.object_resultant()
    assert np.hypot(*force) <= tol.GRIP_BALANCE * grip.normal_force_total
    assert abs(moment) <= tol.GRIP_BALANCE * grip.normal_force_total * circle.semi_axes[0]


def test_ideal_object_at_zero_preload_touches_without_force(grip, circle):
    """delta_d = 0: the load-condition bend lines (to the discretisation's O(h^2)), contact over the
    ideal object's arc, no force, the load condition's drive force."""
    upper, lower = bend_lines(CFG)
    errors = []
    for n in (40, 80):
        g = solve_grip(CFG, circle, 0.0, settings=GripSettings(elements=n), method="discrete")
        errors.append(
            max(
                np.max(np.hypot(*(pts - np.column_stack([b.at(s).x, b.at(s).y])).T))
                for pts, s, b in zip(g.centerlines, g.arc_lengths, (upper, lower))
            )
            / L
        )
        assert g.normal_force_total <= tol.GRIP_ZERO_PRELOAD * grip.normal_force_total
        assert g.contact_length > 0.25 * L  # most of the ideal circle's 0.29 L of contact
    assert errors[1] <= tol.GRIP_LOAD_SHAPE_L and errors[0] / errors[1] >= tol.GRIP_CONVERGENCE_RATIO
    assert g.drive_force == pytest.approx(upper.drive_force[0] + lower.drive_force[0], rel=tol.GRIP_LOAD_FORCE_REL)


@pytest.mark.slow
def test_drive_force_is_the_stroke_derivative_of_the_energy(grip, circle):
    eps = 1e-5 * L
    s = GripSettings(elements=80)
    up = solve_grip(CFG, circle, PRELOAD + eps, settings=s, method="discrete")
    down = solve_grip(CFG, circle, PRELOAD - eps, settings=s, method="discrete")
    dU = (up.strain_energy - down.strain_energy) / (2 * eps)
    assert dU == pytest.approx(-grip.drive_force, rel=tol.GRIP_ENERGY_REL)


@pytest.mark.slow
def test_normal_force_converges_at_second_order(circle):
    n = [
        solve_grip(CFG, circle, PRELOAD, settings=GripSettings(elements=k), method="discrete").normal_force_total
        for k in (40, 80, 160)
    ]
    ratio = (n[1] - n[0]) / (n[2] - n[1])
    assert ratio >= tol.GRIP_CONVERGENCE_RATIO, n


def _assert_row_gradients(rows, th, pose, gth, gpose, near):
    """Contact rows' gradients (theta and pose) against central differences (step 1e-6) on the rows
    ``near`` contact, relative to the largest."""

    def central(f, x, k):
        step = 1e-6 * np.eye(len(x))[k]
        return (f(x + step) - f(x - step)) / 2e-6

    fd = np.column_stack([central(lambda t: rows(t, pose), th, j) for j in range(len(th))])
    assert np.max(np.abs(fd - gth)[near]) <= tol.GRIP_ELEMENT_GRADIENT * np.max(np.abs(gth[near]))
    fd_pose = np.column_stack([central(lambda p: rows(th, p), pose, j) for j in range(3)])
    assert np.max(np.abs(fd_pose - gpose)[near]) <= tol.GRIP_ELEMENT_GRADIENT * np.max(np.abs(gpose[near]))


def test_an_element_meets_the_ellipse_anywhere_along_it():
    """The constraint of an element on an ellipse is the least of its implicit function along the
    element's bowed surface (dense sampling gives the same), with gradients that finite
    differences confirm near contact."""
    from leafgrip.analytic.contact import Ellipse
    from leafgrip.analytic.grip import _element_rows, _Finger

    upper, _ = bend_lines(CFG)
    fg = _Finger(upper, 40, -1.0)
    rng = np.random.default_rng(3)
    th = fg.theta0 + 0.02 * rng.standard_normal(40)
    pose = np.array([1e-4, -2e-4, 0.05])
    mid = upper.at(0.5 * L)  # an ellipse under the finger's middle, just touching it
    shape = Ellipse((float(mid.x), float(mid.y) - 0.07 * L), (0.12 * L, 0.07 * L), 0.3)
    g, gth, gpose, _, q = _element_rows(fg, th, pose, shape)
    near = np.flatnonzero(g < 2.0)
    assert len(near) and np.any((q[near] > 0.0) & (q[near] < 1.0))
    phi = fg.node_angles(th)
    r = fg.positions(th)
    ca, sa = np.cos(shape.angle + pose[2]), np.sin(shape.angle + pose[2])
    centre = np.asarray(shape.center) + pose[:2]
    dense = np.linspace(0.0, 1.0, 20001)
    for i in near:
        e = np.array([np.cos(th[i]), np.sin(th[i])])
        n = np.array([-e[1], e[0]])
        bow = 0.5 * fg.h * (phi[i + 1] - phi[i])
        pts = (
            r[i]
            + dense[:, None] * fg.h * e
            + (fg.side * 0.5 * CFG.finger.thickness - dense * (1 - dense) * bow)[:, None] * n
        )
        d = pts - centre
        u, v = ca * d[:, 0] + sa * d[:, 1], -sa * d[:, 0] + ca * d[:, 1]
        least = np.min((u / shape.semi_axes[0]) ** 2 + (v / shape.semi_axes[1]) ** 2 - 1.0)
        assert g[i] == pytest.approx(least, abs=1e-9 * (1.0 + abs(least)))

    _assert_row_gradients(lambda t, p: _element_rows(fg, t, p, shape)[0], th, pose, gth, gpose, near)


@pytest.mark.parametrize("touching", ["side", "corner"])
def test_an_element_meets_a_polygon_anywhere_along_it(touching):
    """The constraint of an element on a convex polygon is the least of the polygon's outside
    function (the largest side-plane clearance) along the element's bowed surface (dense sampling
    gives the same), whether a flat side or a corner meets it; at a corner the row's gradient is
    normal to the element (the corner's force is); gradients confirmed by finite differences."""
    from leafgrip.analytic.contact import Polygon
    from leafgrip.analytic.grip import _Finger, _polygon_element_rows, _PolygonObject

    upper, _ = bend_lines(CFG)
    fg = _Finger(upper, 40, +1.0)  # the upper finger's outer surface, met from above its middle
    rng = np.random.default_rng(4)
    th = fg.theta0 + 0.002 * rng.standard_normal(40)  # (small beside the 0.08 rad an element turns)
    pose = np.array([1e-4, -2e-4, 0.02])
    crest = upper.at(np.linspace(0.0, L, 2001))
    k = int(np.argmax(crest.y))  # the finger's highest point, where it is level
    bottom = np.array([float(crest.x[k]), float(crest.y[k]) + 0.5 * CFG.finger.thickness])
    if touching == "side":  # a flat bottom side on the finger's top
        w, h = 0.1 * L, 0.05 * L
        corners = bottom + np.array([[-w, 0.0], [w, 0.0], [w, h], [-w, h]])
    else:  # a diamond with its bottom corner there
        r = 0.05 * L
        corners = bottom + np.array([[0.0, 0.0], [r, r], [0.0, 2 * r], [-r, r]])
    body = _PolygonObject(Polygon(corners), L)
    g, gth, gpose, gp, q = _polygon_element_rows(fg, th, pose, body)
    near = np.flatnonzero(g < 0.003)
    assert len(near) and np.any((q[near] > 0.0) & (q[near] < 1.0))
    phi, r_nodes = fg.node_angles(th), fg.positions(th)
    R = np.array([[np.cos(pose[2]), -np.sin(pose[2])], [np.sin(pose[2]), np.cos(pose[2])]])
    vertices = body.local @ R.T + body.center0 + pose[:2]
    normals = body.normals @ R.T

    def outside(i, fractions):  # the outside function along element i's surface (L)
        e = np.array([np.cos(th[i]), np.sin(th[i])])
        n = np.array([-e[1], e[0]])
        bow = 0.5 * fg.h * (phi[i + 1] - phi[i])
        lift = fg.side * 0.5 * CFG.finger.thickness - fractions * (1 - fractions) * bow
        pts = r_nodes[i] + fractions[:, None] * fg.h * e + lift[:, None] * n
        return np.max(np.einsum("kmj,mj->km", pts[:, None, :] - vertices[None], normals), axis=1) / L

    for i in near:  # a coarse search, then a fine one about its least (a corner's least is a kink)
        coarse = np.linspace(0.0, 1.0, 2001)
        at = coarse[np.argmin(outside(i, coarse))]
        fine = np.linspace(max(at - 1e-3, 0.0), min(at + 1e-3, 1.0), 20001)
        assert g[i] == pytest.approx(np.min(outside(i, fine)), abs=1e-10)
    contact = near[np.argmin(g[near])]
    tangent = np.array([np.cos(th[contact]), np.sin(th[contact])])
    p_tangent = fg.h * tangent - (1.0 - 2.0 * q[contact]) * 0.5 * fg.h * np.diff(phi)[contact] * np.array(
        [-tangent[1], tangent[0]]
    )
    off_normals = np.abs(gp[contact, 0] * normals[:, 1] - gp[contact, 1] * normals[:, 0]) / np.hypot(*gp[contact])
    if touching == "corner":  # between the two sides' normals, and normal to the element's surface
        assert np.min(off_normals) > 0.1
        assert abs(gp[contact] @ p_tangent) <= 1e-9 * np.hypot(*gp[contact]) * fg.h
    else:  # the flat side's normal
        assert np.min(off_normals) <= 1e-12

    _assert_row_gradients(lambda t, p: _polygon_element_rows(fg, t, p, body)[0], th, pose, gth, gpose, near)


@pytest.mark.slow
def test_a_contact_between_nodes_converges_to_the_exact_grip():
    """The held Model 1 small circle (radius 1.29 mm) touches each finger at one point 0.07 mm from
    the nearest node of the 160-, 320- and 640-element meshes: the discrete grip, its contact met
    anywhere along an element, puts the contact point between the nodes where the exact grip has
    it, and its N_total and drive force extrapolate at order 2 to the exact ones."""
    from leafgrip.validation.run import ideal_shape
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.name == "model1-y0.1-small-circle")
    _, shape = ideal_shape(case, *bend_lines(case.config))
    preload, length = case.preloads[0], case.config.finger.length
    exact = solve_grip(case.config, shape, preload, hold_pose=True)
    coarse, fine = (
        solve_grip(case.config, shape, preload, settings=GripSettings(elements=n), hold_pose=True, method="discrete")
        for n in (80, 160)
    )
    for name in ("normal_force_total", "drive_force"):
        a, b = getattr(coarse, name), getattr(fine, name)
        assert b + (b - a) / 3 == pytest.approx(getattr(exact, name), rel=tol.GRIP_BETWEEN_NODES_REL), name
    (point,) = exact.fingers[0].contacts
    f = fine.fingers[0]
    weights = f.normal_force / f.normal_force.sum()
    assert np.count_nonzero(weights > 1e-6) == 2  # shared by the two nodes of one element
    assert abs(float(weights @ f.s) - point.s_start) <= tol.GRIP_BETWEEN_NODES_L * length


def test_bad_input_is_named(circle):
    with pytest.raises(ParameterError, match="shape"):
        solve_grip(CFG, "circle", PRELOAD, method="discrete")
    with pytest.raises(ParameterError, match="preload"):
        solve_grip(CFG, circle, -0.2, method="discrete")
    with pytest.raises(ParameterError, match="mu"):
        solve_grip(CFG, circle, PRELOAD, mu=-1, method="discrete")
    with pytest.raises(ParameterError, match="elements"):
        GripSettings(elements=2)


@pytest.mark.slow
def test_the_ideal_ellipse_turns_out_of_a_preloaded_grip():
    """The max-contact ellipse of the default gripper (taller than wide) is held at angle 0 only as
    an unstable equilibrium: free to turn, it rotates to a state of lower energy and much less force."""
    upper, lower = bend_lines(CFG)
    ellipse = fit_ellipse(upper, lower, shape="ellipse").ellipse
    s = GripSettings(elements=40)
    held = solve_grip(CFG, ellipse, PRELOAD, settings=s, hold_angle=True, method="discrete")
    free = solve_grip(CFG, ellipse, PRELOAD, settings=s, method="discrete")
    assert held.object_pose[2] == 0.0 and abs(free.object_pose[2]) > 0.1
    assert free.strain_energy < held.strain_energy
    assert free.normal_force_total < 0.5 * held.normal_force_total


@pytest.fixture(scope="module")
def box():
    """A box scaled until it touches the load-condition fingers (its corners press on the lens)."""
    from test_sim_grip import _touching

    return _touching(CFG, [[0.25, -0.1], [0.45, -0.1], [0.45, 0.1], [0.25, 0.1]])


@pytest.mark.slow
def test_polygon_grip_balances_and_its_energy_gives_the_drive_force(box):
    s = GripSettings(elements=40)
    g = solve_grip(CFG, box, PRELOAD, settings=s, method="discrete")
    assert g.loaded and g.kkt_residual <= s.kkt_tol
    force, moment = g.object_resultant()
    assert np.hypot(*force) <= tol.GRIP_BALANCE * g.normal_force_total
    assert abs(moment) <= tol.GRIP_BALANCE * g.normal_force_total * L
    eps = 1e-5 * L
    up, down = (solve_grip(CFG, box, PRELOAD + e, settings=s, method="discrete") for e in (eps, -eps))
    assert (up.strain_energy - down.strain_energy) / (2 * eps) == pytest.approx(-g.drive_force, rel=tol.GRIP_ENERGY_REL)
    # the corners may not slip between the nodes: no corner lies beyond a finger surface polyline
    from leafgrip.analytic.contact import Surface

    surfaces = [Surface.from_points(f.surface) for f in g.fingers]
    assert not measure_contact(g.held_shape, *surfaces, length_scale=L).penetrates


def test_non_convex_polygons_are_refused():
    from leafgrip.analytic import Polygon

    with pytest.raises(ParameterError, match="convex"):
        solve_grip(CFG, Polygon(np.array([[0, 0], [0.02, 0.02], [0.02, 0], [0, 0.02]])), PRELOAD, method="discrete")


@pytest.fixture(scope="module")
def fig58():
    """The default study's fig. 5.8 case: two different element-D fingers and their ideal triangle."""
    from leafgrip.analytic.polygon_fit import fit_triangle
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.shape == "triangle")
    return case.config, fit_triangle(*bend_lines(case.config)).geometry, case.preloads[0]


@pytest.mark.slow
def test_held_triangle_keeps_its_pose_and_the_holder_takes_the_rest(fig58):
    from leafgrip.analytic.rollover import grip_rollover

    cfg, tri, preload = fig58
    # (at 20 elements the lower finger loses its contact and SLSQP ends the +-eps grips at its iteration limit)
    s = GripSettings(elements=40)
    g = solve_grip(cfg, tri, preload, settings=s, hold_pose=True, method="discrete")
    assert g.loaded and g.kkt_residual <= s.kkt_tol
    assert g.object_pose == pytest.approx((*tri.centroid, 0.0), abs=1e-15)
    eps = 1e-5 * cfg.finger.length
    up, down = (solve_grip(cfg, tri, preload + e, settings=s, hold_pose=True, method="discrete") for e in (eps, -eps))
    assert (up.strain_energy - down.strain_energy) / (2 * eps) == pytest.approx(-g.drive_force, rel=tol.GRIP_ENERGY_REL)
    # the fingers push the blunt wedge out of the lens (towards -x): the holder supplies the rest
    force, moment = g.object_resultant()
    assert force[0] < -0.5 * g.normal_force_total
    check = grip_rollover(g, 0.5)
    assert check.moment_about_G == pytest.approx(moment, rel=1e-12)  # the object's centre is G (eq. 32)
    assert check.centroid == pytest.approx(tri.centroid, abs=1e-15)
    assert check.margin == pytest.approx(check.friction_available - abs(check.friction_needed))
    # pulled along -x it comes free at once without the fingers snapping: released, not a jump
    curve = pullout(cfg, tri, preload, 0.5, s, steps=4, grip=g, hold_pose=True)
    assert curve.outcome == "released"
    free = solve_grip(cfg, tri, preload, settings=s, method="discrete")  # frictionless and free, nothing holds it
    assert not free.loaded
