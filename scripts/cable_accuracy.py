"""Print the cable fingers' accuracy (run under mujoco 3.17, docs/cable.md): the load condition's
centreline error against the analytic bend line over 10-160 segments with its observed orders, and
the default circle's grip at 40 and 80 segments against the flex fingers' (tests/data/flex_reference.json)
and the exact grip."""

import json
import sys
from pathlib import Path

from leafgrip.sim.benchmarks import cable_accuracy

FLEX = Path(__file__).resolve().parents[1] / "tests" / "data" / "flex_reference.json"


def main() -> int:
    r = cable_accuracy()
    flex = json.loads(FLEX.read_text())
    print("load condition (Model 2, y0 = 0.05 L, d = 0.2 L, phi0 = 17 deg; dt = 4 ms)")
    for (n, v), order in zip(r["load"].items(), [None, *r["orders"]]):
        step = "" if order is None else f"   order {order:.3f}"
        print(f"  {n:4d} segments  error {v['error_L']:.4e} L  ({v['wall_s']:.1f} s){step}")
    e = r["exact"]
    print(
        f"default circle grip, preload -0.5 mm (exact grip: N {e['normal_force_total']:.5f} N, contact "
        f"{1e3 * e['contact_lengths'][0]:.4f} mm)"
    )
    for n, g in r["grip"].items():
        f = flex[f"default-circle-{n}"]
        c = g["contact_lengths"][0]
        print(
            f"  {n:4d} segments  N {g['normal_force_total']:.5f} N (flex {f['normal_force_total']:.5f}: "
            f"{g['normal_force_total'] / f['normal_force_total'] - 1:+.2%}, exact "
            f"{g['normal_force_total'] / e['normal_force_total'] - 1:+.2%})  contact {1e3 * c:.4f} mm (flex "
            f"{c / f['contact_length_upper'] - 1:+.2%}, exact {c / e['contact_lengths'][0] - 1:+.2%})  "
            f"({g['wall_s']:.1f} s)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
