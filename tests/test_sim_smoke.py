"""Menagerie-style smoke tests: every MJCF under models/ and every generated model of the test
configurations compiles and steps without MuJoCo warnings."""

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from simcases import FINGERS, L, cable_only, config, custom_config, flex_only

from leafgrip.analytic import Ellipse, Polygon
from leafgrip.sim import GraspObject, SimSettings
from leafgrip.sim.model import build_model, models_dir
from leafgrip.sim.runtime import GripperSim

STEPS = 50
MJCF = sorted(Path(models_dir()).glob("*.xml"))


def _no_warnings(data):
    return {i: data.warning[i].number for i in range(len(data.warning)) if data.warning[i].number}


def test_models_directory_has_the_scene():
    assert {p.name for p in MJCF} >= {"scene.xml", "leafgrip.xml"}


@pytest.mark.parametrize("path", MJCF, ids=lambda p: p.name)
def test_mjcf_compiles_and_steps(path):
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, STEPS)
    assert _no_warnings(data) == {}
    assert np.all(np.isfinite(data.qpos))


def _objects():
    c = (0.4 * L, 0.0)
    return {
        "none": None,
        "circle": GraspObject(Ellipse(c, (0.02 * L, 0.02 * L))),
        "ellipse": GraspObject(Ellipse(c, (0.03 * L, 0.02 * L), 0.3)),
        "rectangle": GraspObject(Polygon(np.array([[0.37, -0.02], [0.43, -0.02], [0.43, 0.02], [0.37, 0.02]]) * L)),
        "triangle": GraspObject(Polygon(np.array([[0.36, -0.02], [0.44, -0.02], [0.40, 0.03]]) * L)),
    }


CONFIGS = {
    "model1-symmetric": config("clamped-pinned", 0.1, 0.15),
    "model2-symmetric": config("clamped-clamped", 0.1, 0.15, 23.0, "B"),
    "model2-transposed": config("clamped-clamped", 0.1, 0.15, 10.0, arrangement="transposed"),
    "custom": custom_config(),
    "y0=0": config("clamped-pinned", 0.0, 0.1),
}


@pytest.mark.parametrize("fingers", FINGERS)
@pytest.mark.parametrize("shape", list(_objects()))
@pytest.mark.parametrize("name", list(CONFIGS))
def test_generated_model_compiles_and_steps(name, shape, fingers):
    cfg = CONFIGS[name]
    obj = _objects()[shape]
    gm = build_model(cfg, obj, SimSettings(elements=20, fingers=fingers))
    sim = GripperSim(gm)
    sim.start_from(cfg, 0.5 * cfg.stroke)
    if obj is not None:
        sim.set_object_contact(True)
    sim.step(STEPS)
    assert _no_warnings(sim.d) == {}
    assert np.all(np.isfinite(sim.d.qpos))
    names = {gm.model.body(i).name for i in range(gm.model.nbody)}
    assert {"frame", "drive", "upper_base", "lower_base"} <= names
    assert ("object" in names) == (obj is not None)


@flex_only
def test_clamped_edges_are_centred_on_the_supports():
    cfg = config("clamped-clamped", 0.1, 0.15, 23.0)
    gm = build_model(cfg, None, SimSettings(elements=20))
    for rod in gm.fingers:
        h = L / 20
        np.testing.assert_allclose(rod.s[:2], [-h / 2, h / 2])
        np.testing.assert_allclose(rod.s[-2:], [L - h / 2, L + h / 2])
        assert rod.vertex_bodies[0] == rod.vertex_bodies[1] == rod.base_support
        assert rod.vertex_bodies[-1] == rod.vertex_bodies[-2] == "drive"


@flex_only
def test_reinforced_cells_are_stiffer_by_the_harmonic_factor():
    from leafgrip.sim.model import RECORD
    from leafgrip.sim.named import flex_id

    plain = build_model(config("clamped-clamped", 0.1, 0.15), None, SimSettings(elements=20)).model
    stiff = build_model(config("clamped-clamped", 0.1, 0.15, element="B"), None, SimSettings(elements=20)).model
    fid = flex_id(plain, "upper")
    adr = int(plain.flex_bendingadr[fid])
    n = int(plain.flex_bending[adr])
    k_plain = plain.flex_bending[adr + 1 : adr + 1 + RECORD * n].reshape(n, RECORD)[:, 4]
    k_stiff = stiff.flex_bending[adr + 1 : adr + 1 + RECORD * n].reshape(n, RECORD)[:, 4]
    ratio = k_stiff / k_plain
    # 20 cells of L/20; cells 7..12 (s in [0.3, 0.6] L) lie inside the factor-10 segment.
    expected = np.where((np.arange(1, n + 1) > 6) & (np.arange(1, n + 1) <= 12), 10.0, 1.0)
    np.testing.assert_allclose(ratio, expected, rtol=1e-12)
    assert math.isclose(k_plain[0], 200e9 * 0.01 * 0.3e-3**3 / 12 / (2 * L / 20), rel_tol=1e-9)


@pytest.mark.parametrize("fingers", FINGERS)
def test_restore_puts_back_every_model_field_the_protocol_changes(fingers):
    """snapshot/restore cover the state and the model fields the protocol changes (equality targets,
    contact affinity, friction, armature and the constants derived from it): stepping on from a
    restored snapshot repeats the first continuation exactly."""
    from leafgrip.sim.runtime import PROTOCOL_MODEL_FIELDS

    cfg = config("clamped-clamped", 0.1, math.radians(23.0))
    obj = GraspObject(Ellipse((0.4 * L, 0.0), (0.05 * L, 0.05 * L)))
    sim = GripperSim(build_model(cfg, obj, SimSettings(elements=12, fingers=fingers)))
    sim.start_from(cfg, 0.5 * cfg.stroke)
    sim.set_object_contact(True)
    sim.step(STEPS)
    snap = sim.snapshot()
    fields = {name: getattr(sim.m, name).copy() for name in PROTOCOL_MODEL_FIELDS}
    invweight = sim.m.body_invweight0.copy()
    sim.step(STEPS)
    after = sim.d.qpos.copy()
    # what the protocol changes between phases
    sim.named.set_target("drive", sim.named.target("drive") - 1e-3)
    sim.set_friction(True)
    sim.set_object_contact(False)
    sim.set_object_armature(0.0)
    assert not np.array_equal(sim.m.body_invweight0, invweight)  # mj_setConst saw the new armature
    sim.hold_object(True)
    sim.step(STEPS)
    sim.restore(snap)
    for name, value in fields.items():
        assert np.array_equal(getattr(sim.m, name), value), name
    assert np.array_equal(sim.m.body_invweight0, invweight) and not sim.held
    sim.step(STEPS)
    assert np.array_equal(sim.d.qpos, after)


@cable_only
def test_cable_end_bodies_are_centred_on_the_supports():
    """The first cable body spans -h/2..h/2 about the base support, the last L - h/2..L + h/2 about
    the drive: the nodes read at s = 0 and L are the support points, the joints at (j - 1/2) h."""
    cfg = config("clamped-clamped", 0.1, 0.15, 23.0)
    sim = GripperSim(build_model(cfg, None, SimSettings(elements=20, fingers="cable")))
    mujoco.mj_forward(sim.m, sim.d)  # the straight reference: base at x = 0, drive at x = L
    for rod in sim.gm.fingers:
        h = L / 20
        np.testing.assert_allclose(rod.s, (np.arange(1, 21) - 0.5) * h)
        nodes = sim.nodes(rod)
        x = nodes[:, 0] if rod.placement.direction > 0 else L - nodes[:, 0]
        np.testing.assert_allclose(x, rod.node_s(), atol=1e-12)


@cable_only
def test_reinforced_cable_bodies_are_stiffer_by_the_harmonic_factor():
    """The plugin's stiffnesses of each body (from its stiffness box: G J, E I_y, E I_z) scale by the
    reinforcement factor over the body's cell; a plain body's E I_z is E w t^3 / 12, E I_y E t w^3 / 12."""
    from leafgrip.sim.cable import POISSON, plugin_stiffness

    def stiffness(element):
        cfg = config("clamped-clamped", 0.1, 0.15, element=element)
        gm = build_model(cfg, None, SimSettings(elements=20, fingers="cable"))
        G = 200e9 / (2 * (1 + POISSON))
        return np.array([plugin_stiffness(gm.model, gm.model.body(b).id, 200e9, G) for b in gm.fingers[0].bodies])

    plain, stiff = stiffness("A"), stiffness("B")
    assert math.isclose(plain[0, 2], 200e9 * 0.01 * 0.3e-3**3 / 12, rel_tol=1e-12)
    assert math.isclose(plain[0, 1], 200e9 * 0.3e-3 * 0.01**3 / 12, rel_tol=1e-12)
    # body j (1..20) owns the cell [(j - 1) h, j h]; cells 7..12 lie inside the factor-10 segment:
    # both bending stiffnesses and the twist scale by it, as the flex rod's records do
    expected = np.where((np.arange(21) > 6) & (np.arange(21) <= 12), 10.0, 1.0)
    np.testing.assert_allclose(stiff / plain, np.repeat(expected[:, None], 3, axis=1), rtol=1e-12)
