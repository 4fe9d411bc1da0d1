"""Print the fingers' z displacement during MuJoCo's z pull of a shipped case at several
resolutions against the analytic out-of-plane response at full slip (the table of
docs/validation.md): python scripts/out_of_plane_profile.py [--rate N_PER_S] [--time-limit S]
[--twist-only] [case] [elements ...]. --twist-only: the analytic feedback without the fingers'
shortened projection (for a grip whose full feedback has no fixed point)."""

import argparse
import sys

from leafgrip.analytic.errors import ParameterError
from leafgrip.validation.benchmarks import out_of_plane_profiles


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--rate", type=float, default=None, help="the z pull's force ramp, N/s (default: the pull's)")
    parser.add_argument("--time-limit", type=float, default=None, help="s the z pull may take")
    parser.add_argument("--twist-only", action="store_true", help="feed back the twist's moment alone")
    parser.add_argument("case", nargs="?", default="model1-y0.1-circle")
    parser.add_argument("elements", nargs="*", type=int)
    args = parser.parse_args(argv)
    try:
        r = out_of_plane_profiles(
            args.case,
            tuple(args.elements) or (40, 80, 160),
            pull_z_rate=args.rate,
            pull_z_time_limit=args.time_limit,
            shortening=not args.twist_only,
        )
    except ParameterError as err:
        parser.error(str(err))
    rate = "the default z rate" if r["pull_z_rate"] is None else f"z rate {r['pull_z_rate']:g} N/s"
    fed = "the twist's moment" if not r["shortening"] else "the twist's moment and the shortening"
    print(
        f"{r['case']} ({rate}): analytic F_z {r['force_z_analytic']:.4f} N ({fed} fed back; planar mu N "
        f"{r['force_z_planar']:.4f} N), object z at full slip {1e6 * r['z_slip']:.1f} um"
    )
    print(
        "| elements | finger | s of peak (mm) | z sim (um) | z analytic (um) | sim / analytic "
        "| profile error | twist sim / analytic (mrad, at s mm) | twist profile error | F_z sim (N) "
        "| F_z sim / mu N sim | time (s) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for row in r["rows"]:
        for name, f in zip(("upper", "lower"), row["fingers"]):
            twist = error = "-"
            if "twist_error" in f:
                twist = (
                    f"{1e3 * f['twist_simulated']:.2f} / {1e3 * f['twist_analytic']:.2f} "
                    f"({1e3 * f['twist_s_peak']:.1f})"
                )
                error = f"{100 * f['twist_error']:.1f}%"
            print(
                f"| {row['elements']} | {name} | {1e3 * f['s_peak']:.1f} | {1e6 * f['simulated']:.1f} | "
                f"{1e6 * f['analytic']:.1f} | {f['simulated'] / f['analytic']:.3f} | {100 * f['error']:.1f}% | "
                f"{twist} | {error} | {row['force_z']:.4f} ({row['outcome']}) | "
                f"{row['force_z'] / (r['mu'] * row['normal_force']):.3f} | {row['seconds']:.0f} |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
