"""models/ and the shipped studies ship as package data: a plain (non-editable) wheel install finds and compiles it."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_wheel_install_finds_the_models(tmp_path):
    wheel_dir = tmp_path / "wheel"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q",
                    "-w", str(wheel_dir), str(ROOT)], check=True)
    wheel = next(wheel_dir.glob("leafgrip-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    assert "sim/models/scene.xml" in names and "sim/models/leafgrip.xml" in names
    assert "sim/studies/default.toml" in names and "sim/studies/model2-y0-circle.toml" in names
    assert not any(n.startswith(("tests/", "scripts/")) for n in names)
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(site), str(wheel)],
                   check=True)
    code = ("import sim, sim.model as m; from sim.defaults import default_gripper; "
            "p = m.scene_path(); assert str(p).startswith(%r), p; "
            "g = m.build_model(default_gripper()); print(p, g.model.nbody); "
            "from sim.study import load_study; assert load_study().cases and load_study('model2-y0-circle').cases"
            % str(site))
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, check=True,
                         capture_output=True, text=True)
    assert "scene.xml" in out.stdout
