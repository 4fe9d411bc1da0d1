"""The design search's speed (issue 16): one objective evaluation (object 2 placed, its exact grip,
the requirements) of designs sampled from the shipped circle-60mm space, median over --samples
evaluations, against the exact grip alone of the same designs (the baseline, in the same run);
then, with --search, the whole search of circle-60mm with 1 worker and with 2 (no MuJoCo)."""

import argparse
import sys

from leafgrip.design.benchmarks import evaluation_benchmark, search_benchmark


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--samples", type=int, default=40)
    p.add_argument("--search", action="store_true", help="also time the whole circle-60mm search, 1 and 2 workers")
    args = p.parse_args()
    if args.samples < 3:
        p.error(f"--samples must be >= 3, got {args.samples}")
    r = evaluation_benchmark(args.samples)
    print(
        f"objective evaluations of circle-60mm designs ({r['samples']} sampled designs, {r['feasible']} feasible, "
        f"{r['graded']} reaching the grip)"
    )
    print(f"  exact grip alone (baseline)   median {1e3 * r['grip_median_s']:7.1f} ms")
    print(
        f"  whole evaluation              median {1e3 * r['evaluation_median_s']:7.1f} ms   "
        f"{1.0 / r['evaluation_median_s']:.1f} per second per core (issue 16's target: >= 50)"
    )
    if args.search:
        for row in search_benchmark():
            print(
                f"  circle-60mm search, {row['jobs']} worker(s): {row['seconds']:6.1f} s, {row['evaluations']} "
                f"evaluations, {row['rate']:.1f} per second per worker, best contact "
                f"{1e3 * row['contact_length']:.3f} mm"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
