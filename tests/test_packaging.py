"""Packaging: one import namespace, leafgrip, from the top-level folders; models/ and the shipped
studies as package data; a wheel and an editable install both find them; the analytic
subcommands run where MuJoCo is missing."""

import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CHECK = (
    "import leafgrip, leafgrip.sim.model as m; from leafgrip.analytic.catalogue import default_gripper; "
    "p = m.scene_path(); assert str(p).startswith(%r), p; "
    "g = m.build_model(default_gripper()); print(p, g.model.nbody); "
    "from leafgrip.validation.study import load_study; "
    "assert load_study().cases and load_study('model2-y0-circle').cases; "
    "import leafgrip.cli; print(leafgrip.__file__)"
)


def _deps_path(tmp_path: Path) -> str:
    """A folder with this interpreter's site-packages (numpy, scipy, mujoco) but not its own leafgrip
    install, for an install under test that has only leafgrip."""
    deps = tmp_path / "deps"
    deps.mkdir()
    for entry in Path(sysconfig.get_paths()["purelib"]).iterdir():
        if not entry.name.startswith(("leafgrip", "__editable__")):
            (deps / entry.name).symlink_to(entry)
    return str(deps)


@pytest.mark.slow
def test_wheel_holds_one_namespace_and_finds_the_models(tmp_path):
    wheel_dir = tmp_path / "wheel"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheel_dir), str(ROOT)], check=True
    )
    wheel = next(wheel_dir.glob("leafgrip-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    assert "leafgrip/sim/models/scene.xml" in names and "leafgrip/sim/models/leafgrip.xml" in names
    assert "leafgrip/validation/studies/default.toml" in names
    assert "leafgrip/validation/studies/model2-y0-circle.toml" in names
    assert "leafgrip/validation/studies/model1-converged-z.toml" in names
    assert {"leafgrip/analytic/rod.py", "leafgrip/cli.py", "leafgrip/validation/run.py"} <= set(names)
    tops = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert tops == {"leafgrip"}, tops  # nothing else lands at the top of site-packages
    site = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(site), str(wheel)], check=True
    )
    env = dict(os.environ, PYTHONPATH=f"{site}{os.pathsep}{_deps_path(tmp_path)}")
    out = subprocess.run(
        [sys.executable, "-c", CHECK % str(site)], cwd=tmp_path, env=env, check=True, capture_output=True, text=True
    )
    assert "scene.xml" in out.stdout and str(site) in out.stdout


@pytest.mark.slow
def test_editable_install_maps_the_folders(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    purelib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", purelib, "--editable", str(ROOT)],
        check=True,
        cwd=tmp_path,
    )
    env = dict(os.environ, PYTHONPATH=_deps_path(tmp_path))  # the editable finder, not another install
    out = subprocess.run(
        [str(python), "-c", CHECK % str(ROOT)], cwd=tmp_path, env=env, check=True, capture_output=True, text=True
    )
    assert str(ROOT / "leafgrip") in out.stdout


def test_bend_and_fit_run_without_mujoco(tmp_path):
    code = (
        "import sys; sys.modules['mujoco'] = None; from leafgrip.cli import main; "
        "codes = [main(['bend', '--out', 'b.png']), main(['fit', '--shape', 'circle', '--out', 'none'])]; "
        "assert 'mujoco' not in sys.modules or sys.modules['mujoco'] is None; print(codes); "
        "sys.exit(max(codes) or main(['simulate', '--quiet']))"
    )
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert "[0, 0]" in p.stdout, p.stderr
    assert (tmp_path / "b.png").stat().st_size > 0
    # the simulation says what is missing instead of a traceback: an environment problem
    assert p.returncode == 5 and "leafgrip: environment problem: mujoco" in p.stderr and "Traceback" not in p.stderr
