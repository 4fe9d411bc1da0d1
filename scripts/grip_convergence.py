"""Print the default gripper's circle grip (preload -0.005 L) by the analytic grip solver and by the
simulation at 40, 80 and 160 elements: the two independent methods converging on the same numbers."""

import sys

from leafgrip.analytic import bend_lines, fit_ellipse
from leafgrip.analytic.catalogue import default_gripper
from leafgrip.sim.report import grip_convergence


def main() -> int:
    cfg = default_gripper()
    circle = fit_ellipse(*bend_lines(cfg), shape="circle").ellipse
    rows = grip_convergence(cfg, circle, -0.005 * cfg.finger.length)
    print("default gripper, ideal circle, preload -0.005 L (SI units)")
    print(
        f"  {'method':9s} {'elements':>8s} {'N_total (N)':>12s} {'drive (N)':>11s} {'object x (mm)':>14s} "
        f"{'contact up/low (mm)':>21s} {'wall (s)':>9s}"
    )
    for method, runs in rows.items():
        for r in runs:
            cu, cl = (1e3 * c for c in r["contact_lengths"])
            print(
                f"  {method:9s} {r['elements']:8d} {r['normal_force_total']:12.4f} {r['drive_force']:11.4f} "
                f"{1e3 * r['object_x']:14.4f} {cu:10.3f} / {cl:8.3f} {r['wall_s']:9.1f}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
