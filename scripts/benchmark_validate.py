"""Print the wall time of the default validation study (`leafgrip validate`): median of 3 runs
(`--repeats N`), per case, with the default circle grip timed in the same run as the baseline."""

import argparse
import os
import sys

from leafgrip.validation.benchmarks import validate_study


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeats", type=int, default=3)
    repeats = p.parse_args().repeats
    if repeats < 1:
        p.error(f"--repeats must be >= 1, got {repeats}")
    r = validate_study(repeats)
    print(f"default validation study, {os.cpu_count()} CPUs, median of {len(r['all_study_s'])} runs")
    print(
        f"  baseline: default circle grip + pulls   {r['baseline_grip_s']:8.2f} s; runs "
        + ", ".join(f"{w:.2f}" for w in r["all_baseline_grip_s"])
    )
    print(
        f"  whole study with report                 {r['study_s']:8.1f} s (target <= {r['target_s']:g} s); runs "
        + ", ".join(f"{w:.1f}" for w in r["all_study_s"])
    )
    for name, wall in r["cases_s"].items():
        print(f"    {name:40s} {wall:8.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
