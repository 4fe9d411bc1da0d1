"""Print issue 15's sweep figure: 1000 bend-line + fit evaluations through ``leafgrip.sweep`` with
1 and 2 jobs (median of 3 runs each, interleaved; 1 job is the baseline of the same run)."""

import argparse
import sys

from leafgrip.analytic.benchmarks import PARALLEL_FIT_TASKS, machine, parallel_fit_benchmark


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--tasks", type=int, default=PARALLEL_FIT_TASKS)
    args = p.parse_args()
    if args.repeats < 1 or args.tasks < 1:
        p.error("--repeats and --tasks must be >= 1")
    r = parallel_fit_benchmark(args.tasks, repeats=args.repeats)
    print(
        f"{r['tasks']} bend-line + fit evaluations through leafgrip.sweep, {machine()['cpus']} CPUs, "
        f"median of {args.repeats}"
    )
    for j, wall in r["seconds"].items():
        runs = ", ".join(f"{w:.2f}" for w in r["runs"][j])
        print(f"  jobs {j}: {wall:7.2f} s  speed-up {r['speedup'][j]:.2f} x  (runs {runs})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
