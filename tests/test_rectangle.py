"""Rectangles between reinforced segments (thesis 5.2-5.3)."""

import numpy as np
import pytest

from leafgrip.analytic import Finger, GripperConfig, ParameterError, Reinforcement, bend_lines, measure_contact
from leafgrip.analytic.polygon_fit import fit_rectangle

ELEMENT_D = (Reinforcement(0.1, 0.3, 1e6), Reinforcement(0.4, 0.6, 1e6), Reinforcement(0.7, 0.9, 1e6))


def fingers(arrangement, model="clamped-clamped", y0=0.0, phi0=0.0, d=0.1, segments=ELEMENT_D):
    return bend_lines(GripperConfig(model, y0, d, Finger(1.0, 1.0, segments), phi0=phi0, arrangement=arrangement))


@pytest.mark.parametrize("grip", ["symmetric", "parallel"])
@pytest.mark.parametrize("d", [0.1, 0.2])
def test_symmetric_grip_sits_flush_on_the_flat_middle_segments(d, grip):
    """y0 = 0, phi0 = 0: each finger is symmetric about s = L/2, so its middle segment is flat and
    horizontal at the lens's height (a parallel grip too, fig. 5.3). The rectangle's long sides lie
    on both middle segments and end a corner clearance short of each segment end."""
    upper, lower = fingers("symmetric", d=d)
    r = fit_rectangle(upper, lower, grip=grip)
    apex = upper.at(0.5)
    # Factor 1e6 leaves the segment bowed by its elastic sagitta M l^2 / (8 z EI) ~ 3e-8 L.
    assert r.height == pytest.approx(2 * apex.y, abs=1e-6)
    assert r.angle == 0.0 and r.center == pytest.approx((apex.x, 0.0), abs=1e-9)
    segment = 0.2  # the middle segment's length (straight: factor 1e6)
    assert segment - 4 * r.delta_c < r.width < segment
    assert r.contact_lengths[0] == pytest.approx(r.contact_lengths[1], rel=1e-9)
    assert r.contact_length >= 2 * r.width
    assert r.min_clearance >= -r.delta_p and np.all(r.corner_clearances >= 2 * r.delta_c - 1e-12)
    assert r.slopes_within_tol


def test_transposed_grip_is_parallel_to_the_segments_and_never_penetrates():
    upper, lower = fingers("transposed", y0=0.1, phi0=np.radians(23))
    r = fit_rectangle(upper, lower, grip="transposed")
    seg_angle = upper.at(0.5).theta
    assert r.angle == pytest.approx(seg_angle, abs=1e-6)
    assert r.slopes_within_tol and r.contact_length > 1.9 * r.width
    assert not measure_contact(r.geometry, upper, lower).penetrates
    assert np.all(r.corner_clearances >= 2 * r.delta_c - 1e-12)


def test_range_approach_loses_the_parallel_slope_but_stays_outside_the_fingers():
    """The thesis's second approach: lines fitted over a longer range are not parallel to the
    segment (the 0.1% slope check fails) and the corners are pulled in until they are clear."""
    upper, lower = fingers("transposed", y0=0.1, phi0=np.radians(23))
    r = fit_rectangle(upper, lower, grip="transposed", approach="range")
    assert not r.slopes_within_tol
    assert r.min_clearance >= -r.delta_p and np.all(r.corner_clearances >= 2 * r.delta_c - 1e-12)


def test_rectangle_input_errors():
    plain = bend_lines(GripperConfig("clamped-clamped", 0.0, 0.1, Finger(1.0, 1.0)))
    with pytest.raises(ParameterError) as info:
        fit_rectangle(*plain)
    assert info.value.parameter == "upper.finger.reinforcements"
    upper, lower = fingers("symmetric")
    with pytest.raises(ParameterError) as info:
        fit_rectangle(upper, lower, grip="diagonal")
    assert info.value.parameter == "grip"
    with pytest.raises(ParameterError) as info:
        fit_rectangle(upper, lower, corner_clearance=-1.0)
    assert info.value.parameter == "corner_clearance"
    # Tilted middle segments in a symmetric grip hold no rectangle with flush sides: it says so.
    tilted = fingers("symmetric", y0=0.1, phi0=np.radians(23), d=0.2)
    with pytest.raises(ParameterError) as info:
        fit_rectangle(*tilted, grip="symmetric")
    assert "no rectangle" in str(info.value)


# ----- triangles (thesis 5.4)
from leafgrip.analytic import LowerFinger  # noqa: E402
from leafgrip.analytic.contact import finger_surfaces  # noqa: E402
from leafgrip.analytic.polygon_fit import fit_triangle  # noqa: E402


def test_triangle_wedged_between_two_reinforced_segments():
    """Element D on both fingers: the triangle's sides L1, L2 lie on a segment of each finger, V0 where
    their lines meet inside the zone; centroid by eq. 32; nothing crosses a finger."""
    finger = Finger(1.0, 1.0, ELEMENT_D)
    cfg = GripperConfig(
        "clamped-clamped",
        0.1,
        0.15,
        finger,
        phi0=np.radians(23),
        arrangement="custom",
        lower=LowerFinger(finger, "clamped-clamped", 0.0, 0.0),
    )
    upper, lower = bend_lines(cfg)
    tri = fit_triangle(upper, lower)
    assert tri.centroid == pytest.approx(tuple(tri.vertices.mean(axis=0)), abs=1e-15)
    assert tri.min_clearance >= -tri.delta_p
    assert not measure_contact(tri.geometry, upper, lower).penetrates
    clearance = 2 * tri.delta_c
    for k in (0, 1):  # each side is flush over (nearly) its whole 0.2 L segment
        assert tri.contact_lengths[k] >= 0.2 - 2 * clearance
    i, j = tri.segments
    seg_up = upper.finger.reinforcements[i]
    p0, p1 = upper.at(seg_up.start), upper.at(seg_up.end)
    assert tri.slopes["L1"] == pytest.approx((p1.y - p0.y) / (p1.x - p0.x), rel=1e-6)


def test_triangle_errors_are_named():
    plain = bend_lines(GripperConfig("clamped-clamped", 0.0, 0.1, Finger(1.0, 1.0)))
    with pytest.raises(ParameterError) as info:
        fit_triangle(*plain)
    assert info.value.parameter == "upper.finger.reinforcements"
    # A flat lower segment whose line meets none of the upper segments' lines inside the zone.
    cfg = GripperConfig(
        "clamped-clamped",
        0.1,
        0.15,
        Finger(1.0, 1.0, ELEMENT_D),
        phi0=np.radians(23),
        arrangement="custom",
        lower=LowerFinger(Finger(1.0, 1.0, (Reinforcement(0.3, 0.7, 1e6),)), "clamped-clamped", 0.0, 0.0),
    )
    with pytest.raises(ParameterError) as info:
        fit_triangle(*bend_lines(cfg))
    assert "no triangle" in str(info.value)


def test_triangle_on_curved_factor_50_segments_of_a_real_strip():
    """The default study's fig. 5.8 pair (100 x 10 x 0.3 mm steel, element D x50): the segments bend
    a little, so the sides lie on their supporting lines and the far vertices stay in the zone."""
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study().cases if c.shape == "triangle")
    upper, lower = bend_lines(case.config)
    tri = fit_triangle(upper, lower)
    L = case.config.finger.length
    assert tri.segments == (2, 2)  # the last segment of each finger, meeting near the drive
    assert tri.min_clearance >= -tri.delta_p
    assert not measure_contact(tri.geometry, *finger_surfaces(upper, lower), length_scale=L).penetrates
    for k in (0, 1):  # each side lies along (nearly) its whole 0.2 L segment
        assert tri.contact_lengths[k] >= 0.2 * L - 4 * tri.delta_c
