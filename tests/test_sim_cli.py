"""``leafgrip simulate``: the embedded default, an object with a clip, bad input exits non-zero."""

import json

import pytest

from leafgrip.cli import main


def test_simulate_default_prints_the_comparison(capsys):
    assert main(["simulate", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "drive force (N) sim / analytic" in text and "centreline error" in text


@pytest.mark.slow
def test_simulate_object_json_and_clip(tmp_path, capsys):
    (tmp_path / "run.v1").mkdir()
    clip = tmp_path / "run.v1" / "grip.mp4"  # the final frame lands beside the clip, a dotted folder or not
    assert (
        main(
            [
                "simulate",
                "--object",
                "circle",
                "--no-pulls",
                "--elements",
                "20",
                "--json",
                "--quiet",
                "--clip",
                str(clip),
            ]
        )
        == 0
    )
    summary = json.loads(capsys.readouterr().out)
    r = summary["result"]
    assert r["normal_force_total"] > 0 and r["contact_length"] > 0
    assert summary["object"]["shape"] == "circle"
    assert sorted(p.name for p in (tmp_path / "run.v1").iterdir()) == ["grip.mp4", "grip.png"]
    assert [p.name for p in tmp_path.iterdir()] == ["run.v1"]


def test_simulate_bad_input_exits_non_zero(capsys):
    assert main(["simulate", "--quiet", "--density", "-1"]) == 2
    assert "density" in capsys.readouterr().err
    assert main(["simulate", "--quiet", "--model", "clamped-pinned", "--phi0-deg", "10"]) == 2


def test_analytic_subcommands_still_run(tmp_path, capsys):
    assert main(["bend", "--out", "none", "--json"]) == 0
    assert "upper" in json.loads(capsys.readouterr().out)
