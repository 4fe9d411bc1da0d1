"""Contact geometry and the max-contact ellipse / circle fits (issue 3, first part)."""

import numpy as np
import pytest
import tolerances as tol

from leafgrip.analytic import Finger, GripperConfig, ParameterError, bend_lines
from leafgrip.analytic.contact import Ellipse, ellipse_signed_distance, ellipse_signed_distance_near, measure_contact
from leafgrip.analytic.fit import axis_circle, fit_ellipse


def test_ellipse_distance_is_the_orthogonal_distance():
    """Points built as foot point + r * unit normal have signed distance r (inside and outside)."""
    rng = np.random.default_rng(0)
    for a, b in ((0.3, 0.12), (0.12, 0.3), (0.2, 0.2)):
        t = rng.uniform(0, 2 * np.pi, 4000)
        r = rng.uniform(-0.5, 1.0, 4000) * min(a, b) ** 2 / max(a, b)  # inside the evolute's reach
        n = np.c_[b * np.cos(t), a * np.sin(t)]
        n /= np.linalg.norm(n, axis=1)[:, None]
        p = np.c_[a * np.cos(t), b * np.sin(t)] + r[:, None] * n
        assert np.max(np.abs(ellipse_signed_distance(p[:, 0], p[:, 1], a, b) - r)) < tol.DISTANCE
        near = np.abs(r) < 4e-3
        assert np.max(np.abs(ellipse_signed_distance_near(p[near, 0], p[near, 1], a, b) - r[near])) < tol.DISTANCE


def test_the_depth_inside_is_the_signed_distance_of_the_inside_points():
    """``depth_inside`` (the penetration search's distances) is ``signed_distance`` where that is
    negative and +inf elsewhere, for a turned ellipse, a circle and a polygon."""
    from leafgrip.analytic.contact import Polygon

    rng = np.random.default_rng(5)
    points = rng.uniform(-0.4, 0.4, (3000, 2))
    shapes = (
        Ellipse((0.02, -0.01), (0.3, 0.12), 0.7),
        Ellipse((0.02, -0.01), (0.2, 0.2)),
        Polygon(np.array([[-0.2, -0.1], [0.25, -0.15], [0.1, 0.3]])),
    )
    for shape in shapes:
        d, depth = shape.signed_distance(points), shape.depth_inside(points)
        inside = d < 0.0
        assert 0 < np.count_nonzero(inside) < len(points)
        assert np.array_equal(depth[inside], d[inside]) and np.all(np.isinf(depth[~inside]))


def test_contact_length_of_a_line_tangent_to_a_circle():
    """Surface y = r over a circle of radius r: in contact where sqrt(x^2 + r^2) - r <= delta_c, i.e.
    over a length 2 sqrt(2 r delta_c + delta_c^2); the other finger (y = -2r) touches nothing."""
    r, dc = 0.2, 1e-3
    x = np.linspace(-0.5, 0.5, 1601)
    upper, lower = np.c_[x, np.full_like(x, r)], np.c_[x, np.full_like(x, -2 * r)]
    m = measure_contact(Ellipse((0.0, 0.0), (r, r)), upper, lower, delta_c=dc, delta_p=1e-6)
    expected = 2 * np.sqrt(2 * r * dc + dc**2)
    assert m.contact_length == pytest.approx(expected, rel=tol.CONTACT_LENGTH_REL)
    assert m.contact_lengths[1] == 0.0 and len(m.contact_intervals[0]) == 1
    s0, s1 = m.contact_intervals[0][0]
    assert s1 - s0 == pytest.approx(expected, rel=tol.CONTACT_LENGTH_REL)
    assert abs(m.min_clearance) < 1e-15 and not m.penetrates
    m2 = measure_contact(Ellipse((0.0, 0.01), (r, r)), upper, lower, delta_c=dc, delta_p=1e-6)
    assert m2.penetrates and m2.min_clearance == pytest.approx(-0.01, abs=1e-6)


def synthetic_surfaces(xc=0.4, a=0.3, b=0.2, t1=0.6, t2=2.5, k=4.0, n=1601):
    """Upper surface: the ellipse arc for parameter angles [t1, t2], continued beyond both ends by
    curves that leave it tangentially and bend away outward; lower surface: its mirror image."""
    ts = np.linspace(t1, t2, n // 2)
    arc = np.c_[xc + a * np.cos(ts), b * np.sin(ts)]

    def tail(t, direction):
        p = np.array([xc + a * np.cos(t), b * np.sin(t)])
        tangent = direction * np.array([-a * np.sin(t), b * np.cos(t)])
        tangent /= np.linalg.norm(tangent)
        out = np.array([np.cos(t) / a, np.sin(t) / b])
        out /= np.linalg.norm(out)
        s = np.linspace(0, 0.15, n // 4)[1:]
        return p + s[:, None] * tangent + (k * s**2)[:, None] * out

    upper = np.vstack([tail(t2, +1)[::-1], arc[::-1], tail(t1, -1)])
    return upper, upper * np.array([1.0, -1.0])


def test_max_contact_ellipse_recovers_a_known_ellipse():
    up, lo = synthetic_surfaces()
    fit = fit_ellipse(up, lo, delta_c=1e-3, delta_p=1e-6)
    truth = measure_contact(Ellipse((0.4, 0.0), (0.3, 0.2)), up, lo, 1e-3, 1e-6)
    assert fit.symmetric
    assert np.hypot(fit.center[0] - 0.4, fit.center[1]) < tol.FIT_RECOVERY
    assert abs(fit.semi_axes[0] - 0.3) < tol.FIT_RECOVERY and abs(fit.semi_axes[1] - 0.2) < tol.FIT_RECOVERY
    assert fit.contact_length >= truth.contact_length * (1 - tol.CONTACT_LENGTH_REL)
    assert fit.min_clearance >= -1e-6


def test_max_contact_circle_recovers_a_known_circle():
    up, lo = synthetic_surfaces(xc=0.35, a=0.25, b=0.25)
    fit = fit_ellipse(up, lo, shape="circle", delta_c=1e-3, delta_p=1e-6)
    assert fit.semi_axes[0] == fit.semi_axes[1]
    assert abs(fit.center[0] - 0.35) < tol.FIT_RECOVERY and abs(fit.semi_axes[0] - 0.25) < tol.FIT_RECOVERY


def test_general_case_recovers_a_rotated_ellipse():
    """Both surfaces of the synthetic case turned by 0.3 rad and moved: without the mirror symmetry the
    centre, both axes and the angle are free, and the fit finds the turned ellipse."""
    up, lo = synthetic_surfaces()
    ang, shift = 0.3, np.array([0.05, -0.02])
    R = np.array([[np.cos(ang), -np.sin(ang)], [np.sin(ang), np.cos(ang)]])
    fit = fit_ellipse(up @ R.T + shift, lo @ R.T + shift, delta_c=1e-3, delta_p=1e-6)
    assert not fit.symmetric
    center = R @ np.array([0.4, 0.0]) + shift
    assert np.hypot(*(np.array(fit.center) - center)) < tol.FIT_RECOVERY
    assert abs(fit.semi_axes[0] - 0.3) < tol.FIT_RECOVERY and abs(fit.semi_axes[1] - 0.2) < tol.FIT_RECOVERY
    assert abs(fit.angle - ang) < 1e-3
    assert fit.min_clearance >= -1e-6


@pytest.mark.parametrize("model, phi0", [("clamped-pinned", None), ("clamped-clamped", np.radians(23))])
@pytest.mark.parametrize("y0", [0.0, 0.1])
@pytest.mark.parametrize("stroke", [0.1, 0.25])
@pytest.mark.parametrize("shape", ["ellipse", "circle"])
def test_thesis_cases_never_penetrate_and_touch_both_fingers(model, phi0, y0, stroke, shape):
    upper, lower = bend_lines(GripperConfig(model, y0, stroke, Finger(1.0, 1.0), phi0=phi0))
    fit = fit_ellipse(upper, lower, shape=shape)
    again = measure_contact(fit.ellipse, upper, lower)
    assert fit.min_clearance >= -1e-6 and not again.penetrates
    assert again.contact_length == pytest.approx(fit.contact_length, rel=1e-12)
    assert fit.contact_lengths[0] == pytest.approx(fit.contact_lengths[1], rel=1e-6)  # mirror image
    assert fit.contact_length > 0.05
    assert fit.center[1] == 0.0 and fit.angle == 0.0
    # No circle or ellipse of the family holds more: the ellipse fit beats the best circle.
    if shape == "ellipse":
        assert fit.contact_length >= fit_ellipse(upper, lower, shape="circle").contact_length - 1e-9


@pytest.mark.parametrize(
    "model, phi0, y0", [("clamped-clamped", 0.4, 0.1), ("clamped-pinned", None, 0.1), ("clamped-pinned", None, 0.0)]
)
def test_axis_circle_touches_the_nearer_finger_surface(model, phi0, y0):
    """The circle on the axis at x touches the contact surface: its radius is the least distance from
    (x, 0) to the surface, densely sampled, and it does not cross it; symmetric fingers touch alike."""
    from leafgrip.analytic.gripper import contact_surface

    cfg = GripperConfig(model=model, y0=y0, stroke=0.15, finger=Finger(1.0, 1.0, thickness=0.003), phi0=phi0)
    upper, lower = bend_lines(cfg)
    for x in (0.3, 0.6, 0.76):
        circle = axis_circle(upper, lower, x)
        r = circle.semi_axes[0]
        assert circle.center == (x, 0.0) and circle.semi_axes[1] == r
        for bend, other in ((upper, lower), (lower, upper)):
            s = np.linspace(0.0, 1.0, 2001)
            k = int(np.argmin(np.hypot(*(contact_surface(bend, other, s) - [x, 0.0]).T)))
            s = np.linspace(s[max(k - 2, 0)], s[min(k + 2, 2000)], 2001)  # 1e-6 L apart near the closest point
            d = np.hypot(*(contact_surface(bend, other, s) - [x, 0.0]).T)
            assert d.min() == pytest.approx(r, abs=tol.AXIS_CIRCLE_L)
    with pytest.raises(ParameterError) as err:
        axis_circle(upper, lower, 0.9)  # past the drive at 0.85
    assert err.value.parameter == "x"


def test_fit_input_errors():
    x = np.linspace(0, 1, 50)
    up = np.c_[x, 0.1 * np.sin(np.pi * x)]
    with pytest.raises(ParameterError) as info:
        fit_ellipse(up[:3], -up[:3])
    assert "at least" in str(info.value)
    with pytest.raises(ParameterError) as info:
        fit_ellipse(up, np.c_[x, 0.2 - 0.4 * x])  # the lower "finger" crosses the upper one
    assert "cross" in str(info.value)
    with pytest.raises(ParameterError) as info:
        fit_ellipse(up[np.random.default_rng(1).permutation(50)], -up)
    assert "ordered" in str(info.value)
    with pytest.raises(ParameterError) as info:
        fit_ellipse(up, -up, method="fitzgibbon")
    assert info.value.parameter == "method"


# ----- the thesis's chapter-4 algorithm
from leafgrip.analytic.report import thesis_fit_cases  # noqa: E402
from leafgrip.analytic.thesis_fit import ThesisSettings, conic_ellipse  # noqa: E402

THESIS_CASES = thesis_fit_cases()


def test_conic_fit_and_eq_22_26_recover_an_axis_parallel_ellipse():
    """Module 2 on exact points of (x - 0.3)^2 / 0.25^2 + (y - 0.02)^2 / 0.15^2 = 1: centre and
    semi-axes from eq. 22-26; the semi-major axis lies along x below the 0.15 stroke and along y above."""
    t = np.linspace(0.3, 2.0, 60)
    pts = np.c_[0.3 + 0.25 * np.cos(t), 0.02 + 0.15 * np.sin(t)]
    x0, y0, ax, by = conic_ellipse(pts, 0.10, 0.15)
    assert (x0, y0, ax, by) == pytest.approx((0.3, 0.02, 0.25, 0.15), abs=1e-12)
    pts_tall = np.c_[0.3 + 0.15 * np.cos(t), 0.02 + 0.25 * np.sin(t)]
    assert conic_ellipse(pts_tall, 0.25, 0.15) == pytest.approx((0.3, 0.02, 0.15, 0.25), abs=1e-12)
    # The thesis's rule picks the axis by the stroke, not by the data: on the tall ellipse at a small
    # stroke it reports the axes swapped, as the thesis program does.
    assert conic_ellipse(pts_tall, 0.10, 0.15)[2:] == pytest.approx((0.25, 0.15), abs=1e-12)
    assert conic_ellipse(np.c_[t, 2 * t + 1], 0.1, 0.15) is None  # a line is no ellipse


@pytest.mark.parametrize("cfg", THESIS_CASES, ids=lambda c: f"{c.model}-y0={c.y0}-phi0={c.phi0}-d={c.stroke}")
def test_max_contact_beats_the_thesis_method_and_neither_penetrates(cfg):
    upper, lower = bend_lines(cfg)
    thesis = fit_ellipse(upper, lower, method="thesis")
    best = fit_ellipse(upper, lower)
    for fit in (thesis, best):
        again = measure_contact(fit.ellipse, upper, lower)
        assert not again.penetrates and fit.min_clearance >= -fit.delta_p
    assert best.contact_length >= thesis.contact_length
    info = thesis.history[-1]
    assert info["stage"] == "result" and 0.0 < info["shrink"] <= 1.0


def test_thesis_operation_modes_and_settings():
    upper, lower = bend_lines(GripperConfig("clamped-clamped", 0.0, 0.15, Finger(1.0, 1.0)))
    one = fit_ellipse(upper, lower, method="thesis", settings=ThesisSettings(mode=1))
    two = fit_ellipse(upper, lower, method="thesis", settings=ThesisSettings(mode=2, n=5))
    assert len([h for h in one.history if "iteration" in h and "stage" not in h]) <= 2
    assert len([h for h in two.history if "iteration" in h and "stage" not in h]) <= 10
    for bad, parameter in (
        (dict(mode=4), "mode"),
        (dict(n=0), "n"),
        (dict(window=1.5), "window"),
        (dict(tol_y=0.0), "tol_y"),
    ):
        with pytest.raises(ParameterError) as info:
            ThesisSettings(**bad)
        assert info.value.parameter == parameter
    with pytest.raises(ParameterError):
        fit_ellipse(upper, lower, method="thesis", shape="circle")
