"""Property-based tests (hypothesis) over the valid parameter ranges."""

import numpy as np
import pytest
import tolerances as tol
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from leafgrip.analytic import ConvergenceError, Finger, GripperConfig, ParameterError, Reinforcement, bend_lines
from leafgrip.analytic.rod import BOW_TOL


@st.composite
def fingers(draw, max_segments=3, factors=(1e-1, 1e6), margin=0.0, min_length=1e-3, max_length=1.0):
    """Fingers with disjoint reinforced segments in [margin, 1 - margin], each min_length to max_length long."""
    k = draw(st.integers(0, max_segments))
    cuts = sorted(draw(st.lists(st.floats(margin, 1 - margin), min_size=2 * k, max_size=2 * k)))
    out = []
    for a, b in zip(cuts[::2], cuts[1::2]):
        if min_length <= b - a <= max_length:
            out.append(Reinforcement(a, b, draw(st.floats(*factors))))
    try:
        return Finger(1.0, 1.0, tuple(out))
    except ParameterError as err:  # pieces shorter than MIN_PIECE: a named input error, tested elsewhere
        assert err.parameter == "reinforcements"
        assume(False)


@st.composite
def grippers(draw, y0_max, phi0_range, stroke_range, slack, segments):
    model = draw(st.sampled_from(["clamped-pinned", "clamped-clamped"]))
    y0 = draw(st.floats(0.0, y0_max))
    d_min = 1.0 - np.sqrt(1.0 - y0**2)
    stroke = draw(st.floats(max(stroke_range[0], d_min + slack), stroke_range[1]))
    phi0 = None if model == "clamped-pinned" else draw(st.floats(*phi0_range))
    arrangement = draw(st.sampled_from(["symmetric", "transposed"]))
    return GripperConfig(model, y0, stroke, draw(segments), phi0=phi0, arrangement=arrangement)


def check_solution(cfg, upper, lower):
    for bend in (upper, lower):
        for a in (bend.s, bend.x, bend.y, bend.theta, bend.M, bend.Qx, bend.Qy):
            assert np.all(np.isfinite(a))
        assert len(bend.s) >= 200 and np.all(np.diff(bend.s) > 0)
        end, start = bend.at(bend.length), bend.at(0.0)
        assert np.hypot(end.x - bend.drive.x, end.y - bend.drive.y) < tol.SUPPORT
        assert np.hypot(start.x - bend.base.x, start.y - bend.base.y) < tol.SUPPORT
        Q = bend.drive_force
        P = max(np.linalg.norm(Q), 1.0)
        lever = (bend.x - bend.x[0]) * Q[1] - (bend.y - bend.y[0]) * Q[0]
        assert np.max(np.abs(bend.M - bend.M[0] + lever)) < 1e3 * tol.EQUILIBRIUM * P
    # Branch +1: the upper finger bows to the left of its chord (away from the axis); an S-shape near
    # full extension bows to neither side. The exact area agrees with the sampled one.
    chord = upper.drive.point - upper.base.point
    s = np.linspace(0.0, upper.length, 20001)
    p = upper.at(s)
    offset = ((p.y - upper.base.y) * chord[0] - (p.x - upper.base.x) * chord[1]) / np.linalg.norm(chord)
    assert abs(np.trapezoid(offset, s) - upper.bow_area) < 1e-8
    assert upper.bow_area > -BOW_TOL


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    grippers(
        y0_max=0.2,
        phi0_range=(0.0, np.radians(35)),
        stroke_range=(0.02, 0.4),
        slack=0.02,
        segments=fingers(factors=(1.0, 1e6), margin=0.05, min_length=0.05, max_length=0.25),
    )
)
def test_thesis_range_always_solves(cfg):
    """Thesis-like grippers (y0 <= 0.2 L, phi0 0-35 deg, strokes 0.02-0.4 L, elements A-D with segments
    of 0.05-0.25 L): always an equilibrium, meeting its supports, in moment balance, on the requested
    branch. (A 0.69 L segment of factor 157 on a pinned base at y0 = 0.19, d = 0.4 has no equilibrium
    on branch +1 that the solver finds; that belongs to the next test.)"""
    upper, lower = bend_lines(cfg)
    check_solution(cfg, upper, lower)


# 30 hard grippers per run (150 took 4.4-8 min here, 60 took 129-352 s, the slow tier's longest test,
# and kept .ci/run near or over its 30 minutes); CI keeps no hypothesis database, so every run draws others.
@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@pytest.mark.slow
@given(
    grippers(
        y0_max=0.3, phi0_range=(-0.5, 1.0), stroke_range=(1e-3, 0.6), slack=1e-4, segments=fingers(factors=(0.1, 1e6))
    )
)
def test_every_valid_input_solves_or_says_why(cfg):
    """Anywhere in the valid ranges: a checked solution or a ConvergenceError with a finite residual;
    never a NaN, never a wrong branch returned silently."""
    try:
        upper, lower = bend_lines(cfg)
    except ConvergenceError as err:
        assert np.isfinite(err.residual)
        return
    check_solution(cfg, upper, lower)


@settings(max_examples=100, deadline=None)
@given(st.floats(allow_nan=True, allow_infinity=True), st.floats(allow_nan=True, allow_infinity=True))
def test_any_float_stroke_and_offset_is_accepted_or_named(y0, stroke):
    try:
        GripperConfig("clamped-clamped", y0, stroke, Finger(1.0, 1.0))
    except ParameterError as err:
        assert err.parameter in ("y0", "stroke")
