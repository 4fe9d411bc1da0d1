"""Print the cable fingers' speed against the flex fingers' in the same run (issue 17): the default
circle grip at 40 elements, alone and with each pull, median of --repeats runs, each finger model in
its own environment: this Python (mujoco >= 4) runs the flex fingers, --cable-python (mujoco 3.17,
default .venv-cable/bin/python) the cable fingers."""

import argparse
import json
import subprocess
import sys
from pathlib import Path

from leafgrip.sim.benchmarks import finger_models

CODE = (
    "import json; from leafgrip.sim.benchmarks import finger_models; "
    "print(json.dumps(finger_models('cable', {r}, {n})))"
)
CABLE_PYTHON = Path(__file__).resolve().parents[1] / ".venv-cable" / "bin" / "python"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--cable-python", default=str(CABLE_PYTHON))
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--elements", type=int, default=40)
    p.add_argument("--json", action="store_true", help="also print both runs' figures as JSON")
    a = p.parse_args()
    if a.repeats < 1:
        p.error(f"--repeats must be >= 1, got {a.repeats}")
    if not Path(a.cable_python).is_file():
        p.error(f"--cable-python {a.cable_python}: no such interpreter (see docs/cable.md for the environment)")
    flex = finger_models("flex", a.repeats, a.elements)
    done = subprocess.run(
        [a.cable_python, "-c", CODE.format(r=a.repeats, n=a.elements)], capture_output=True, text=True, check=False
    )
    if done.returncode != 0:
        print(done.stderr, file=sys.stderr)
        return 1
    cable = json.loads(done.stdout.strip().splitlines()[-1])
    print(f"default circle grip, {a.elements} elements per finger, median of {a.repeats} runs")
    names = [f"{r['fingers']} (mujoco {r['mujoco']})" for r in (flex, cable)]
    print(f"{'':34s} {names[0]:>22s} {names[1]:>22s}  cable/flex")
    rows = [
        ("grip, wall s", lambda r: r["grip"]["wall_s"]),
        ("z pull, wall s", lambda r: r["pull_z_s"]),
        ("x pull, wall s", lambda r: r["pull_x_s"]),
        ("wall s per simulated s (grip)", lambda r: r["grip"]["wall_per_simulated_s"]),
        ("wall s per simulated s (x pull run)", lambda r: r["grip_x"]["wall_per_simulated_s"]),
        ("N_total, N", lambda r: r["grip"]["normal_force_total"]),
        ("F_z, N", lambda r: r["grip_z"]["holding_force_z"]),
        ("F_x, N", lambda r: r["grip_x"]["pullout_force_x"]),
    ]
    for label, get in rows:
        f, c = get(flex), get(cable)
        print(f"  {label:32s} {f:22.4g} {c:22.4g}  {c / f:9.3f}")
    if a.json:
        print(json.dumps({"flex": flex, "cable": cable}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
