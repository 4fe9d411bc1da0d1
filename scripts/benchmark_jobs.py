"""Print issue 15's --jobs figure: the default study's quick look (`--full`: the whole study) with
1 and 2 worker processes, interleaved, median of 3 (`--repeats N`); 1 job is the baseline of the
same run."""

import argparse
import os
import sys

from leafgrip.validation.benchmarks import study_jobs


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--full", action="store_true", help="the whole default study, not its quick look")
    args = p.parse_args()
    if args.repeats < 1:
        p.error(f"--repeats must be >= 1, got {args.repeats}")
    r = study_jobs(args.repeats, quick=not args.full)
    what = "quick look" if r["quick"] else "whole study"
    print(f"default study, {what} ({r['runs_per_study']} runs), {os.cpu_count()} CPUs, median of {args.repeats}")
    for j, wall in r["seconds"].items():
        runs = ", ".join(f"{w:.1f}" for w in r["all_seconds"][j])
        print(f"  --jobs {j}: {wall:7.1f} s  {r['ratio'][j]:.2f} of --jobs 1  (runs {runs})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
