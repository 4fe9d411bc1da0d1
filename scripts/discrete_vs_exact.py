"""Print issue 12's cross-check: the discrete grip of every shipped grip (each case at each of its
preloads, the preload named where a case has several) at 80, 160 and 320 elements
(SLSQP allowed 3000 iterations), extrapolated at its observed order where it converges monotonically,
against the exact grip: N_total, contact lengths and drive force, limit / exact - 1 (the table of
docs/validation.md); "order" is the one the extrapolation used (``metrics.extrapolate``: observed on
the three resolutions where it lies in [0.5, 4], else 2). --jobs N: grips at a time (default: the
machine's cores); --elements N N N: the resolutions (default 80 160 320); --case NAME: that case only
(repeatable)."""

import argparse
import sys

from leafgrip.analytic.errors import ParameterError
from leafgrip.validation.benchmarks import DISCRETE_ELEMENTS, discrete_convergence_cases


def _cell(d: dict | None, exact: float, scale: float = 1.0) -> str:
    """A limit as printed: its value (times ``scale``), against ``exact``, and its order."""
    if d is None:
        return "-"
    order = f", order {d['order']:.2f}" if d["order"] is not None else ", finest: not monotone"
    return f"{scale * d['limit']:.6g} ({d['limit'] / exact - 1:+.3%}{order})"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--jobs", type=int, default=None)
    p.add_argument("--elements", type=int, nargs="+", default=list(DISCRETE_ELEMENTS))
    p.add_argument("--case", action="append", default=None)
    args = p.parse_args()
    if args.jobs is not None and args.jobs < 1:
        p.error(f"--jobs must be >= 1, got {args.jobs}")
    try:
        rows = discrete_convergence_cases(elements=args.elements, jobs=args.jobs, cases=args.case)
    except ParameterError as err:
        p.error(str(err))
    levels = "/".join(str(n) for n in args.elements)
    print(
        f"| case | N at {levels} (N) | N limit (N) | contact up / low limit (mm) | drive limit (N) "
        f"| s at {args.elements[-1]} |"
    )
    print("|---|---|---|---|---|---|")
    for r in rows:
        e = r["exact"]
        ns = " / ".join(f"{x['N_total']:.6g}" if "error" not in x else "failed" for x in r["runs"])
        where = f" ({1e3 * r['preload_m']:+.2f} mm)" if r["preloads"] > 1 else ""
        up = _cell(r.get("contact_upper_m"), e["contact_lengths_m"][0], 1e3)
        low = _cell(r.get("contact_lower_m"), e["contact_lengths_m"][1], 1e3)
        print(
            f"| {r['case']}{where} | {ns} | {_cell(r.get('N_total'), e['N_total'])} | {up} / {low} | "
            f"{_cell(r.get('drive_force'), e['drive_force'])} | {r['runs'][-1]['seconds']:.0f} |"
        )
        for x, n in zip(r["runs"], r["elements"]):
            if "error" in x:
                print(f"<!-- {r['case']} at {n} elements: {x['error']} -->", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
