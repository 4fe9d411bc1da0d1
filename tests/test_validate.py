"""``leafgrip validate`` end to end on a tiny study: the table, the report directory (JSON, Markdown,
plots, clip), the exit status, and a crash that leaves the previous report in place."""

import json
import re

import numpy as np
import pytest

import leafgrip.validation.run as validate
from leafgrip.cli import main
from leafgrip.validation.metrics import extrapolate, limit

TINY = """
[study]
elements = 12
convergence_elements = [16]
analytic_elements = [20, 40]
pullout_steps = 2
clips = {clips}

[targets]
shape_L = {shape}

[strips.steel]
width = 0.010
thickness = 0.3e-3
length = 0.100
youngs_modulus = 200e9
density = 7850.0
yield_strength = 1.6e9

[[cases]]
name = "tiny"
model = "clamped-clamped"
y0_L = 0.1
phi0_deg = 23.0
stroke_L = 0.15
shape = "circle"
preloads_L = [-0.005]
strip = "steel"

[[cases]]
name = "tiny-triangle"
model = "clamped-clamped"
y0_L = 0.1
phi0_deg = 23.0
stroke_L = 0.15
element = "D"
arrangement = "custom"
shape = "triangle"
pose = "held"
preloads_L = [0.002]
strip = "steel"
clip = false

[cases.lower]
model = "clamped-clamped"
y0_L = 0.0
reinforcements = [[0.1, 0.3, 50.0], [0.35, 0.65, 50.0], [0.7, 0.9, 50.0]]
"""


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    base = tmp_path_factory.mktemp("validate")
    cfg = base / "tiny.toml"
    cfg.write_text(TINY.format(clips="true", shape=0.5))
    out = base / "report"
    code = main(["validate", "--config", str(cfg), "--out", str(out), "--quiet"])
    return code, out, cfg


@pytest.mark.slow
def test_report_is_complete(report, capsys):
    code, out, _ = report
    data = json.loads((out / "report.json").read_text())
    r = data["results"][0]
    assert set(r["metrics"]) == {
        "shape_L",
        "contact_length_upper",
        "contact_length_lower",
        "normal_force_total",
        "holding_force_z",
        "pullout_force_x",
    }
    assert data["versions"]["mujoco"] and data["study"]["cases"][0]["name"] == "tiny"
    assert r["analytic"]["discrete"]["elements"] == [20, 40]
    assert (data["study"]["refine_error"], data["study"]["max_elements"]) == (0.02, 32)
    for run in data["results"]:  # refined once, to 32 (twice 16), where 16's N_total was not within 2%
        sim = run["simulation"]
        at_16 = limit(sim["normal_force_total"][:2], [12, 16])
        off = (
            abs(sim["normal_force_total"][1] - at_16[0]) if at_16[2] else abs(np.diff(sim["normal_force_total"][:2])[0])
        )
        assert sim["elements"] == ([12, 16, 32] if off > 0.02 * sim["normal_force_total"][1] else [12, 16])
    # the analytic side is the exact grip, the discrete one beside it; the metrics say which they used
    an = r["analytic"]
    assert an["method"] == "exact" and an["admissibility"]["newton_residual"] < 1e-9 and an["contacts"]
    n = r["metrics"]["normal_force_total"]
    assert n["reference"] == an["reference"]
    assert n["analytic"] == (
        an["normal_force_total"] if an["reference"] == "exact" else an["discrete"]["normal_force_extrapolated"]
    )
    assert "N_total: exact grip" in (out / "summary.md").read_text()
    oop = an["out_of_plane"]  # the z pull with the fingers' out-of-plane response and its feedback
    assert oop["planar_force_z"] == pytest.approx(an["holding_force_z"], rel=1e-12) and oop["slips"]
    assert oop["force_z"] == pytest.approx((1 + oop["rise"]) * oop["planar_force_z"], rel=1e-12)
    assert oop["feedback_iterations"] >= 1
    fz = r["metrics"]["holding_force_z"]  # the simulation is compared with the out-of-plane prediction
    assert fz["analytic"] == oop["force_z"] and fz["analytic_planar"] == oop["planar_force_z"]
    assert "out-of-plane mu N at slip" in fz["at"]
    assert "Out of plane (saint-venant torsion, the twist's moment fed back" in (out / "summary.md").read_text()
    folder = out / r["folder"]
    for name in ("grip.png", "contact_force.png", "pullout.png", "convergence.png", "clip.mp4", "final.png"):
        assert (folder / name).stat().st_size > 0, name
    summary = (out / "summary.md").read_text()
    assert "| normal_force_total |" in summary
    fz, fx = r["metrics"]["holding_force_z"], r["metrics"]["pullout_force_x"]
    # the z pull says how its force relates to mu N where it was read
    assert fz["coulomb_ratio"] == pytest.approx(fz["sliding_ratio"] / (1.0 + fz["normal_force_change"]))
    assert f"F_z: MuJoCo ({r['simulation']['elements'][-1]} elements)" in summary
    assert set(fx["curves"]) == {"displacement", "sim", "analytic", "rel"}
    tri = data["results"][1]
    assert tri["pose"] == "held" and len(tri["object"]["vertices"]) == 3
    assert set(tri["holder"]) == {"analytic", "simulation", "mu_needed_analytic", "mu_needed_simulation"}
    assert {"holds", "margin", "friction_needed", "friction_available"} <= set(tri["rollover"]["analytic"])
    # the triangle's own clip = false overrides the study's clips = true (software rendering: 0.24 s a frame)
    assert [c["clip"] for c in data["study"]["cases"]] == [True, False]
    assert not list((out / tri["folder"]).glob("*.mp4")) and not list((out / tri["folder"]).glob("final.png"))
    assert "non-rollover (thesis eq. 33)" in summary
    assert f"[{r['folder']}/clip.mp4]" in summary and f"![final frame]({r['folder']}/final.png)" in summary
    # summary.json: one compact entry per run beside the full report
    compact = json.loads((out / "summary.json").read_text())
    assert compact["schema"] == "leafgrip-summary/1" and compact["pass"] == data["pass"]
    assert [x["folder"] for x in compact["runs"]] == [x["folder"] for x in data["results"]]
    for x, full in zip(compact["runs"], data["results"]):
        assert x["metrics"] == {
            k: {"value": m["value"], "target": m["target"], "pass": m["pass"]} for k, m in full["metrics"].items()
        }
        assert x["notices"] == full["notices"] and (x["pass"] or x["reason"])
    # 12 elements are far from converged forces: outside the 5% targets, so the exit status says so
    assert code == (0 if data["pass"] else 1)
    assert not data["pass"]


@pytest.mark.slow
def test_crash_leaves_the_previous_report(report, monkeypatch):
    _, out, cfg = report
    before = (out / "report.json").read_text()

    def boom(*args, **kwargs):
        raise RuntimeError("interrupted")

    monkeypatch.setattr(validate, "run_case", boom)
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out), "--quiet"]) == 70  # a bug, said so
    assert (out / "report.json").read_text() == before
    assert sorted(p.name for p in out.parent.iterdir()) == sorted(["report", "tiny.toml"])


def test_bad_config_exits_2_before_running(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(TINY.format(clips="true", shape=0.5).replace('shape = "circle"', 'shape = "square"'))
    assert main(["validate", "--config", str(cfg), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    assert "cases[0].shape" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_an_unknown_case_exits_2_before_running(tmp_path, capsys):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(TINY.format(clips="false", shape=0.5))
    out = tmp_path / "r"
    assert (
        main(["validate", "--config", str(cfg), "--case", "tiny", "--case", "huge", "--out", str(out), "--quiet"]) == 2
    )
    err = capsys.readouterr().err
    assert "--case = 'huge'" in err and "tiny-triangle" in err
    assert not out.exists()


def test_a_study_narrowed_to_some_cases():
    from leafgrip.validation.study import load_study

    study = load_study()
    names = [c.name for c in study.cases]
    only = study.only([names[3], names[1]])
    assert [c.name for c in only.cases] == [names[1], names[3]]  # the study's order
    assert (only.elements, only.targets, only.simulation) == (study.elements, study.targets, study.simulation)


def test_extrapolation_recovers_the_limit_and_reports_its_order():
    elements = [40, 80, 160]
    for order in (1.2, 1.7, 2.0, 3.0):
        values = [9.0 + 5.0 * (1.0 / n) ** order for n in elements]
        limit, used = extrapolate(values, elements)
        assert limit == pytest.approx(9.0, rel=1e-12) and used == pytest.approx(order, rel=1e-9)
    # differences that change sign say nothing of an order: second order from the finest two
    limit, used = extrapolate([9.5, 8.9, 9.1], elements)
    assert used == 2.0 and limit == pytest.approx(9.1 + 0.2 / 3.0)
    assert extrapolate([7.0], [40]) == (7.0, None)


def test_list_prints_the_cases_and_runs_nothing(tmp_path, capsys):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(TINY.format(clips="false", shape=0.5))
    assert main(["validate", "--config", str(cfg), "--list", "--jobs", "1", "--out", str(tmp_path / "r")]) == 0
    out = capsys.readouterr().out
    assert "tiny " in out and "tiny-triangle" in out and "2 runs, about" in out
    assert not (tmp_path / "r").exists()
    assert main(["validate", "--config", str(cfg), "--list", "--jobs", "2"]) == 0
    last = capsys.readouterr().out.splitlines()[-1]
    assert re.fullmatch(r"2 runs: about (.+) one after another, about (.+) on 2 workers \(--jobs 2\)", last), last
    assert main(["validate", "--config", str(cfg), "--list", "--quick"]) == 0
    assert "quick look" in capsys.readouterr().out


@pytest.mark.slow
def test_the_quick_look_is_the_grip_only(tmp_path, capsys):
    """--quick: the grip at 40 elements, no pulls on either side (no F_z, F_x metrics, no pull-out
    curve or plot, the table says so), and a report whose links all exist."""
    import re

    from leafgrip.validation.results import GRIP_METRICS
    from leafgrip.validation.study import QUICK_ELEMENTS

    cfg = tmp_path / "tiny.toml"
    cfg.write_text(TINY.format(clips="true", shape=0.5))
    out = tmp_path / "quick"
    code = main(["validate", "--config", str(cfg), "--case", "tiny", "--quick", "--out", str(out), "--quiet"])
    text = capsys.readouterr().out
    assert code in (0, 1)
    data = json.loads((out / "report.json").read_text())
    assert data["study"]["quick"] and not data["study"]["pulls"]
    (r,) = data["results"]
    assert tuple(r["metrics"]) == GRIP_METRICS and r["analytic"]["pullout"] is None
    assert r["simulation"]["elements"] == [QUICK_ELEMENTS] and r["simulation"]["pull_x"] is None
    assert r["simulation"]["pull_z"] is None and "pullout.png" not in r["files"] and "clip.mp4" not in r["files"]
    row = next(line for line in text.splitlines() if line.startswith("tiny "))
    assert row.split()[-3:-1] == ["-", "-"] and "no F_z and no F_x" in text
    summary = (out / "summary.md").read_text()
    links = re.findall(r"\]\(([^)]+)\)", summary)
    assert links and all((out / link).is_file() for link in links)
    assert "no pulls" in summary and json.loads((out / "summary.json").read_text())["quick"]


TIMINGS = {"wall_s", "wall_time", "real_time_factor"}
"""The keys of report.json that hold how long something took, not what it computed."""


def _computed(report: dict):
    """report.json without its timings."""

    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items() if k not in TIMINGS}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value

    return strip(report)


def _validate(cfg, out, *options) -> tuple[int, dict, bytes]:
    code = main(["validate", "--config", str(cfg), "--out", str(out), "--quiet", *options])
    return code, json.loads((out / "report.json").read_text()), (out / "summary.md").read_bytes()


@pytest.mark.slow
def test_two_jobs_compute_what_one_does(tmp_path):
    """The tiny study (both cases, both pulls, no clips) on two worker processes and in this one:
    report.json bit for bit the same apart from the timings, summary.md the same, the same figures."""
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(TINY.format(clips="false", shape=0.5))
    serial = _validate(cfg, tmp_path / "serial", "--jobs", "1")
    pooled = _validate(cfg, tmp_path / "pooled", "--jobs", "2")
    assert serial[0] == pooled[0] and _computed(serial[1]) == _computed(pooled[1]) and serial[2] == pooled[2]
    for r in serial[1]["results"]:
        names = sorted(p.name for p in (tmp_path / "serial" / r["folder"]).iterdir())
        assert names == sorted(p.name for p in (tmp_path / "pooled" / r["folder"]).iterdir()) and names


@pytest.mark.slow
def test_a_dask_cluster_computes_what_one_process_does(tmp_path):
    """The quick look of the tiny study on a LocalCluster of two worker processes (--scheduler)
    against the same in this process."""
    distributed = pytest.importorskip("distributed")
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(TINY.format(clips="false", shape=0.5))
    serial = _validate(cfg, tmp_path / "serial", "--jobs", "1", "--quick")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        dask = _validate(cfg, tmp_path / "dask", "--quick", "--scheduler", c.scheduler_address)
    assert serial[0] == dask[0] and _computed(serial[1]) == _computed(dask[1]) and serial[2] == dask[2]
    assert len(dask[1]["results"]) == 2


@pytest.mark.slow
def test_a_study_on_graded_meshes(tmp_path):
    """[simulation] mesh = "graded": the tiny circle's quick look on meshes graded by its exact
    grip, recorded in the report's settings; the simulated grip is another one than on the uniform
    mesh (the vertices moved) but the same grip (within the coarse meshes' difference); with
    --jobs 2 (its simulation a task of a second sweep) the same report."""
    cfg = tmp_path / "tiny.toml"
    text = TINY.format(clips="false", shape=0.5)
    cfg.write_text(text)
    uniform = _validate(cfg, tmp_path / "uniform", "--quick", "--case", "tiny", "--jobs", "1")[1]
    cfg.write_text(text.replace("[targets]", '[simulation]\nmesh = "graded"\n\n[targets]', 1))
    graded = _validate(cfg, tmp_path / "graded", "--quick", "--case", "tiny", "--jobs", "1")[1]
    assert graded["settings"]["mesh"] == "graded" and uniform["settings"]["mesh"] == "uniform"
    n_uniform, n_graded = (r["results"][0]["simulation"]["normal_force_total"][0] for r in (uniform, graded))
    assert n_graded != n_uniform and abs(n_graded / n_uniform - 1.0) < 0.5
    # as tasks, its simulation after its analytic phase (the densities come from the exact grip)
    pooled = _validate(cfg, tmp_path / "pooled", "--quick", "--case", "tiny", "--jobs", "2")[1]
    assert _computed(pooled) == _computed(graded)


def test_progress_in_a_log_is_plain_lines_a_quarter_apart(capsys):
    from leafgrip.cli import _percent_split, _progress_line

    assert _percent_split("tiny: simulation: x pull 37%") == ("tiny: simulation: x pull", 37.0)
    assert _percent_split("tiny: exact grip") == ("tiny: exact grip", None)
    say = _progress_line()  # capsys's stderr is not a terminal
    for p in range(0, 101):
        say(f"tiny: simulation: z pull {p}%")
    say("tiny: simulation, 80 elements")
    lines = capsys.readouterr().err.splitlines()
    assert lines == [f"  tiny: simulation: z pull {p}%" for p in (0, 25, 50, 75, 100)] + [
        "  tiny: simulation, 80 elements"
    ]
    assert not any("\r" in line or "\033" in line for line in lines)


def _browser():
    """Headless Chromium (Debian's chromium-headless-shell or chromium), or None."""
    import shutil

    return shutil.which("chromium-headless-shell") or shutil.which("chromium")


@pytest.mark.slow
def test_every_figure_the_reports_reference_is_there(report):
    """Browser-free: each link of summary.md names a file of the report; each figure of report.html
    is embedded PNG data, its clip MP4 data, and every run's plots are among them."""
    import base64
    import re

    _, out, _ = report
    summary = (out / "summary.md").read_text()
    links = re.findall(r"\]\(([^)]+)\)", summary)
    assert links and all((out / link).is_file() for link in links), [x for x in links if not (out / x).is_file()]
    page = (out / "report.html").read_text()
    images = re.findall(r'<img src="data:image/png;base64,([^"]+)"', page)
    videos = re.findall(r'<video [^>]*src="data:video/mp4;base64,([^"]+)"', page)
    pngs = [name for name in links if name.endswith(".png")]
    assert len(images) == len(pngs) and len(videos) == sum(name.endswith(".mp4") for name in links) == 1
    assert all(base64.b64decode(b)[:8] == b"\x89PNG\r\n\x1a\n" for b in images)
    assert base64.b64decode(videos[0])[4:8] == b"ftyp"
    assert 'id="results"' in page and 'src="http' not in page  # self-contained


@pytest.mark.slow
def test_the_html_report_opens_in_a_browser(report, tmp_path):
    """Headless Chromium opens report.html: its DOM has the results table with a link to each run,
    and the screenshot is not blank and shows the table's pass and miss cells."""
    import os
    import subprocess

    from matplotlib.image import imread

    browser = _browser()
    if browser is None:
        if os.environ.get("LEAFGRIP_REQUIRE_BROWSER"):
            pytest.fail("no headless Chromium (Debian: apt-get install chromium-headless-shell)")
        pytest.skip("no headless Chromium (Debian: apt-get install chromium-headless-shell)")
    _, out, _ = report
    url = (out / "report.html").resolve().as_uri()
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--window-size=1280,900"]
    dom = subprocess.run([browser, *flags, "--dump-dom", url], capture_output=True, text=True, timeout=120).stdout
    data = json.loads((out / "report.json").read_text())
    assert '<table class="sortable" id="results">' in dom
    for r in data["results"]:
        assert f">{r['case']}</a>" in dom
    shot = tmp_path / "report.png"
    subprocess.run([browser, *flags, f"--screenshot={shot}", url], capture_output=True, timeout=120, check=True)
    pixels = imread(shot)[..., :3]
    assert pixels.std() > 0.05  # not a blank page
    rgb = np.round(pixels * 255).astype(int)
    green = np.all(np.abs(rgb - [0xDD, 0xFF, 0xDD]) <= 2, axis=-1).sum()
    red = np.all(np.abs(rgb - [0xFF, 0xDD, 0xDD]) <= 2, axis=-1).sum()
    assert green > 200 and red > 200  # the table's cells, coloured by pass and miss


def test_a_convergence_that_turns_back_is_not_extrapolated():
    from leafgrip.validation.metrics import limit, monotone

    elements = [40, 80, 160]
    steady = [9.0 + 5.0 / n**2 for n in elements]
    assert monotone(steady) and limit(steady, elements)[:2] == pytest.approx(extrapolate(steady, elements))
    turning = [8.693, 8.213, 8.549]  # the turned ellipse's discrete N before leafgrip 0.2 (issue 14)
    assert not monotone(turning)
    assert limit(turning, elements) == (8.549, None, False)
    assert monotone([5.0]) and limit([5.0], [40]) == (5.0, None, True)
