"""Print the out-of-plane holding force (first order) of the exact grip of every shipped case: F_z,
the object's z displacement when the last contact slides, the fingers' largest twists, the pull at
the first slip and the number of slip events (the table of docs/validation.md)."""

import sys

from leafgrip.validation.benchmarks import out_of_plane_cases


def main() -> int:
    print("| case | F_z (N) | z at slip (um) | twist up/low (mrad) | first slip (N) | events |")
    print("|---|---|---|---|---|---|")
    for r in out_of_plane_cases():
        up, low = (1e3 * t for t in r["max_twist"])
        print(
            f"| {r['case']} | {r['force_z']:.4f} | {1e6 * r['z_slip_m']:.1f} | {up:.1f} / {low:.1f} | "
            f"{r['first_slip_force_z']:.3f} | {r['events']} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
