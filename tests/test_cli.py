"""The leafgrip command: parse, solve, plot headless, print; bad input exits non-zero and writes nothing."""

import json
import os
import subprocess
import sys

import pytest

from leafgrip.analytic import Finger, GripperConfig, bend_lines
from leafgrip.cli import main


def test_bend_default_plots_and_prints(tmp_path, capsys):
    out = tmp_path / "bend.png"
    assert (
        main(
            [
                "bend",
                "--model",
                "clamped-clamped",
                "--y0-L",
                "0.1",
                "--phi0-deg",
                "23",
                "--stroke-L",
                "0.15",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "max deflection from chord" in text and "phi0 = 23 deg" in text
    assert not [p for p in tmp_path.iterdir() if p.name != "bend.png"]  # no temporary files left


def test_bend_json_matches_the_library(capsys):
    assert (
        main(
            [
                "bend",
                "--model",
                "clamped-pinned",
                "--y0-L",
                "0.1",
                "--stroke-L",
                "0.2",
                "--reinforce",
                "0.3:0.6:10",
                "--out",
                "none",
                "--json",
            ]
        )
        == 0
    )
    summary = json.loads(capsys.readouterr().out)
    from leafgrip.analytic import Reinforcement

    cfg = GripperConfig("clamped-pinned", 0.1, 0.2, Finger(1.0, 1.0, (Reinforcement(0.3, 0.6, 10.0),)))
    upper, lower = bend_lines(cfg)
    assert summary["upper"]["max_deflection"] == pytest.approx(upper.max_deflection, rel=1e-12)
    assert summary["lower"]["drive_force"] == pytest.approx(lower.drive_force.tolist(), rel=1e-12)
    assert summary["config"]["phi0_deg"] is None


def test_bend_strip_in_si_units_reports_stress(capsys):
    """100 x 10 x 0.3 mm spring steel at d = 0.15 L: peak bending stress E t kappa / 2 is printed."""
    assert (
        main(
            [
                "bend",
                "--strip",
                "0.01",
                "0.0003",
                "210e9",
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
        == 0
    )
    summary = json.loads(capsys.readouterr().out)
    stress = summary["upper"]["peak_bending_stress"]
    assert 0.5e9 < stress < 5e9  # MODEL/issue: about 1.5 GPa at d = 0.15 L for this strip


@pytest.mark.parametrize(
    "args, parameter",
    [
        (["--stroke-L", "1.5"], "stroke-L"),
        (["--y0-L", "0.5", "--stroke-L", "0.01"], "stroke-L"),
        (["--length", "-1"], "length"),
        (["--model", "clamped-pinned", "--phi0-deg", "10"], "phi0-deg"),
    ],
)
def test_bad_input_exits_2_and_names_the_parameter(tmp_path, capsys, args, parameter):
    out = tmp_path / "bend.png"
    assert main(["bend", *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"--{parameter} = " in err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_bad_reinforcement_is_an_argument_error(capsys):
    with pytest.raises(SystemExit) as info:
        main(["bend", "--reinforce", "0.5:0.4:2"])
    assert info.value.code == 2
    assert "Reinforcement.end" in capsys.readouterr().err


def test_plot_to_missing_folder_is_a_named_error(tmp_path, capsys):
    assert main(["bend", "--out", str(tmp_path / "no" / "such" / "bend.png")]) == 2
    assert "out = " in capsys.readouterr().err


def test_runs_as_a_module_headless(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "MPLBACKEND", "WAYLAND_DISPLAY")}
    r = subprocess.run(
        [sys.executable, "-m", "leafgrip", "bend", "--arrangement", "transposed", "--out", str(tmp_path / "t.png")],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "t.png").stat().st_size > 10_000


def test_fit_prints_json_and_plots(tmp_path, capsys):
    out = tmp_path / "fit.png"
    assert (
        main(
            [
                "fit",
                "--shape",
                "circle",
                "--model",
                "clamped-pinned",
                "--y0-L",
                "0.1",
                "--stroke-L",
                "0.15",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    summary = json.loads(capsys.readouterr().out)
    fit = summary["fit"]
    assert fit["shape"] == "circle" and fit["semi_axes"][0] == fit["semi_axes"][1]
    assert fit["min_clearance"] >= -1e-6 and fit["contact_length"] > 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    assert main(["fit", "--shape", "ellipse", "--thickness", "-0.1", "--out", "none"]) == 2
    assert "thickness = " in capsys.readouterr().err


def test_fit_rectangle_from_the_command_line(capsys):
    args = ["fit", "--shape", "rectangle", "--y0-L", "0", "--phi0-deg", "0", "--stroke-L", "0.1", "--out", "none"]
    for seg in ("0.1:0.3:1e6", "0.4:0.6:1e6", "0.7:0.9:1e6"):
        args += ["--reinforce", seg]
    assert main(args) == 0
    fit = json.loads(capsys.readouterr().out)["fit"]
    assert fit["shape"] == "rectangle" and len(fit["corners"]) == 4 and fit["contact_length"] > 0.3
    assert main(["fit", "--shape", "rectangle", "--method", "thesis", "--out", "none"]) == 2
    assert "method = " in capsys.readouterr().err


@pytest.mark.parametrize("command", [[], ["bend"], ["fit"], ["simulate"], ["validate"]])
def test_every_command_says_its_version(capsys, command):
    from leafgrip import __version__

    with pytest.raises(SystemExit) as stop:
        main([*command, "--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"leafgrip {__version__}"


def test_errors_name_the_option_typed_and_the_unit_of_lengths(capsys):
    assert main(["simulate", "--stroke-L", "1.5", "--no-pulls", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--stroke-L = 1.5 is invalid" in err and "(lengths in L)" in err
    assert main(["simulate", "--length", "0", "--no-pulls", "--quiet"]) == 2
    assert "--length = 0.0 is invalid" in (err := capsys.readouterr().err) and "(lengths in m)" in err
    assert main(["bend", "--stroke-L", "3", "--out", "none"]) == 2
    assert "--stroke-L = 3.0" in capsys.readouterr().err


@pytest.mark.parametrize(
    "command, old, value, new",
    [
        (["bend", "--out", "none"], "--stroke", "0.15", "--stroke-L 0.15"),
        (["bend", "--out", "none", "--length", "0.1", "--strip", "0.01", "3e-4", "2e11"], "--y0", "0.01", "--y0-L 0.1"),
        (["fit", "--out", "none"], "--phi0", "20", "--phi0-deg 20"),
        (["simulate", "--quiet", "--no-pulls"], "--stroke", "0.015", "--stroke-L 0.15"),
        (["simulate", "--quiet", "--object", "circle"], "--preload", "-0.0005", "--preload-L -0.005"),
    ],
)
def test_the_old_spellings_are_refused_with_the_new_one_and_its_value(capsys, command, old, value, new):
    """The options renamed in 0.3 (their unit in the name) stay defined to be refused: an
    abbreviation of the new name would read the old number in the other unit."""
    assert main([*command, old, value]) == 2
    err = capsys.readouterr().err
    assert f"{old} = " in err and f"given as {new.split()[0]}" in err and new in err and "renamed" in err


def test_the_geometry_takes_fractions_of_L_whatever_the_length(capsys):
    """--y0-L and --stroke-L are fractions of --length: the SI strip's bend line is the
    nondimensional one scaled by L."""
    assert main(["bend", "--out", "none", "--json"]) == 0
    unit = json.loads(capsys.readouterr().out)
    args = ["bend", "--out", "none", "--json", "--length", "0.1", "--strip", "0.01", "3e-4", "2e11"]
    assert main(args) == 0
    si = json.loads(capsys.readouterr().out)
    assert si["config"]["stroke"] == pytest.approx(0.015) and si["config"]["stroke_L"] == pytest.approx(0.15)
    assert si["upper"]["max_deflection"] == pytest.approx(0.1 * unit["upper"]["max_deflection"], rel=1e-9)


def test_element_is_the_catalogue_s_segments(capsys):
    from leafgrip.analytic.catalogue import element

    segments = [f"{r.start}:{r.end}:{r.factor}" for r in element("D")]
    assert main(["bend", "--element", "D", "--json", "--out", "none"]) == 0
    by_element = json.loads(capsys.readouterr().out)
    assert main(["bend", *[a for seg in segments for a in ("--reinforce", seg)], "--json", "--out", "none"]) == 0
    assert json.loads(capsys.readouterr().out) == by_element
    assert main(["bend", "--element", "D", "--reinforce", "0.1:0.2:3", "--out", "none"]) == 2
    assert "--element = 'D'" in capsys.readouterr().err
