"""Print the speed benchmarks of leafgrip (median of several runs, baselines measured in the same run)."""

import json
import sys

from leafgrip.analytic.benchmarks import run_all


def main() -> int:
    r = run_all()
    m = r["machine"]
    print(f"machine: {m['cpus']} CPUs, {m['processor']}, Python {m['python']}, numpy {m['numpy']}, scipy {m['scipy']}")
    c = r["cold_solve"]
    print(f"\ncold solve, {c['problem']}")
    print(
        f"  spectral, tol 1e-8, empty caches   {c['spectral_cold_s'] * 1e3:8.3f} ms   "
        f"error {c['spectral_error_L']:.1e} L, {c['spectral_nodes']} nodes, {c['spectral_newton_iterations']} Newton"
    )
    print(f"  spectral, tol 1e-8, grid cached    {c['spectral_cached_grid_s'] * 1e3:8.3f} ms")
    print(
        f"  scipy solve_bvp, tol 1e-10         {c['solve_bvp_s'] * 1e3:8.3f} ms   "
        f"error {c['solve_bvp_error_L']:.1e} L, {c['solve_bvp_nodes']} mesh nodes"
    )
    print(f"  speed-up (cold vs solve_bvp)       {c['speedup_vs_solve_bvp']:8.0f} x")
    print("\nwarm-started stroke sweeps (bend_lines of both fingers per stroke)")
    for name, s in r["sweep"].items():
        print(
            f"  {name:58s} {s['strokes']} strokes  {s['seconds'] * 1e3:8.1f} ms   max residual {s['max_residual']:.1e}"
        )
    print("\nideal-object fits on the thesis cases (median of 5 runs per case, then over the cases)")
    for name, f in r["fit"].items():
        print(
            f"  {name:32s} {f['cases']} cases: median {f['median_s'] * 1e3:7.1f} ms, slowest {f['max_s'] * 1e3:7.1f} ms"
        )
    e = r["exact_grip"]
    print(f"\nexact grip, {e['problem']} (median of {e['repeats']}; the discrete baseline one run)")
    print(f"  first exact grip in this process       {e['first_solve_s'] * 1e3:9.1f} ms   (loads the compiled kernels)")
    for row in e["rows"]:
        print(
            f"  {row['method']:34s} {row['seconds'] * 1e3:9.1f} ms   N_total {row['N_total']:.8f}  "
            f"({row['N_error_rel']:+.1e} against the construction)"
        )
    for name, x in e["speedup_vs_discrete_160"].items():
        print(f"  speed-up of the {name} over the discrete 160-element grip: {x:.1f} x")
    if "--json" in sys.argv[1:]:
        print(json.dumps(r, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
