"""leafgrip.design: the problem's validation, one evaluation against the exact grip it runs, the
search's reproducibility and honesty about bad targets, the report and its study file, the CLI;
known answers (slow): a default-study gripper's ideal object as object 2, searched for from
elsewhere in the space, is held with at least the original's contact; the shipped 60 mm circle's
design checked in MuJoCo."""

import json
import math

import numpy as np
import pytest
import tolerances as tol

from leafgrip.analytic import ParameterError, bend_lines, fit_ellipse, solve_grip
from leafgrip.analytic.catalogue import default_gripper
from leafgrip.analytic.contact import Ellipse
from leafgrip.design import (
    Bounds,
    Design,
    DesignProblem,
    DesignSpace,
    Evaluation,
    Requirements,
    SearchSettings,
    StripSpec,
    TargetObject,
    evaluate,
    problem_from_dict,
)
from leafgrip.design.report import study_toml, write_design_report
from leafgrip.design.run import shipped_design
from leafgrip.design.search import Variables, pareto_front, search


def _steel(length=(0.1, 0.1)):
    return StripSpec(200e9, 7850.0, 1.6e9, Bounds("t", 0.3e-3, 0.3e-3), Bounds("w", 0.01, 0.01), Bounds("l", *length))


@pytest.fixture(scope="module")
def ideal_circle():
    cfg = default_gripper()
    fit = fit_ellipse(*bend_lines(cfg), shape="circle")
    return cfg, fit


def _original(cfg, preload_L=-0.005):
    L = cfg.finger.length
    return Design(2, "symmetric", cfg.y0 / L, math.degrees(cfg.phi0), cfg.stroke / L, preload_L, 0.3e-3, 0.01, L)


def test_one_evaluation_is_the_exact_grip_of_object_2_placed_where_it_touches(ideal_circle):
    """The default gripper's ideal circle as object 2: placed on the axis where it touches the
    unloaded fingers with the most contact (the fit's own centre), and its evaluation is the exact
    grip of it there: the same N_total and contact lengths as solve_grip's."""
    cfg, fit = ideal_circle
    problem = DesignProblem(TargetObject("circle", (2 * fit.semi_axes[0],)), _steel())
    e = evaluate(problem, _original(cfg), keep_grip=True)
    assert e.feasible and e.fitness < 0 and not e.violations
    L = cfg.finger.length
    assert abs(e.placed.center[0] - fit.center[0]) < tol.DESIGN_PLACEMENT_L * L and e.placed.center[1] == 0.0
    g = solve_grip(cfg, e.placed, -0.005 * L)
    assert e.normal_force_total == pytest.approx(g.normal_force_total, rel=1e-12)
    assert e.contact_length == pytest.approx(sum(g.contact_lengths), rel=1e-12)
    assert e.holding_force_z == pytest.approx(0.5 * g.normal_force_total, rel=1e-12)
    assert e.fitness == pytest.approx(-e.contact_length / (2 * fit.semi_axes[0]))
    assert 0.0 < e.peak_stress < 1.6e9 and e.stable and abs(e.turn) < 1e-9


def test_requirements_are_checked_and_the_binding_one_named(ideal_circle):
    cfg, fit = ideal_circle
    target = TargetObject("circle", (2 * fit.semi_axes[0],))
    strict = DesignProblem(target, _steel(), Requirements(holding_force_z=100.0, safety_factor=1.6))
    e = evaluate(strict, _original(cfg))
    assert not e.feasible and e.fitness > 1.0
    assert set(e.violations) == {"holding_force_z", "stress"}
    assert e.violations["holding_force_z"] == pytest.approx(1.0 - 0.5 * e.normal_force_total / 100.0)
    assert e.binding == "holding_force_z"
    huge = DesignProblem(TargetObject("circle", (0.2,)), _steel())
    e = evaluate(huge, _original(cfg))
    assert not e.feasible and e.binding == "fits the lens" and "fits nowhere" in e.message
    overlapping = Design(2, "symmetric", 0.1, 23.0, 0.15, -0.005, 3e-4, 0.01, 0.1, ((0.2, 0.5, 5.0), (0.4, 0.6, 5.0)))
    e = evaluate(DesignProblem(target, _steel()), overlapping)
    assert e.binding == "segments" and e.violations["segments"] == pytest.approx(2.1)


def test_the_variables_map_designs_both_ways():
    problem = DesignProblem(
        TargetObject("ellipse", (0.04, 0.03)),
        _steel(length=(0.08, 0.2)),
        space=DesignSpace(segments=2, preload_L=Bounds("p", -0.004, -0.004)),
    )
    var = Variables.of(problem, 2, "symmetric")
    assert "preload_L" not in [var.names[i] for i in var.free] and "phi0_deg" in var.names
    x = np.array([b.lo + 0.3 * (b.hi - b.lo) for i, b in enumerate(var.bounds) if i in var.free])
    d = var.design(x)
    assert d.preload_L == -0.004 and len(d.segments) == 2 and d.model == 2
    np.testing.assert_allclose(var.vector(d), x)
    assert "phi0_deg" not in Variables.of(problem, 1, "symmetric").names


def test_bad_input_is_named():
    with pytest.raises(ParameterError, match="space.stroke_L.*contradictory"):
        DesignSpace(stroke_L=Bounds("space.stroke_L", 0.3, 0.2))
    with pytest.raises(ParameterError, match="object.dimensions"):
        TargetObject("circle", (-0.01,))
    with pytest.raises(ParameterError, match="object.shape"):
        TargetObject("hexagon", (0.01,))
    with pytest.raises(ParameterError, match="requirements.safety_factor"):
        Requirements(safety_factor=0.5)
    with pytest.raises(ParameterError, match="space.models"):
        DesignSpace(models=(3,))
    base = {"design": {"object": {"shape": "circle", "diameter": 0.05}}}
    with pytest.raises(ParameterError, match="design.space.stroke"):
        problem_from_dict({"design": {**base["design"], "space": {"stroke": [0.1, 0.2]}}})
    with pytest.raises(ParameterError, match="design.strip.length"):
        problem_from_dict({"design": {**base["design"], "strip": {"length": [0.2, 0.1]}}})
    with pytest.raises(ParameterError, match="search.population"):
        SearchSettings(population=2)
    with pytest.raises(ParameterError, match="design.strip.youngs_modulus"):
        problem_from_dict({"design": {**base["design"], "strip": {"youngs_modulus": "200e9"}}})
    with pytest.raises(ParameterError, match="object.vertices"):
        problem_from_dict({"design": {"object": {"shape": "triangle", "vertices": [["a", 0], [1, 0], [0, 1]]}}})
    with pytest.raises(ParameterError, match="^design.search.jobs"):
        problem_from_dict({"design": {**base["design"], "search": {"jobs": 0}}})
    with pytest.raises(ParameterError, match="design file"):
        shipped_design("no-such-design")
    p = problem_from_dict(base)
    assert p.strip.material == "steel" and p.strip.length.fixed and p.target.size == 0.05


def test_the_pareto_front_keeps_exactly_the_undominated():
    d = _original(default_gripper())
    pts = [(3.0, 1.0, 5.0), (2.0, 2.0, 5.0), (1.0, 1.0, 1.0), (1.0, 1.0, 6.0), (2.0, 0.5, 5.0)]
    evals = [Evaluation(d, True, -c, c, (c / 2, c / 2), f / 0.5, f, s) for c, f, s in pts]
    evals.append(Evaluation(d, False, 2.0, 9.0, (4.5, 4.5), 9.0, 9.0, 0.1))  # infeasible: never on it
    front = pareto_front(evals)
    assert [(e.contact_length, e.holding_force_z, e.peak_stress) for e in front] == [pts[0], pts[1], pts[2]]


@pytest.fixture(scope="module")
def small_search(ideal_circle):
    cfg, fit = ideal_circle
    problem = DesignProblem(
        TargetObject("circle", (2 * fit.semi_axes[0],)),
        _steel(),
        Requirements(friction=0.5, holding_force_z=2.0),
        DesignSpace(
            models=(2,),
            y0_L=Bounds("y0", 0.05, 0.15),
            phi0_deg=Bounds("phi0", 15.0, 30.0),
            stroke_L=Bounds("s", 0.12, 0.18),
            preload_L=Bounds("p", -0.005, -0.005),
        ),
        SearchSettings(seed=4, population=4, generations=2, polish_evaluations=8, jobs=1),
    )
    return problem, search(problem)


def test_a_search_is_reproducible_whatever_the_workers(small_search):
    """The same seed gives the same designs one after another and on two workers."""
    problem, one = small_search
    two = search(problem.with_search(jobs=2))
    assert one.best.design == two.best.design and one.evaluations == two.evaluations
    assert one.best.feasible and one.best.grip is not None and one.rate > 0
    assert all(e.feasible for e in one.front) and one.front[0].contact_length == max(
        e.contact_length for e in one.front
    )


def test_the_report_and_its_study_file(small_search, tmp_path):
    """The report holds the plots, design.json and summary.md; its study file is a validation
    study of the design gripping object 2 where it was placed (load_study reads it, its case's
    object is the design's and ideal_shape gives it back)."""
    from leafgrip.validation.phases import ideal_shape
    from leafgrip.validation.study import load_study

    problem, result = small_search
    out = write_design_report(result, tmp_path / "report")
    names = {p.name for p in out.iterdir()}
    assert {"design.png", "front.png", "study.toml", "design.json", "summary.md"} <= names
    data = json.loads((out / "design.json").read_text())
    assert data["schema"] == "leafgrip-design/1" and data["feasible"] and data["best"]["design"]["model"] == 2
    assert data["evaluations"] == result.evaluations and len(data["front"]) == len(result.front)
    study = load_study(out / "study.toml")
    (case,) = study.cases
    d = result.best.design
    assert case.config.stroke == pytest.approx(d.stroke_L * d.length) and case.preloads == pytest.approx((d.preload,))
    assert isinstance(case.given, Ellipse) and case.given.center == pytest.approx(result.best.placed.center)
    assert ideal_shape(case, *bend_lines(case.config))[1] is case.given
    assert "no design" not in (out / "summary.md").read_text()
    assert study_toml(result).count("[[cases]]") == 1


def test_an_object_larger_than_any_lens_is_no_design_with_its_reason():
    problem = DesignProblem(
        TargetObject("circle", (0.25,)),
        _steel(),
        space=DesignSpace(models=(2,), preload_L=Bounds("p", -0.005, -0.005)),
        search=SearchSettings(seed=1, population=4, generations=1, polish_evaluations=0, jobs=1),
    )
    r = search(problem)
    assert not r.feasible and r.binding == "fits the lens" and not r.front


def test_the_cli_runs_a_design_file(tmp_path, capsys):
    from leafgrip.cli import main

    f = tmp_path / "small.toml"
    f.write_text(
        "[design]\nname = 'small'\n[design.object]\nshape = 'circle'\ndiameter = 0.05\n"
        "[design.space]\nmodels = [2]\ny0_L = [0.05, 0.15]\nphi0_deg = 23.0\nstroke_L = [0.12, 0.2]\n"
        "preload_L = -0.005\n[design.search]\npopulation = 4\ngenerations = 1\npolish_evaluations = 0\njobs = 1\n"
    )
    assert main(["design", str(f), "--out", str(tmp_path / "r"), "--no-sim", "--quiet", "--pareto"]) == 0
    out = capsys.readouterr().out
    assert "Pareto front" in out and "contact length" in out and (tmp_path / "r" / "study.toml").exists()
    assert main(["design", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "r2"), "--no-sim", "--quiet"]) == 2
    assert "design file" in capsys.readouterr().err


KNOWN = ["model2-y0.1-circle", "model1-y0.1-circle", "model1-y0-circle-polyester", "model2-y0.1-ellipse"]


@pytest.mark.slow
@pytest.mark.parametrize("case_name", KNOWN)
def test_a_default_grippers_ideal_object_is_held_with_at_least_its_contact(case_name):
    """Known answers: the case's ideal object as object 2, the design space around the case's
    gripper (its model, strip and preload; y0, phi0 and the stroke free over ranges that do not
    centre on it), searched from the space's own samples: the design found holds object 2 with at
    least the original gripper's contact (within 1%). The ellipse turns to its stable state (0.42
    rad) in the original as well, so its turn is let up to 30 degrees."""
    from leafgrip.validation.phases import ideal_shape
    from leafgrip.validation.study import load_study

    case = next(c for c in load_study("default").cases if c.name == case_name)
    cfg, st = case.config, case.strip
    L = cfg.finger.length
    _, shape = ideal_shape(case, *bend_lines(cfg))
    dims = (2 * shape.semi_axes[0],) if case.shape == "circle" else tuple(2 * a for a in shape.semi_axes)
    model = 1 if cfg.model.value == "clamped-pinned" else 2
    y0, stroke, phi0 = cfg.y0 / L, cfg.stroke / L, math.degrees(cfg.phi0 or 0.0)
    problem = DesignProblem(
        TargetObject(case.shape, dims),
        StripSpec(
            st.youngs_modulus,
            st.density,
            st.yield_strength,
            Bounds("t", st.thickness, st.thickness),
            Bounds("w", st.width, st.width),
            Bounds("l", L, L),
        ),
        Requirements(friction=case.friction, max_turn_deg=30.0 if case.shape == "ellipse" else 3.0),
        DesignSpace(
            models=(model,),
            y0_L=Bounds("y0", max(0.0, y0 - 0.03), y0 + 0.07),
            phi0_deg=Bounds("phi0", phi0 - 5.0, phi0 + 12.0),
            stroke_L=Bounds("s", stroke - 0.03, stroke + 0.06),
            preload_L=Bounds("p", case.preloads[0] / L, case.preloads[0] / L),
        ),
        SearchSettings(seed=2, population=6, generations=8, polish_evaluations=40, jobs=2),
    )
    original = evaluate(
        problem, Design(model, "symmetric", y0, phi0, stroke, case.preloads[0] / L, st.thickness, st.width, L)
    )
    assert original.feasible
    found = search(problem)
    assert found.feasible
    assert found.best.contact_length >= (1.0 - tol.DESIGN_KNOWN_ANSWER_REL) * original.contact_length


@pytest.mark.slow
def test_the_shipped_60mm_circle_design_holds_in_mujoco_as_predicted(tmp_path):
    """Issue 16's example: a 60 mm circle, F_z >= 4 N at mu 0.5, 0.3 mm steel with a safety factor
    of 1.2: a feasible design whose simulated contact length and N_total are within 5% of the
    prediction (the MuJoCo check), and the report's study file the validation reads."""
    from leafgrip.design.run import run_design
    from leafgrip.validation.study import load_study

    problem = shipped_design("circle-60mm")
    result, check, folder = run_design(problem, tmp_path / "report")
    b = result.best
    assert b.feasible and b.holding_force_z >= 4.0 and b.peak_stress <= 1.6e9 / 1.2
    assert abs(math.degrees(b.turn)) <= 3.0 and b.stable
    assert check is not None and check.passed, check
    assert abs(check.contact_length_rel) <= 0.05 and abs(check.normal_force_rel) <= 0.05
    assert load_study(folder / "study.toml").cases[0].given is not None
    data = json.loads((folder / "design.json").read_text())
    assert data["simulation_check"]["passed"]
    from leafgrip.cli import main  # the study file runs as it is (a quick look: 0 or 1, not an error)

    out = tmp_path / "validation"
    assert main(["validate", "--config", str(folder / "study.toml"), "--quick", "--out", str(out), "--quiet"]) in (0, 1)
    runs = json.loads((out / "report.json").read_text())["results"]
    assert len(runs) == 1 and runs[0].get("error") is None


def test_the_placement_clearances_are_the_shapes_signed_distances():
    """The placement's clearances of a convex polygon at many positions at once (and a circle's in
    closed form) equal Polygon.signed_distance (Ellipse's) at each position."""
    from leafgrip.analytic.contact import Polygon
    from leafgrip.design.evaluate import _convex_clearances

    rng = np.random.default_rng(0)
    pts = 0.03 * rng.normal(size=(500, 2))
    xs = np.array([[0.0, 0.0], [0.01, 0.002], [-0.02, 0.0]])
    for v in (
        TargetObject("rectangle", (0.03, 0.02)),
        TargetObject("triangle", vertices=((0, 0), (0.03, 0), (0.01, 0.025))),
    ):
        local = np.asarray(v.placed((0.0, 0.0), 0.3).vertices)
        want = [np.min(Polygon(local + c).signed_distance(pts)) for c in xs]
        np.testing.assert_allclose(_convex_clearances(local, pts, xs), want, rtol=0.0, atol=tol.DISTANCE)


def test_a_transposed_gripper_and_a_reinforced_one_are_evaluated_alike():
    """The transposed arrangement and reinforced segments go through the same path. The element-B
    gripper's ideal circle is placed at its fit's centre and its N_total is solve_grip's there. The
    transposed gripper's sits off the axis (its lens is only point-symmetric): placed within 1 mm of
    the fit's centre, touching; and a free circle there is pushed out of the point-symmetric lens
    by the return stroke (N_total of order 1e-14 N, for the fit's own circle too): not held."""
    from leafgrip.analytic.catalogue import default_gripper, element
    from leafgrip.analytic.gripper import GripperConfig

    base = default_gripper()
    L = base.finger.length
    segments = tuple((r.start, r.end, r.factor) for r in element("B"))
    for cfg, arrangement, segs in (
        (default_gripper(element("B")), "symmetric", segments),
        (GripperConfig(base.model, base.y0, base.stroke, base.finger, base.phi0, "transposed"), "transposed", ()),
    ):
        fit = fit_ellipse(*bend_lines(cfg), shape="circle")
        problem = DesignProblem(
            TargetObject("circle", (2 * fit.semi_axes[0],)), _steel(), Requirements(max_turn_deg=5.0)
        )
        d = Design(2, arrangement, cfg.y0 / L, math.degrees(cfg.phi0), cfg.stroke / L, -0.005, 0.3e-3, 0.01, L, segs)
        assert d.config(problem) == cfg
        e = evaluate(problem, d)
        g = solve_grip(cfg, e.placed, d.preload)
        assert e.normal_force_total == pytest.approx(g.normal_force_total, rel=1e-12, abs=1e-12)
        if arrangement == "symmetric":
            assert abs(e.placed.center[0] - fit.center[0]) < tol.DESIGN_PLACEMENT_L * L and e.placed.center[1] == 0.0
            assert e.normal_force_total > 1.0 and set(e.violations) <= {"stress"}  # (element B bends it past yield)
        else:
            assert np.hypot(*(np.asarray(e.placed.center) - fit.center)) < 0.01 * L and e.placed.center[1] > 0.0
            assert e.placed_contact > 0.0 and e.binding == "held"
            assert solve_grip(cfg, Ellipse(fit.center, fit.semi_axes), d.preload).normal_force_total < 1e-9
