"""Print the simulation's speed: wall time and real-time factor (median of 3 runs), analytic baseline."""

import json
import os
import sys

from leafgrip.sim.benchmarks import run_all


def main() -> int:
    r = run_all()
    print(f"default gripper (analytic.catalogue), {r['elements']} elements per finger, {os.cpu_count()} CPUs")
    print(f"  analytic load condition (baseline)   {r['analytic_load_s'] * 1e3:9.1f} ms")
    for name, label in (("load", "load condition"), ("grip", "circle grip + z and x pulls")):
        f = r[name]
        print(
            f"  {label:36s} {f['wall_s']:9.2f} s wall (target <= {r['targets_s'][name]:g} s), "
            f"{f['simulated_s']:.2f} s simulated in {f['steps']} steps, real-time factor "
            f"{f['real_time_factor']:.2f}; runs {', '.join(f'{w:.2f}' for w in f['all_wall_s'])} s"
        )
    if "--json" in sys.argv[1:]:
        print(json.dumps(r, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
