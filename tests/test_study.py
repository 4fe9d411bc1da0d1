"""Study files: the embedded default loads; every error names its key and the problem before anything runs."""

import copy
import tomllib

import pytest

from leafgrip.analytic import ParameterError
from leafgrip.analytic.grip import solve_grip
from leafgrip.analytic.gripper import bend_lines
from leafgrip.validation.run import ideal_shape
from leafgrip.validation.study import DEFAULT_STUDY, load_study, parse_study


def _default():
    with open(DEFAULT_STUDY, "rb") as fh:
        return tomllib.load(fh)


def test_embedded_default_loads():
    study = load_study()
    assert len(study.cases) >= 4
    models = {c.config.model for c in study.cases}
    assert models == {"clamped-pinned", "clamped-clamped"}
    assert {round(c.config.y0, 12) for c in study.cases} == {0.0, 0.01}
    assert {c.strip.name for c in study.cases} == {"steel", "polyester"}
    assert any(len(c.preloads) >= 2 for c in study.cases)
    shapes = {c.shape: c for c in study.cases}
    assert set(shapes) == {"circle", "ellipse", "rectangle", "triangle"}
    assert len(shapes["rectangle"].config.finger.reinforcements) == 3  # element D
    tri = shapes["triangle"]
    assert tri.config.arrangement == "custom" and tri.config.lower.finger != tri.config.finger  # fig. 5.8
    # the closing direction (docs/model.md): the return stroke for objects held in the left and middle of
    # the lens, a further stroke for the triangle wedged at the drive end and the small circles there
    small = [c for c in study.cases if c.circle_at is not None]
    assert len(small) >= 2 and all(c.shape == "circle" and c.pose == "held" for c in small)
    drive_end = [tri, *small]
    assert all(p < 0 for c in study.cases if c not in drive_end for p in c.preloads)
    assert all(p > 0 for c in drive_end for p in c.preloads)
    assert all(c.clip is None and study.clips_of(c) for c in study.cases)  # the study's clips = true
    # the small circles' x pull is slowed for them alone
    assert all(study.simulation_of(c).pull_x_speed_L < study.simulation.pull_x_speed_L for c in small)
    assert all(
        c.simulation is None and study.simulation_of(c) is study.simulation for c in study.cases if c not in small
    )


@pytest.mark.parametrize(
    "edit, key",
    [
        (lambda d: d["cases"][0].update(colour="red"), "cases[0].colour"),
        (lambda d: d["cases"][1].pop("stroke_L"), "cases[1].stroke_L"),
        (lambda d: d["cases"][0].update(stroke_L=-0.1), "cases[0].stroke_L"),
        (lambda d: d["cases"][0].update(y0_L=0.6), "cases[0].y0_L"),
        (lambda d: d["cases"][0].update(strip="titanium"), "cases[0].strip"),
        (lambda d: d["cases"][0].update(shape="square"), "cases[0].shape"),
        (lambda d: d["cases"][0].update(pose="glued"), "cases[0].pose"),
        (lambda d: d["cases"][0].update(rectangle_grip="symmetric"), "cases[0].rectangle_grip"),
        (lambda d: d["cases"][0].update(clip="yes"), "cases[0].clip"),
        (lambda d: d["cases"][0].update(arrangement="custom"), "cases[0].lower"),
        (lambda d: d["cases"][-1]["lower"].update(colour="red"), "cases[-1].lower.colour"),
        (lambda d: d["cases"][-1]["lower"].pop("y0_L"), "cases[-1].lower.y0_L"),
        (lambda d: d["cases"][-1]["lower"].update(branch=2), "cases[-1].lower.branch"),
        (lambda d: d["cases"][1].update(phi0_deg=10.0), "cases[1].phi0_deg"),
        (lambda d: d["cases"][0].update(preloads_L=[0.5]), "cases[0].preloads_L[0]"),
        (lambda d: d["strips"]["steel"].update(youngs_modulus=-1.0), "strips.steel.youngs_modulus"),
        (lambda d: d["strips"]["steel"].pop("density"), "strips.steel.density"),
        (lambda d: d["study"].update(elements=1), "study.elements"),
        (lambda d: d["targets"].update(shape_L=0.0), "targets.shape_L"),
        (lambda d: d.update(extra={}), "extra"),
        (lambda d: d["cases"][1].update(name=d["cases"][0]["name"]), "cases[1].name"),
        (lambda d: d["cases"][0].update(element="E"), "cases[0].element"),
        (lambda d: d["cases"][2].update(circle_at_L=0.5), "cases[2].circle_at_L"),  # an ellipse
        (lambda d: d["cases"][0].update(circle_at_L=0.95), "cases[0].circle_at_L"),  # beyond the drive at 0.85 L
        (lambda d: d["cases"][0].update(circle_at_L="mid"), "cases[0].circle_at_L"),
        (lambda d: d["cases"][0].update(simulation={"pull_x_speed_L": -1.0}), "cases[0].simulation.pull_x_speed_L"),
        (lambda d: d["cases"][0].update(simulation={"colour": 1}), "cases[0].simulation.colour"),
        (lambda d: d["cases"][0].update(simulation={"elements": 80}), "cases[0].simulation.elements"),
    ],
    ids=lambda x: x if isinstance(x, str) else "",
)
def test_errors_name_the_key(edit, key):
    data = copy.deepcopy(_default())
    edit(data)
    with pytest.raises(ParameterError) as err:
        parse_study(data)
    assert err.value.parameter == key.replace("[-1]", f"[{len(data['cases']) - 1}]")


def test_a_circle_on_the_axis_and_a_case_s_own_simulation_settings():
    data = copy.deepcopy(_default())
    data["cases"][0].update(circle_at_L=0.7, simulation={"pull_x_speed_L": 1e-3, "drag": 5.0})
    data["simulation"] = {"settle_time_limit": 20.0}
    study = parse_study(data)
    case = study.cases[0]
    assert case.circle_at == pytest.approx(0.7 * case.strip.length)
    own = study.simulation_of(case)  # the case's table over the study's
    assert (own.pull_x_speed_L, own.drag, own.settle_time_limit) == (1e-3, 5.0, 20.0)
    assert study.simulation_of(study.cases[1]).pull_x_speed_L == study.simulation.pull_x_speed_L


def test_infeasible_geometry_is_named():
    data = copy.deepcopy(_default())
    data["cases"][0].update(y0_L=0.4, stroke_L=0.05)  # supports further apart than the finger is long
    with pytest.raises(ParameterError) as err:
        parse_study(data)
    assert err.value.parameter.startswith("cases[0].") and "infeasible" in str(err.value)


@pytest.mark.parametrize(
    "old, new, where",
    [
        ("y0", "y0_L", None),
        ("stroke", "stroke_L", None),
        ("preloads", "preloads_L", None),
        ("phi0", "phi0_deg", None),
        ("y0", "y0_L", "lower"),
    ],
)
def test_the_keys_renamed_in_0_3_are_refused_with_the_new_name(old, new, where):
    """A study of leafgrip 0.2 (the same numbers, the unit now in the key) is told what to write."""
    data = copy.deepcopy(_default())
    table = data["cases"][-1]["lower"] if where else data["cases"][0]
    table[old] = table.pop(new)
    with pytest.raises(ParameterError) as err:
        parse_study(data)
    assert err.value.parameter.endswith(f".{old}") and f"given as {new}" in str(err.value)
    assert f"{new} = {table[old]!r}" in str(err.value) and "renamed" in str(err.value)


def test_infeasible_geometry_is_said_in_fractions_of_L():
    data = copy.deepcopy(_default())
    data["cases"][0].update(y0_L=0.4, stroke_L=0.05)
    with pytest.raises(ParameterError) as err:
        parse_study(data)
    assert err.value.parameter == "cases[0].stroke_L" and err.value.value == 0.05
    assert "(lengths in L)" in str(err.value)


def test_missing_and_broken_files(tmp_path):
    with pytest.raises(ParameterError, match="config"):
        load_study(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[study\nelements = 4")
    with pytest.raises(ParameterError, match="valid TOML"):
        load_study(bad)


def test_shipped_studies_by_name():
    study = load_study("model2-y0-circle")
    assert [c.name for c in study.cases] == ["model2-y0-circle"]
    with pytest.raises(ParameterError, match="shipped study .*model2-y0-circle"):
        load_study("no-such-study")


def test_the_converged_z_study_pulls_the_default_circle_fine_and_slowly():
    """model1-converged-z is the default study's Model 1 circle (the same gripper and object), with
    both pulls at 320 elements (0.31 mm spacing, where the curved-strip check is converged) and the z
    force ramped at 0.625 N/s with the time to reach mu N."""
    study, default = load_study("model1-converged-z"), load_study()
    (case,) = study.cases
    same = next(c for c in default.cases if c.name == case.name)
    assert case.config == same.config and case.shape == same.shape and case.preloads == same.preloads
    finest = study.simulation_runs(case)[-1]
    assert finest.elements == 320 and finest.pulls
    settings = study.simulation_of(case)
    assert settings.pull_z_rate == 0.625
    _, shape = ideal_shape(case, *bend_lines(case.config))
    grip = solve_grip(case.config, shape, case.preloads[0], case.friction, method="exact")
    planar = case.friction * grip.normal_force_total  # F_z's rise on it is +8.17% (docs/validation.md)
    assert settings.pull_z_time_limit * settings.pull_z_rate > 1.25 * planar  # the ramp reaches past it


def test_an_unknown_key_says_the_nearest_known_one():
    data = copy.deepcopy(_default())
    data["cases"][0]["preload_L"] = data["cases"][0].pop("preloads_L")
    with pytest.raises(ParameterError) as err:
        parse_study(data)
    assert err.value.parameter == "cases[0].preload_L" and "did you mean 'preloads_L'?" in str(err.value)
    data = copy.deepcopy(_default())
    data["study"]["zzz"] = 1  # nothing near it: no guess
    with pytest.raises(ParameterError) as err:
        parse_study(data)
    assert "did you mean" not in str(err.value)


def test_the_quick_look_and_a_study_without_clips():
    from leafgrip.validation.study import QUICK_ELEMENTS, load_study

    study = load_study()
    assert any(study.clips_of(c) for c in study.cases) and any(len(c.preloads) > 1 for c in study.cases)
    bare = study.without_clips()
    assert not any(bare.clips_of(c) for c in bare.cases)
    assert [c.preloads for c in bare.cases] == [c.preloads for c in study.cases] and not bare.quick_look
    quick = study.quick()
    assert quick.quick_look and not any(quick.clips_of(c) for c in quick.cases)
    assert (quick.elements, quick.convergence_elements, quick.analytic_elements) == (
        QUICK_ELEMENTS,
        (),
        (QUICK_ELEMENTS,),
    )
    assert study.pulls and not quick.pulls and not bare.quick_look and bare.pulls
    assert [c.preloads for c in quick.cases] == [c.preloads[:1] for c in study.cases]
    assert quick.estimated_seconds() < study.estimated_seconds() / 3


def test_run_estimates_count_the_elements_simulated_and_solved():
    from leafgrip.validation.study import ANALYTIC_SECONDS, load_study, run_seconds

    study = load_study()
    assert study.estimated_seconds() == pytest.approx(sum(study.run_estimate(c) * len(c.preloads) for c in study.cases))
    finer = [run_seconds(40, (80, 160, n), (40, 80, 160)) for n in (160, 320)]
    assert ANALYTIC_SECONDS[0] < run_seconds(40, (), (40,)) < finer[0] < finer[1]  # more elements, longer
    # the fits against the measured (docs/performance.md): the whole default study one run after
    # another in 1108 s (scripts/benchmark_jobs.py --full), its quick look in 71 s
    assert study.estimated_seconds() == pytest.approx(1108.0, rel=0.15)
    assert study.quick().estimated_seconds() == pytest.approx(71.0, rel=0.15)


def test_a_study_may_grade_its_meshes():
    data = copy.deepcopy(_default())
    data["simulation"] = {"mesh": "graded"}
    assert parse_study(data).simulation_of(parse_study(data).cases[0]).mesh == "graded"
    data["simulation"] = {"mesh": "adaptive"}
    with pytest.raises(ParameterError) as err:
        parse_study(data)
    assert "mesh" in str(err.value) and "graded" in str(err.value)


def test_a_case_may_grip_a_given_object_as_placed():
    """[cases.object]: a circle or an ellipse by centre, semi-axes and angle, a polygon by its
    vertices (m); the case grips it instead of its ideal object; bad tables named."""
    from leafgrip.analytic.contact import Ellipse, Polygon

    data = _default()
    data["cases"][0]["object"] = {"center_m": [0.035, 0.0], "semi_axes_m": [0.02, 0.02]}
    data["cases"][2]["object"] = {"center_m": [0.035, 0.0], "semi_axes_m": [0.02, 0.015], "angle_deg": 10.0}
    rect = next(i for i, c in enumerate(data["cases"]) if c["shape"] == "rectangle")
    data["cases"][rect]["object"] = {"vertices_m": [[0.03, -0.01], [0.05, -0.01], [0.05, 0.01], [0.03, 0.01]]}
    study = parse_study(data)
    assert study.cases[0].given == Ellipse((0.035, 0.0), (0.02, 0.02), 0.0)
    assert study.cases[2].given.angle == pytest.approx(0.17453292519943295)
    assert isinstance(study.cases[rect].given, Polygon) and study.cases[1].given is None
    for i, obj, key in [
        (0, {"center_m": [0.035, 0.0], "semi_axes_m": [0.02, 0.01]}, "cases[0].object.semi_axes_m"),
        (0, {"center_m": [0.035], "semi_axes_m": [0.02, 0.02]}, "cases[0].object.center_m"),
        (0, {"semi_axes_m": [0.02, 0.02]}, "cases[0].object.center_m"),
        (0, {"center_m": [0.035, 0.0], "semi_axes_m": [0.02, 0.02], "colour": 1}, "cases[0].object.colour"),
        (rect, {"vertices_m": [[0.0, 0.0], [0.01, 0.0], [0.0, 0.01]]}, f"cases[{rect}].object.vertices_m"),
        (rect, "square", f"cases[{rect}].object"),
    ]:
        bad = _default()
        bad["cases"][i]["object"] = obj
        with pytest.raises(ParameterError) as err:
            parse_study(bad)
        assert err.value.parameter == key
