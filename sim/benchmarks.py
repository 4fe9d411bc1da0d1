"""Speed of the simulation (figures printed by scripts/benchmark_sim.py): wall time and real-time
factor of the default gripper's load condition and of a full grip with both pull tests, the median
of several runs; the analytic solution of the same load condition is timed in the same run as the
baseline. Targets (issue 4): load condition <= 10 s, full grip <= 30 s on the 2-core machine.
The whole validation study's benchmark is ``leafgrip.validation.benchmarks``."""

from __future__ import annotations

import time

import numpy as np

from ..analytic.catalogue import default_gripper
from ..analytic.gripper import bend_lines
from .protocol import simulate_grip
from .report import ideal_object
from .settings import SimSettings

LOAD_TARGET_S = 10.0
GRIP_TARGET_S = 30.0


def _runs(fn, repeats):
    walls, results = [], []
    for _ in range(repeats):
        t = time.perf_counter()
        results.append(fn())
        walls.append(time.perf_counter() - t)
    return walls, results


def _figures(walls, results) -> dict:
    k = int(np.argsort(walls)[len(walls) // 2])
    r = results[k]
    d = r.diagnostics
    return {
        "wall_s": float(np.median(walls)),
        "all_wall_s": [float(w) for w in walls],
        "simulated_s": d["simulated_time"],
        "steps": d["steps"],
        "stepping_wall_s": d["wall_time"],
        "real_time_factor": d["real_time_factor"],
    }


def run_all(repeats: int = 3, elements: int = 40) -> dict:
    cfg = default_gripper()
    settings = SimSettings(elements=elements)
    walls, _ = _runs(lambda: bend_lines(cfg), 5)
    out = {"elements": elements, "analytic_load_s": float(np.median(walls))}
    walls, results = _runs(lambda: simulate_grip(cfg, settings=settings), repeats)
    out["load"] = _figures(walls, results)
    obj, _ = ideal_object(cfg, "circle")
    L = cfg.finger.length
    walls, results = _runs(lambda: simulate_grip(cfg, obj, settings, preload=-0.005 * L), repeats)
    out["grip"] = _figures(walls, results)
    out["grip"]["normal_force_total"] = results[0].normal_force_total
    out["targets_s"] = {"load": LOAD_TARGET_S, "grip": GRIP_TARGET_S}
    return out


def finger_models(fingers: str = "flex", repeats: int = 3, elements: int = 40) -> dict:
    """Speed of one finger model (``SimSettings.fingers``) on the default circle grip (preload
    -0.005 L): the grip alone, the grip with the z pull and with the x pull, each the median of
    ``repeats`` runs; a pull's time is its run's less the grip's. Wall seconds per simulated second
    from the stepping alone. The other finger model needs another MuJoCo (``sim.cable``), so
    scripts/benchmark_cable.py runs this in both environments, one after the other."""
    import mujoco

    cfg = default_gripper()
    obj, _ = ideal_object(cfg, "circle")
    settings = SimSettings(elements=elements, fingers=fingers)
    L = cfg.finger.length
    out: dict = {"fingers": fingers, "elements": elements, "mujoco": mujoco.__version__, "repeats": repeats}
    for name, pulls in (("grip", False), ("grip_z", {"z"}), ("grip_x", {"x"})):
        walls, results = _runs(lambda: simulate_grip(cfg, obj, settings, preload=-0.005 * L, pulls=pulls), repeats)
        f = _figures(walls, results)
        f["wall_per_simulated_s"] = f["stepping_wall_s"] / f["simulated_s"]
        r = results[0]
        f["normal_force_total"] = r.normal_force_total
        f["holding_force_z"] = r.holding_force_z
        f["pullout_force_x"] = r.pullout_force_x
        out[name] = f
    out["pull_z_s"] = out["grip_z"]["wall_s"] - out["grip"]["wall_s"]
    out["pull_x_s"] = out["grip_x"]["wall_s"] - out["grip"]["wall_s"]
    return out


def cable_accuracy(load_elements=(10, 20, 40, 80, 160), grip_elements=(40, 80)) -> dict:
    """The cable fingers' accuracy (mujoco 3.17): the load condition of tests/test_cable.py's
    gripper (Model 2, y0 = 0.05 L, d = 0.2 L, phi0 = 17 deg, dt = 4 ms) against the analytic bend
    line at each of ``load_elements`` (largest centreline error in L, observed orders), and the
    default circle's grip (preload -0.005 L, pulls off) at each of ``grip_elements``: N_total and
    contact lengths, with the exact grip's."""
    import math

    from ..analytic.catalogue import default_finger
    from ..analytic.grip import solve_grip
    from ..analytic.gripper import GripperConfig
    from .report import centerline_error

    L = 0.1
    cfg = GripperConfig("clamped-clamped", 0.05 * L, 0.2 * L, default_finger(), phi0=math.radians(17.0))
    upper, lower = bend_lines(cfg)
    load = {}
    for n in load_elements:
        t = time.perf_counter()
        r = simulate_grip(cfg, settings=SimSettings(elements=n, fingers="cable", timestep=4e-3))
        load[n] = {"error_L": max(centerline_error(r, upper, lower)) / L, "wall_s": time.perf_counter() - t}
    ns = sorted(load)
    orders = [math.log2(load[a]["error_L"] / load[b]["error_L"]) for a, b in zip(ns, ns[1:])]
    grip_cfg = default_gripper()
    obj, _ = ideal_object(grip_cfg, "circle")
    preload = -0.005 * grip_cfg.finger.length
    exact = solve_grip(grip_cfg, obj.shape, preload, obj.friction)
    grips = {}
    for n in grip_elements:
        t = time.perf_counter()
        r = simulate_grip(grip_cfg, obj, SimSettings(elements=n, fingers="cable"), preload=preload, pulls=False)
        grips[n] = {
            "normal_force_total": r.normal_force_total,
            "contact_lengths": [float(c) for c in r.contact_lengths],
            "wall_s": time.perf_counter() - t,
        }
    return {
        "load": load,
        "orders": orders,
        "grip": grips,
        "exact": {"normal_force_total": exact.normal_force_total, "contact_lengths": list(exact.contact_lengths)},
    }
