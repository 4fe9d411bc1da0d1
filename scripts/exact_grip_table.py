"""Print the exact grip of every case of the shipped studies (the table of docs/validation.md):
contacts per finger, N_total, contact lengths, drive force, the object's pose and the median wall
time of --repeats cold solves (default 3)."""

import argparse
import sys

from leafgrip.validation.benchmarks import exact_grip_cases


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeats", type=int, default=3)
    repeats = p.parse_args().repeats
    if repeats < 1:
        p.error(f"--repeats must be >= 1, got {repeats}")
    print(f"median of {repeats} cold solves per grip")
    print(
        "| case | preload | contacts per finger | N_total (N) | contact up/low (mm) | drive (N) "
        "| object x (mm), angle | ms |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for r in exact_grip_cases(repeats):
        kinds = " / ".join(", ".join(k) or "none" for k in r["contacts"])
        up, low = (1e3 * c for c in r["contact_lengths_m"])
        x, _, angle = r["object_pose"]
        turned = f", turned {angle:.3f} rad" if abs(angle) > 1e-9 else ""
        unstable = " (unstable)" if not r["stable"] else ""
        print(
            f"| {r['case']} ({r['pose']}) | {1e3 * r['preload_m']:+.2f} mm | {kinds} | {r['N_total']:.6g}{unstable} | "
            f"{up:.6g} / {low:.6g} | {r['drive_force']:.6g} | {1e3 * x:.6g}{turned} | {1e3 * r['seconds']:.0f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
