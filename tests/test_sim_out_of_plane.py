"""MuJoCo's rod out of the plane against the analytic curved strip (issue 13): a quarter circle of
radius 30 mm of the default steel strip, curved at rest, clamped, under a tip z force; and a strip
straight at rest, held bent into a half circle between two clamps (as the fingers are), under a
mid-span z force."""

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pytest
import tolerances as tol

from leafgrip.analytic import ParameterError
from leafgrip.analytic.catalogue import DEFAULT_STRIP, default_gripper
from leafgrip.sim.report import out_of_plane_profile
from leafgrip.sim.results import PullOutcome, PullTest
from leafgrip.sim.strip_check import bent_finger_check, curved_strip_check, held_strip_check


@pytest.mark.slow  # three static solves of 40, 80 and 160 elements: about 90 s here
def test_the_curved_strip_converges_to_the_analytic_compliance():
    """Too stiff at coarse spacing (the finger's 2.5 mm at 40 elements gives about half the
    compliance), converging towards second order as the spacing halves."""
    checks = [curved_strip_check(n) for n in (40, 80, 160)]
    errors = [1.0 - c.ratio for c in checks]
    assert all(e > 0 for e in errors)  # from the stiff side
    assert errors[0] / errors[1] >= tol.SIM_OUT_OF_PLANE_HALVING
    assert errors[1] / errors[2] >= tol.SIM_OUT_OF_PLANE_HALVING
    assert errors[2] <= tol.SIM_OUT_OF_PLANE_FINE


@pytest.mark.slow  # two static solves of 40 and 80 elements: about 40 s here
def test_a_strip_held_bent_converges_to_the_prestressed_strip():
    """The fingers are straight at rest and held bent: the analytic strip carries the prestress
    M = EI kappa (CurvedStrip's moment), which makes it 9% stiffer here than the same arc curved
    at rest. MuJoCo's rod, bent by its far clamp, converges at second order to the prestressed
    answer, not to the other, in z and in twist along the strip. A 2 mm strip: its torsion-bending
    boundary layers (about R (GJ / EI_n)^(1/2) = 5 mm long; 1.2 mm for the 10 mm finger) are
    resolved at 80 elements."""
    strip = dataclasses.replace(DEFAULT_STRIP, width=0.002)
    coarse, fine = (held_strip_check(n, angle=math.pi, force=0.002, strip=strip) for n in (40, 80))
    assert coarse.ratio < fine.ratio < 1.0  # from the stiff side
    assert (1.0 - coarse.ratio) / (1.0 - fine.ratio) >= tol.SIM_OUT_OF_PLANE_HALVING
    extrapolated = fine.simulated + (fine.simulated - coarse.simulated) / 3.0
    assert abs(extrapolated / fine.held - 1.0) <= tol.SIM_HELD_EXTRAPOLATED
    assert abs(extrapolated / fine.at_rest - 1.0) > 10 * tol.SIM_HELD_EXTRAPOLATED  # the prestress is seen
    assert fine.profile_error <= tol.SIM_HELD_PROFILE
    assert coarse.twist_error / fine.twist_error >= tol.SIM_OUT_OF_PLANE_HALVING  # the twist converges too
    assert fine.twist_error <= tol.SIM_HELD_TWIST_PROFILE
    assert fine.shape_error <= tol.SIM_HELD_SHAPE * 0.030


@pytest.mark.slow  # two static solves of 40 and 80 elements: about 15 s here
def test_a_finger_at_its_load_condition_converges_to_the_prestressed_strip():
    """The default gripper's upper finger (2 mm wide, so that 80 elements resolve it), bent into its
    bend line between its clamps, under a mid-span z force: MuJoCo converges at second order to the
    analytic strip carrying the bend line's moment and force (the prestress holding_force_z uses),
    in z and in twist along the finger."""
    cfg = default_gripper()
    f = cfg.finger
    narrow = dataclasses.replace(f, width=0.002, EI=f.youngs_modulus * 0.002 * f.thickness**3 / 12.0)
    coarse, fine = (bent_finger_check(n, force=0.002, config=dataclasses.replace(cfg, finger=narrow)) for n in (40, 80))
    assert coarse.ratio < fine.ratio < 1.0
    assert (1.0 - coarse.ratio) / (1.0 - fine.ratio) >= tol.SIM_OUT_OF_PLANE_HALVING
    extrapolated = fine.simulated + (fine.simulated - coarse.simulated) / 3.0
    assert abs(extrapolated / fine.held - 1.0) <= tol.SIM_HELD_EXTRAPOLATED
    assert fine.profile_error <= tol.SIM_HELD_PROFILE
    assert coarse.twist_error / fine.twist_error >= tol.SIM_OUT_OF_PLANE_HALVING
    assert fine.twist_error <= tol.SIM_HELD_TWIST_PROFILE
    assert fine.shape_error <= tol.SIM_HELD_SHAPE * f.length


def test_bad_input_is_named():
    for check in (curved_strip_check, held_strip_check):
        for kw, name in ((dict(elements=1), "elements"), (dict(elements=10, radius=-1.0), "radius")):
            with pytest.raises(ParameterError) as err:
                check(**kw)
            assert err.value.parameter == name
    for kw, name in ((dict(elements=1), "elements"), (dict(elements=10, at=1.0), "at")):
        with pytest.raises(ParameterError) as err:
            bent_finger_check(**kw)
        assert err.value.parameter == name


def test_the_profile_compares_the_free_vertices_at_equal_arc_length():
    """out_of_plane_profile: the simulated z of the vertices on the finger against the analytic w
    interpolated at their arc lengths, the error over the analytic peak; the edges' twist alike."""
    L, n = 0.1, 10
    s = (np.arange(n + 2) - 0.5) * (L / n)
    strip_s = np.linspace(0.0, L, 201)
    w = 1e-4 * np.sin(np.pi * strip_s / L) ** 2
    exact = 1e-4 * np.sin(np.pi * s / L) ** 2
    off = exact.copy()
    off[5] += 2e-6  # one vertex 2% of the peak off
    pull = PullTest(
        "+z",
        np.zeros(1),
        np.zeros(1),
        np.zeros(1),
        1.0,
        PullOutcome.SLID,
        "",
        1.0,
        finger_z=np.stack([exact, off]),
        finger_s=np.stack([s, s]),
    )
    holding = SimpleNamespace(fingers=[SimpleNamespace(s=strip_s, w=w, phi=1e-2 * np.sin(np.pi * strip_s / L))] * 2)
    upper, lower = out_of_plane_profile(pull, holding)
    assert np.array_equal(upper["s"], s[1:-1]) and upper["peak"] == pytest.approx(1e-4)
    assert upper["error"] <= 1e-3  # linear interpolation of w between its 201 samples
    assert lower["error"] == pytest.approx(0.02, abs=1e-3)
    assert upper["twist_error"] is None and upper["twist_s"] is None  # a pull without twists (cable fingers)
    edges = 0.5 * (s[1:-2] + s[2:-1])  # the free edges' midpoints
    twist = 1e-2 * np.sin(np.pi * edges / L)
    off_twist = twist.copy()
    off_twist[3] -= 3e-4  # one edge 3% of the peak off
    twisted = dataclasses.replace(
        pull, finger_twist=np.stack([twist, off_twist]), finger_twist_s=np.stack([edges, edges])
    )
    upper, lower = out_of_plane_profile(twisted, holding)
    assert np.array_equal(upper["twist_s"], edges) and upper["twist_peak"] == pytest.approx(1e-2)
    assert upper["twist_error"] <= 1e-3 and lower["twist_error"] == pytest.approx(0.03, abs=1e-3)
    with pytest.raises(ParameterError, match="pull"):
        out_of_plane_profile(None, holding)
