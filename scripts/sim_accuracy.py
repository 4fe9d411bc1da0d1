"""Print the simulated load condition's accuracy against the analytic bend lines: the test matrix at
40 elements (largest centreline error and drive force difference) and the convergence studies."""

import sys

import numpy as np

from leafgrip.sim.report import accuracy_table


def main() -> int:
    rows, studies = accuracy_table()
    worst_shape = max(rows, key=lambda r: r["shape_L"])
    worst_force = max(rows, key=lambda r: abs(r["force_rel"]))
    for r in rows:
        print(f"  {r['case']:48s} centreline {r['shape_L']:.2e} L   drive force {100 * r['force_rel']:+.3f}%")
    print(f"largest centreline error {worst_shape['shape_L']:.2e} L ({worst_shape['case']})")
    print(f"largest drive force difference {100 * worst_force['force_rel']:+.3f}% ({worst_force['case']})")
    for name, s in studies.items():
        orders = np.log2(np.array(s["shape_L"][:-1]) / np.array(s["shape_L"][1:]))
        print(f"convergence, {name}: elements {s['elements']}")
        print(
            "  centreline "
            + ", ".join(f"{e:.2e}" for e in s["shape_L"])
            + " L; orders "
            + ", ".join(f"{o:.2f}" for o in orders)
        )
        print("  drive force " + ", ".join(f"{100 * f:+.3f}%" for f in s["force_rel"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
