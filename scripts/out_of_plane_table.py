"""Print the out-of-plane holding force of the exact grip of every shipped case: the planar mu N,
F_z with the twist's feedback (mu N at slip) and its rise, the fixed point's iterations, the
object's z displacement when the last contact slides, the fingers' largest twists, the pull at the
first slip, the number of slip events and the time (the table of docs/validation.md)."""

import sys

from leafgrip.validation.benchmarks import out_of_plane_cases


def main() -> int:
    print(
        "| case | mu N planar (N) | F_z, twist's moment (N) | F_z, and shortening (N) | iterations "
        "| z at slip (um) | twist up/low (mrad) | first slip (N) | events | time (s) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in out_of_plane_cases():
        cells = []
        for key in ("moment", "full"):
            o = r[key]
            if "error" in o:
                cells.append("no fixed point" if "runs away" in o["error"] else "not solved")
            else:
                cells.append(f"{o['force_z']:.4f} ({100 * o['rise']:+.2f}%)")
        for key in ("moment", "full"):
            if "error" in r[key]:
                print(f"<!-- {r['case']} ({key}): {r[key]['error']} -->", file=sys.stderr)
        o = r["full"] if "error" not in r["full"] else r["moment"]
        if "error" in o:
            print(f"| {r['case']} | {r['planar_force_z']:.4f} | {cells[0]} | {cells[1]} | - | - | - | - | - | - |")
            continue
        up, low = (1e3 * t for t in o["max_twist"])
        print(
            f"| {r['case']} | {r['planar_force_z']:.4f} | {cells[0]} | {cells[1]} | "
            f"{r['moment'].get('feedback_iterations', '-')} / {r['full'].get('feedback_iterations', '-')} | "
            f"{1e6 * o['z_slip_m']:.1f} | {up:.1f} / {low:.1f} | {o['first_slip_force_z']:.3f} | {o['events']} | "
            f"{r['moment']['seconds']:.1f} / {r['full']['seconds']:.1f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
