"""Print the out-of-plane holding force of the exact grip of every shipped case: the planar mu N,
F_z with the twist's feedback (mu N at slip) and its rise, the fixed point's iterations, the
object's z displacement when the last contact slides, the fingers' largest twists, the pull at the
first slip, the number of slip events and the time (the table of docs/validation.md)."""

import sys

from leafgrip.validation.benchmarks import out_of_plane_cases


def main() -> int:
    print(
        "| case | mu N planar (N) | F_z (N) | rise | iterations | z at slip (um) | twist up/low (mrad) "
        "| first slip (N) | events | time (s) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in out_of_plane_cases():
        up, low = (1e3 * t for t in r["max_twist"])
        print(
            f"| {r['case']} | {r['planar_force_z']:.4f} | {r['force_z']:.4f} | {100 * r['rise']:+.2f}% | "
            f"{r['feedback_iterations']} | {1e6 * r['z_slip_m']:.1f} | {up:.1f} / {low:.1f} | "
            f"{r['first_slip_force_z']:.3f} | {r['events']} | {r['seconds']:.1f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
