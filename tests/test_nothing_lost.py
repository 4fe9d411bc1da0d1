"""Issue 10: nothing lost, nothing silently wrong. Each careless or bad input gets its exit status
(0 ok, 1 targets missed, 2 bad input, 3 solver, 4 simulation, 5 environment, 70 a bug), a one-line
message that names the thing, and leaves every earlier file byte for byte as it was.

Report-folder tests run ``leafgrip validate`` with ``run_case`` replaced by a quick stand-in (the
report folder's handling does not depend on what a case computes); the runs of the real thing are
in test_validate.py."""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
import tolerances as tol

import leafgrip.validation.run as validate
from leafgrip.analytic import Finger, GripperConfig, bend_lines
from leafgrip.analytic.contact import Ellipse, finger_surfaces
from leafgrip.analytic.errors import ConvergenceError, ParameterError
from leafgrip.analytic.fit import fit_ellipse
from leafgrip.cli import main
from leafgrip.cli import main as analytic_main
from leafgrip.validation.reportdir import MARKER, ReportFolder
from leafgrip.validation.study import MAX_RUNS, parse_study

REPO = Path(__file__).resolve().parents[1]

STUDY = """
[study]
elements = 12
convergence_elements = [16]
analytic_elements = [20, 40]
pullout_steps = 2
clips = false

[strips.steel]
width = 0.010
thickness = 0.3e-3
length = 0.100
youngs_modulus = 200e9
density = 7850.0
yield_strength = 1.6e9

[[cases]]
name = "{name}"
model = "clamped-clamped"
y0_L = 0.1
phi0_deg = 23.0
stroke_L = 0.15
shape = "circle"
preloads_L = {preloads}
strip = "steel"
"""


def study_file(folder: Path, name="quick", preloads="[-0.005]", extra="") -> Path:
    path = folder / "study.toml"
    path.write_text(extra + STUDY.format(name=name, preloads=preloads))
    return path


def quick_case(case, preload, study, out_dir, progress=None):
    """Stands in for validate.run_case: a failed case, recorded in a complete report at once."""
    raise ConvergenceError("stand-in case", 0.0)


@pytest.fixture
def quick(monkeypatch):
    monkeypatch.setattr(validate, "run_case", quick_case)


def snapshot(folder: Path) -> dict:
    """Every file under ``folder`` (hidden ones too) with its bytes."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def leftovers(folder: Path, name: str) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(f".{name}."))


@pytest.fixture
def report(tmp_path, quick):
    """An earlier report in tmp_path/report, and the study that made it."""
    cfg = study_file(tmp_path)
    out = tmp_path / "report"
    assert (
        main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out), "--quiet"]) == 1
    )  # a failed case: exit 1
    assert (out / MARKER).is_file() and (out / "report.json").is_file()
    return cfg, out


@pytest.fixture
def unwritable(tmp_path):
    """A folder this process cannot write into: a read-only one, or (as root, whom permission bits
    do not stop) the kernel's /sys."""
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        fd, probe = tempfile.mkstemp(dir=folder)
    except OSError:
        yield folder
    else:
        os.close(fd)
        os.unlink(probe)
        try:
            fd, probe = tempfile.mkstemp(dir="/sys")
        except OSError:
            yield Path("/sys")
        else:
            os.close(fd)
            os.unlink(probe)
            pytest.skip("no folder here that this user cannot write")
    finally:
        folder.chmod(0o755)


# -- the report folder ---------------------------------------------------------------------------


@pytest.mark.parametrize("out", [".", "", "{cwd}/..", "{cwd}/sub/.."])
def test_out_never_replaces_the_current_folder(tmp_path, monkeypatch, capsys, quick, out):
    work = tmp_path / "work"
    (work / "sub").mkdir(parents=True)
    (work / "notes.txt").write_text("mine")
    cfg = study_file(tmp_path)
    monkeypatch.chdir(work)
    before = snapshot(tmp_path)
    assert (
        main(["validate", "--jobs", "1", "--config", str(cfg), "--out", out.format(cwd=work), "--quiet", "--force"])
        == 2
    )
    err = capsys.readouterr().err
    assert "--out" in err and err.count("\n") == 1
    assert snapshot(tmp_path) == before


def test_out_refuses_a_file_and_a_foreign_folder_unless_forced(tmp_path, capsys, quick):
    cfg = study_file(tmp_path)
    mine = tmp_path / "results.csv"
    mine.write_text("1,2,3\n")
    foreign = tmp_path / "photos"
    foreign.mkdir()
    (foreign / "cat.jpg").write_bytes(b"\xff\xd8")
    before = snapshot(tmp_path)
    for out in (mine, foreign):
        assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert f"--out = '{out}'" in err and "--force" in err
    assert snapshot(tmp_path) == before
    assert not leftovers(tmp_path, "results.csv") and not leftovers(tmp_path, "photos")
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(foreign), "--quiet", "--force"]) == 1
    assert (foreign / MARKER).is_file() and not (foreign / "cat.jpg").exists()
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(mine), "--quiet", "--force"]) == 1
    assert (mine / MARKER).is_file()


def test_an_empty_folder_and_an_earlier_report_are_replaced(tmp_path, report, capsys):
    cfg, out = report
    (out / "report.json").write_text("stale")
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out), "--quiet"]) == 1
    assert json.loads((out / "report.json").read_text())["results"][0]["case"] == "quick"
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(empty), "--quiet"]) == 1
    assert (empty / MARKER).is_file()
    assert not leftovers(tmp_path, "report") and not leftovers(tmp_path, "empty")


def test_a_failed_run_leaves_the_earlier_report_byte_identical(tmp_path, report, monkeypatch, capsys):
    cfg, out = report
    before = snapshot(tmp_path)

    def broken(*args, **kwargs):
        raise TypeError("a bug in a case")

    monkeypatch.setattr(validate, "run_case", broken)
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out), "--quiet"]) == 70
    err = capsys.readouterr().err
    assert "internal error" in err and "Traceback" not in err
    assert snapshot(tmp_path) == before


def test_debug_shows_the_traceback(tmp_path, report, monkeypatch, capsys):
    cfg, out = report

    def broken(*args, **kwargs):
        raise TypeError("a bug in a case")

    monkeypatch.setattr(validate, "run_case", broken)
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out), "--quiet", "--debug"]) == 70
    assert "Traceback" in capsys.readouterr().err


def test_a_second_run_into_the_same_report_is_refused_and_told_who_writes_it(tmp_path, report, capsys):
    cfg, out = report
    before = snapshot(out)
    with ReportFolder(out):
        assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out), "--quiet"]) == 5
        err = capsys.readouterr().err
        assert "another leafgrip validate is writing this report" in err and f"pid {os.getpid()}" in err
    assert snapshot(out) == before
    assert (
        main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out), "--quiet"]) == 1
    )  # the lock went with it
    assert not leftovers(tmp_path, "report")


SLOW_RUN = """
import sys, time
import leafgrip.validation.run as validate
from leafgrip.analytic.errors import ConvergenceError

def slow_case(case, preload, study, out_dir, progress=None):
    (out_dir / "started").write_text("x")
    time.sleep(60)
    raise ConvergenceError("stand-in", 0.0)

validate.run_case = slow_case
from leafgrip.cli import main
sys.exit(main(["validate", "--jobs", "1", "--config", sys.argv[1], "--out", sys.argv[2], "--quiet"]))
"""


def _start_slow_run(cfg: Path, out: Path) -> subprocess.Popen:
    proc = subprocess.Popen(
        [sys.executable, "-c", SLOW_RUN, str(cfg), str(out)], cwd=str(REPO), stderr=subprocess.PIPE, text=True
    )
    deadline = time.monotonic() + 60
    while not list(out.parent.glob(f".{out.name}.tmp.*/quick/*/started")):
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() < deadline, "the run never started its case"
        time.sleep(0.05)
    return proc


@pytest.mark.parametrize("how, status", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_terminated_and_interrupted_runs_clean_up_and_keep_the_report(tmp_path, report, how, status):
    cfg, out = report
    before = snapshot(tmp_path)
    proc = _start_slow_run(cfg, out)
    proc.send_signal(how)
    assert proc.wait(timeout=30) == status
    assert "nothing was left half-written" in proc.stderr.read()
    assert snapshot(tmp_path) == before  # the earlier report as it was, no temporary folder, no lock


@pytest.mark.slow
def test_ctrl_c_stops_the_worker_processes_and_keeps_the_report(tmp_path, report):
    """--jobs 2 with real runs (two preloads, one per worker): Ctrl-C once both workers run, and
    the command exits 130, every worker process is gone and the earlier report is as it was."""
    import psutil

    cfg, out = report
    cfg.write_text(STUDY.format(name="quick", preloads="[-0.005, -0.006]"))
    before = snapshot(tmp_path)
    proc = subprocess.Popen(
        [sys.executable, "-m", "leafgrip.cli", "validate", "--jobs", "2", "--config", str(cfg), "--out", str(out)],
        cwd=str(REPO),
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60
    workers: list = []
    while len(workers) < 2:
        assert proc.poll() is None and time.monotonic() < deadline, "the workers never started"
        workers = [c for c in psutil.Process(proc.pid).children(recursive=True) if "loky" in " ".join(c.cmdline())]
        time.sleep(0.1)
    time.sleep(1.0)  # both in their runs
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=30) == 130, proc.stderr.read()
    gone, alive = psutil.wait_procs(workers, timeout=10)
    assert not alive, [w.cmdline() for w in alive]
    assert snapshot(tmp_path) == before


def test_a_killed_run_keeps_the_report_and_the_next_run_cleans_up(tmp_path, report, capsys):
    cfg, out = report
    before = snapshot(out)
    proc = _start_slow_run(cfg, out)
    proc.kill()
    proc.wait(timeout=30)
    assert snapshot(out) == before
    assert any(n.startswith(".report.tmp.") for n in leftovers(tmp_path, "report"))  # SIGKILL leaves it
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out)]) == 1
    assert "removed .report.tmp." in capsys.readouterr().err
    assert leftovers(tmp_path, "report") == []


def test_a_run_killed_between_the_two_renames_has_its_report_put_back(tmp_path, report, monkeypatch, capsys):
    """Where the file system cannot exchange two names at once, the old report is renamed aside
    first; a kill before the new one is renamed in leaves it aside, and the next run restores it
    before anything else (so a failure of that run leaves it in place)."""
    cfg, out = report
    before = snapshot(out)
    aside = tmp_path / ".report.old.12345"
    os.rename(out, aside)

    def broken(*args, **kwargs):
        raise TypeError("a bug in a case")

    monkeypatch.setattr(validate, "run_case", broken)
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out)]) == 70
    assert "restored the report a killed run had moved to .report.old.12345" in capsys.readouterr().err
    assert snapshot(out) == before and not leftovers(tmp_path, "report")


def test_without_an_atomic_exchange_the_report_is_still_replaced(tmp_path, report, monkeypatch):
    cfg, out = report
    monkeypatch.setattr("leafgrip.validation.reportdir._exchange", lambda a, b: False)
    (out / "summary.md").write_text("stale")
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(out), "--quiet"]) == 1
    assert (out / "summary.md").read_text() != "stale" and not leftovers(tmp_path, "report")


def test_validate_into_an_unwritable_folder_fails_before_running(unwritable, tmp_path, capsys, monkeypatch):
    ran = []
    monkeypatch.setattr(validate, "run_case", lambda *a, **k: ran.append(1))
    cfg = study_file(tmp_path)
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(unwritable / "report"), "--quiet"]) == 5
    err = capsys.readouterr().err
    assert "environment problem" in err and str(unwritable) in err and not ran


# -- the study, checked before anything runs ------------------------------------------------------


@pytest.mark.parametrize(
    "name, preloads, key",
    [
        ("twice", "[-0.005, -0.0050001]", "cases[0].preloads_L[1]"),
        ("twice", "[-0.005, -0.005]", "cases[0].preloads_L[1]"),
        ("..", "[-0.005]", "cases[0].name"),
        (".hidden", "[-0.005]", "cases[0].name"),
        ("x" * 300, "[-0.005]", "cases[0].name"),
        ("a/b", "[-0.005]", "cases[0].name"),
    ],
)
def test_case_folders_are_safe_and_distinct(tmp_path, capsys, quick, name, preloads, key):
    cfg = study_file(tmp_path, name=name, preloads=preloads)
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    assert f"{key} = " in capsys.readouterr().err
    assert not (tmp_path / "r").exists() and not leftovers(tmp_path, "r")


def test_case_names_that_differ_only_in_case_collide():
    import tomllib

    case = "[[cases]]" + STUDY.split("[[cases]]")[1]
    text = STUDY.format(name="Circle", preloads="[-0.005]") + case.format(name="circle", preloads="[-0.005]")
    with pytest.raises(ParameterError, match=r"cases\[1\]\.name"):
        parse_study(tomllib.loads(text))


@pytest.mark.parametrize(
    "edit, key",
    [
        (("convergence_elements = [16]", "convergence_elements = 80"), "study.convergence_elements"),
        (("analytic_elements = [20, 40]", "analytic_elements = 40"), "study.analytic_elements"),
        (('shape = "circle"', 'shape = "circle"\nelement = ["A"]'), "cases[0].element"),
        (('strip = "steel"', 'strip = ["steel"]'), "cases[0].strip"),
        (('model = "clamped-clamped"', 'model = "clamped"'), "cases[0].model"),
        (('model = "clamped-clamped"', "model = 2"), "cases[0].model"),
        (('shape = "circle"', 'shape = ["circle"]'), "cases[0].shape"),
        (("[study]", "study = 5\n[targets]"), "study"),
        (("[[cases]]", "cases = 3\n[[nothing]]"), ""),
    ],
)
def test_study_values_of_the_wrong_shape_are_named(tmp_path, capsys, quick, edit, key):
    text = STUDY.format(name="quick", preloads="[-0.005]").replace(*edit)
    cfg = tmp_path / "bad.toml"
    cfg.write_text(text)
    code = main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(tmp_path / "r"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("leafgrip: error: ") and err.count("\n") == 1
    assert f"{key} = " in err if key else "= " in err
    assert not (tmp_path / "r").exists()


def test_invalid_utf8_and_a_folder_as_config_are_bad_input(tmp_path, capsys):
    cfg = tmp_path / "latin1.toml"
    cfg.write_bytes(STUDY.format(name="caf\xe9", preloads="[-0.005]").encode("latin-1"))
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    assert "UTF-8" in capsys.readouterr().err
    assert main(["validate", "--jobs", "1", "--config", str(tmp_path), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    assert "not a folder" in capsys.readouterr().err


def test_too_many_runs_are_refused_with_an_estimate(tmp_path, capsys):
    preloads = "[" + ", ".join(f"{-0.0001 - 1e-5 * k:.6f}" for k in range(5000)) + "]"
    cfg = study_file(tmp_path, preloads=preloads)
    assert main(["validate", "--jobs", "1", "--config", str(cfg), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "5000 runs" in err and f"at most {MAX_RUNS} runs" in err and " h on 2 cores" in err


def test_the_simulation_table_is_checked_and_used(tmp_path, capsys):
    from leafgrip.validation.study import load_study

    assert (
        main(
            [
                "validate",
                "--config",
                str(study_file(tmp_path, extra="[simulation]\ndrag = -1\n")),
                "--out",
                str(tmp_path / "r"),
                "--quiet",
            ]
        )
        == 2
    )
    assert "simulation.drag = -1" in capsys.readouterr().err
    assert (
        main(
            [
                "validate",
                "--config",
                str(study_file(tmp_path, extra="[simulation]\nelements = 80\n")),
                "--out",
                str(tmp_path / "r"),
                "--quiet",
            ]
        )
        == 2
    )
    assert "simulation.elements" in capsys.readouterr().err
    study = load_study(study_file(tmp_path, extra="[simulation]\nsettle_time_limit = 20.0\n"))
    assert study.simulation.settle_time_limit == 20.0


# -- the simulation checks the grip it measures ---------------------------------------------------


@pytest.mark.slow
def test_an_object_the_coarse_fingers_let_through_is_a_simulation_error(capsys):
    assert main(["simulate", "--elements", "4", "--object", "circle", "--no-pulls", "--quiet"]) == 4
    err = capsys.readouterr().err
    assert "left the gripping zone" in err and "raise the elements (4 now" in err


@pytest.mark.slow
def test_an_object_the_fingers_never_touch_is_a_simulation_error():
    from leafgrip.analytic.catalogue import default_gripper
    from leafgrip.sim import GraspObject, SimSettings, SimulationError, simulate_grip
    from leafgrip.sim.report import ideal_object

    cfg = default_gripper()
    ideal, _ = ideal_object(cfg, "circle")
    r = ideal.shape.semi_axes[0]
    small = GraspObject(Ellipse(ideal.shape.center, (0.5 * r, 0.5 * r)))
    with pytest.raises(SimulationError, match="the fingers never touch the object") as info:
        simulate_grip(cfg, small, SimSettings(elements=12), preload=-0.005 * cfg.finger.length, pulls=False)
    assert "negative one" in info.value.advice


def test_no_force_where_the_unloaded_fingers_overlap_the_object_is_a_simulation_error():
    """The decision of _check_grip on a measured grip without force: if the fingers without the
    object would overlap it at the grip stroke, the analytic grip carries force and the simulation
    lost it."""
    from types import SimpleNamespace

    from leafgrip.analytic.catalogue import default_gripper
    from leafgrip.sim import SimSettings, SimulationError
    from leafgrip.sim.protocol import _check_grip
    from leafgrip.sim.report import ideal_object

    cfg = default_gripper()
    obj, _ = ideal_object(cfg, "circle")
    fake = SimpleNamespace(gm=SimpleNamespace(obj=obj, object_body="object"), settings=SimSettings())
    result = SimpleNamespace(
        object_pose=(*obj.shape.centroid, 0.0), normal_force_total=0.0, diagnostics={"object_in_zone": True}
    )
    with pytest.raises(SimulationError, match="overlaps it by .* at the grip stroke"):
        _check_grip(fake, cfg, result, cfg.stroke - 0.005 * cfg.finger.length)


@pytest.mark.slow
@pytest.mark.parametrize("scale, shift, what", [(1.3, 0.0, "overlaps the"), (0.3, 0.5, "inside the gripping zone")])
def test_an_object_that_does_not_fit_is_refused_before_the_run(scale, shift, what):
    from leafgrip.analytic.catalogue import default_gripper
    from leafgrip.sim import GraspObject, simulate_grip
    from leafgrip.sim.report import ideal_object

    cfg = default_gripper()
    ideal, _ = ideal_object(cfg, "circle")
    (x, y), (a, _) = ideal.shape.center, ideal.shape.semi_axes
    obj = GraspObject(Ellipse((x, y + shift * cfg.finger.length), (scale * a, scale * a)))
    t0 = time.perf_counter()
    with pytest.raises(ParameterError, match=what) as info:
        simulate_grip(cfg, obj, preload=-0.005 * cfg.finger.length, pulls=False)
    assert info.value.parameter == "obj"
    assert time.perf_counter() - t0 < 30.0  # refused from the analytic bend lines, no simulation


# -- clips ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("clip", ["same.png", "run.v1/clip", "out.avi", ""])
def test_the_clip_extension_decides_the_format_and_is_checked_first(tmp_path, monkeypatch, capsys, clip):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "run.v1").mkdir()
    t0 = time.perf_counter()
    assert main(["simulate", "--clip", clip, "--quiet"]) == 2
    assert "--clip = " in capsys.readouterr().err
    assert time.perf_counter() - t0 < 5.0 and sorted(p.name for p in tmp_path.rglob("*")) == ["run.v1"]


def test_a_clip_into_an_unwritable_folder_fails_before_the_run(unwritable, capsys):
    t0 = time.perf_counter()
    assert main(["simulate", "--clip", str(unwritable / "clip.mp4"), "--quiet"]) == 5
    assert "environment problem: --clip" in capsys.readouterr().err
    assert time.perf_counter() - t0 < 5.0


def _leafgrip(*args, env=None, cwd=None):
    code = "import sys; from leafgrip.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.run(
        [sys.executable, "-c", code, *args],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, **(env or {})},
        cwd=cwd,
    )


@pytest.mark.slow
def test_no_renderer_is_an_environment_problem_before_the_run(tmp_path):
    env = {"MUJOCO_GL": "glfw", "DISPLAY": ""}
    p = _leafgrip("simulate", "--clip", str(tmp_path / "c.mp4"), "--quiet", env=env)
    assert p.returncode == 5 and "offscreen rendering (MUJOCO_GL='glfw')" in p.stderr
    assert "Traceback" not in p.stderr and not list(tmp_path.iterdir())
    p = _leafgrip("simulate", "--quiet", env={"MUJOCO_GL": "no-such-backend"})
    assert p.returncode == 5 and "MUJOCO_GL='no-such-backend'" in p.stderr and "Traceback" not in p.stderr
    p = _leafgrip("bend", "--out", "none", env={"MUJOCO_GL": "no-such-backend"})  # analytic: needs no MuJoCo
    assert p.returncode == 0, p.stderr


# -- silently wrong answers -----------------------------------------------------------------------


def test_crossing_fingers_have_no_gripping_zone(tmp_path, capsys):
    assert analytic_main(["bend", "--branch", "-1", "--out", str(tmp_path / "b.png"), "--json"]) == 0
    g = json.loads(capsys.readouterr().out)["gripper"]
    assert g["finger_crossings"] and g["zone_height"] is None
    assert analytic_main(["bend", "--branch", "-1", "--out", "none"]) == 0
    assert "NO gripping zone" in capsys.readouterr().out
    assert analytic_main(["fit", "--branch", "-1", "--out", "none"]) == 2
    assert "do not cross" in capsys.readouterr().err


def test_swapped_fingers_are_refused_and_reversed_surfaces_give_the_same_ideal_object():
    cfg = GripperConfig("clamped-clamped", 0.1, 0.15, Finger(1.0, 1.0), phi0=0.4)
    upper, lower = bend_lines(cfg)
    with pytest.raises(ParameterError, match="swapped"):
        fit_ellipse(lower, upper)
    up, lo = finger_surfaces(upper, lower)
    with pytest.raises(ParameterError, match="swapped"):
        fit_ellipse(lo.points, up.points)
    same = fit_ellipse(up.points, lo.points)
    for a, b in ((up.points[::-1], lo.points), (up.points, lo.points[::-1]), (up.points[::-1], lo.points[::-1])):
        other = fit_ellipse(a, b)
        assert abs(other.contact_length - same.contact_length) < tol.FIT_ORDER_L
        assert np.max(np.abs(np.subtract(other.center, same.center))) < tol.FIT_ORDER_L


@pytest.mark.parametrize(
    "args",
    [
        ((float("nan"), 0.0), (1.0, 1.0)),
        ((0.0, 0.0), (1.0, float("inf"))),
        ((0.0, 0.0), (1.0, 1.0), float("nan")),
        ((0.0, 0.0, 0.0), (1.0, 1.0)),
    ],
)
def test_an_ellipse_with_non_finite_values_is_refused(args):
    with pytest.raises(ParameterError):
        Ellipse(*args)


def test_a_huge_modulus_is_refused_not_printed_as_infinity(capsys):
    code = analytic_main(
        [
            "bend",
            "--strip",
            "0.01",
            "0.0003",
            "1e300",
            "--length",
            "0.1",
            "--y0-L",
            "0.1",
            "--stroke-L",
            "0.15",
            "--out",
            "none",
            "--json",
        ]
    )
    assert code == 2 and "--strip E = 1e+300" in capsys.readouterr().err


def test_a_result_with_a_non_finite_number_is_never_printed():
    from leafgrip.analytic.report import require_finite_summary

    require_finite_summary({"a": [1.0, {"b": 2.0}]})
    with pytest.raises(ConvergenceError, match=r"upper\.strain_energy came out inf"):
        require_finite_summary({"upper": {"strain_energy": float("inf")}})


def test_a_failed_analytic_pullout_never_counts_as_agreement():
    """The held-out circle's analytic pull-out stopped with 'Iteration limit reached' after its force
    had climbed; MuJoCo kept the object. That was counted as 'both keep the object'."""
    from types import SimpleNamespace

    from leafgrip.analytic.pullout import PulloutCurve
    from leafgrip.validation.study import Targets

    curve = PulloutCurve(
        np.array([0.0, 1e-3, 2e-3]),
        np.array([1.0, 8.0, 30.0]),
        np.zeros(3),
        np.full(3, 2.0),
        0.5,
        "solver",
        "grip solve did not converge: Iteration limit reached",
    )
    from leafgrip.sim.results import PullOutcome
    from leafgrip.validation.metrics import pullout_metric

    sim = SimpleNamespace(
        pull_x=SimpleNamespace(
            left_grip=False,
            criterion="peak (still held)",
            outcome=PullOutcome.STILL_HELD,
            displacement=np.array([0.0, 2e-3]),
            force=np.array([1.0, 9.0]),
        ),
        pullout_force_x=9.0,
    )
    m = pullout_metric(sim, curve, 1.0, Targets(), "sim 40 vs the discrete grip at 40 elements")
    assert m.passed is False and m.value is None and "failed" in m.note


# -- clean errors -----------------------------------------------------------------------------------


@pytest.mark.parametrize("command", ["bend", "fit"])
def test_plots_into_an_unwritable_folder_are_an_environment_problem(unwritable, capsys, command):
    assert analytic_main([command, "--out", str(unwritable / "p.png")]) == 5
    err = capsys.readouterr().err
    assert "environment problem: --out" in err and err.count("\n") == 1


@pytest.mark.parametrize(
    "args, says",
    [
        (["--length", "1e200"], "length = 1e+200"),
        (["--phi0-deg", "90"], "--phi0-deg = 90.0 is invalid: must be in (-90, 90) degrees"),
        (["--y0-L", "nan"], "--y0-L = nan is invalid"),
        (["--model", "clamped-pinned", "--phi0-deg", "10"], "--phi0-deg = 10.0"),
    ],
)
def test_bad_values_are_named_in_the_units_they_were_given(capsys, args, says):
    assert analytic_main(["bend", *args, "--out", "none"]) == 2
    err = capsys.readouterr().err
    assert says in err and "np.float64" not in err


@pytest.mark.parametrize(
    "args, says",
    [
        (["--object-density", "-1"], "object_density = -1.0"),
        (
            ["--object", "circle", "--preload-L", "0.6"],
            "--preload-L = 0.6 is invalid: must be within +-0.1 (a fraction of L)",
        ),
        (["--sim-setting", "drag=-1"], "--sim-setting drag = -1"),
        (["--sim-setting", "no_such=1"], "--sim-setting = 'no_such=1'"),
        (["--phi0-deg", "90"], "in (-90, 90) degrees"),
    ],
)
def test_simulate_bad_values_are_named(capsys, args, says):
    assert main(["simulate", *args, "--quiet"]) == 2
    assert says in capsys.readouterr().err


@pytest.mark.slow
def test_simulation_advice_says_how_to_set_what_it_names(capsys):
    assert main(["simulate", "--sim-setting", "settle_time_limit=0.05", "--elements", "12", "--quiet"]) == 4
    err = capsys.readouterr().err
    assert "raise settle_time_limit" in err and "--sim-setting NAME=VALUE" in err


def test_the_exit_codes_are_documented_in_the_readme():
    from leafgrip.cli import EXIT_CODES

    readme = (REPO / "README.md").read_text()
    table = readme[readme.index("## Exit codes") :]
    for code, _ in EXIT_CODES:
        assert f"| {code} |" in table


@pytest.mark.slow
def test_progress_in_a_log_file_has_no_escape_codes(tmp_path):
    p = _leafgrip("simulate", "--elements", "12")
    assert p.returncode == 0, p.stderr
    assert "\r" not in p.stderr and "\033" not in p.stderr and "stroke ramp" in p.stderr
