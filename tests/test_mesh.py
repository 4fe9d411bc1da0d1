"""Graded finger meshes (issue 15): where the vertices go, and that the MuJoCo model built on them
keeps the clamps centred, the mass of the strip and the rod stiffness E I / (l0 + l1)."""

import numpy as np
import pytest
from simcases import L, config

from leafgrip.analytic import ParameterError, bend_lines
from leafgrip.sim import SimSettings
from leafgrip.sim.mesh import (
    CONTACT_WEIGHT,
    MeshGrading,
    grading,
    load_condition_grading,
    uniform_vertices,
)
from leafgrip.sim.model import RECORD, build_model, finger_vertices
from leafgrip.sim.named import flex_id


def test_a_constant_density_is_the_uniform_mesh():
    flat = MeshGrading(np.linspace(0.0, L, 11), np.full(11, 3.0))
    np.testing.assert_allclose(flat.vertices(40), uniform_vertices(40, L), rtol=0, atol=1e-15 * L)


@pytest.mark.parametrize("n", [4, 17, 60])
def test_vertices_tile_the_finger_with_end_edges_centred_on_the_supports(n):
    g = grading(np.linspace(0.0, L, 50), np.sin(np.linspace(0.0, 7.0, 50)) * 40.0 / L, L, [(0.3 * L, 0.5 * L)])
    v = g.vertices(n)
    assert len(v) == n + 2 and np.all(np.diff(v) > 0)
    assert v[0] == -v[1] and v[-1] == pytest.approx(2.0 * L - v[-2], rel=1e-15)
    cells = np.concatenate([[0.0], 0.5 * (v[1:-2] + v[2:-1]), [L]])
    # each cell holds the same share of the density: the vertices are its quantiles (i - 1/2) / n
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (g.density[1:] + g.density[:-1]) * np.diff(g.s))])
    share = np.interp(v[1:-1], g.s, cum) / cum[-1]
    np.testing.assert_allclose(share, (np.arange(n) + 0.5) / n, atol=1e-12)
    assert cells[0] == 0.0 and cells[-1] == L


def _edges(g, n=400):
    v = g.vertices(n)
    return np.diff(v), 0.5 * (v[1:] + v[:-1])


def test_a_short_contact_arc_gets_cells_contact_weight_times_smaller():
    edge, mid = _edges(grading(np.array([0.0, L]), np.zeros(2), L, [(0.45 * L, 0.55 * L)]))
    centre = edge[np.argmin(np.abs(mid - 0.5 * L))]  # the smoothing (SMOOTHING_L) flattens the arc's ends only
    off = edge[(mid > 0.05 * L) & (mid < 0.3 * L)]
    assert np.ptp(off) < 1e-3 * off.mean()
    assert off.mean() / centre == pytest.approx(CONTACT_WEIGHT, rel=0.01)


def test_bad_gradings_are_named():
    with pytest.raises(ParameterError, match="density"):
        MeshGrading(np.linspace(0.0, L, 3), np.array([1.0, 0.0, 1.0]))
    with pytest.raises(ParameterError, match="MeshGrading.s"):
        MeshGrading(np.array([0.0, 0.5, 0.4]), np.ones(3))
    with pytest.raises(ParameterError, match="mesh"):
        SimSettings(mesh="adaptive")
    cfg = config("clamped-pinned", 0.0, 0.15)
    with pytest.raises(ParameterError, match="grading"):
        finger_vertices(cfg, SimSettings(), tuple(load_condition_grading(b) for b in bend_lines(cfg)))
    short = MeshGrading(np.linspace(0.0, 0.5 * L, 3), np.ones(3))
    with pytest.raises(ParameterError, match=r"grading \(upper\)"):
        finger_vertices(cfg, SimSettings(mesh="graded"), (short, short))


@pytest.mark.parametrize("element", ["A", "B"])
def test_a_graded_model_keeps_mass_clamps_and_stiffness(element):
    cfg = config("clamped-clamped", 0.1, 0.15, 23.0, element=element)
    gm = build_model(cfg, None, SimSettings(elements=30, mesh="graded"))
    m = gm.model
    f = cfg.finger
    for rod in gm.fingers:
        edge = np.diff(rod.s)
        assert np.ptp(edge) > 0.2 * edge.mean()  # graded indeed
        assert 0.5 * (rod.s[0] + rod.s[1]) == 0.0 and 0.5 * (rod.s[-2] + rod.s[-1]) == pytest.approx(L, rel=1e-15)
        free = [m.body(rod.vertex_bodies[i]).id for i in rod.free_vertices]
        strip = f.density * f.width * f.thickness * SimSettings().mass_scale
        cells = 0.5 * (rod.s[3:-1] - rod.s[1:-3])
        np.testing.assert_allclose(m.body_mass[free], strip * cells, rtol=1e-12)
        fid = flex_id(m, rod.name)
        adr = int(m.flex_bendingadr[fid])
        count = int(round(m.flex_bending[adr]))
        records = m.flex_bending[adr + 1 : adr + 1 + RECORD * count].reshape(count, RECORD)
        weak = f.youngs_modulus * f.width * f.thickness**3 / 12.0
        for r in records:
            v = int(round(r[1]))
            lo, hi = 0.5 * (rod.s[v - 1] + rod.s[v]), 0.5 * (rod.s[v] + rod.s[v + 1])
            factor = f.cell_stiffness(lo, hi) / f.EI
            assert r[4] == pytest.approx(factor * weak / (rod.s[v + 1] - rod.s[v - 1]), rel=1e-9)
