"""Golden numbers: a small, fast matrix of analytic and simulated results whose drift the tests
catch (tests/data/golden.json; ``python scripts/regenerate_golden.py`` rewrites it and says what
changed)."""

from __future__ import annotations

import math

from ..analytic.catalogue import default_finger
from ..analytic.fit import fit_ellipse
from ..analytic.grip import GripSettings, solve_grip
from ..analytic.gripper import GripperConfig, bend_lines
from ..sim.objects import GraspObject
from ..sim.protocol import simulate_grip
from ..sim.settings import SimSettings

L = 0.1


def _cases():
    yield (
        "model2-y0.1-23deg",
        GripperConfig("clamped-clamped", 0.1 * L, 0.15 * L, default_finger(), phi0=math.radians(23)),
    )
    yield "model1-y0.1", GripperConfig("clamped-pinned", 0.1 * L, 0.15 * L, default_finger())


def golden_numbers() -> dict:
    """Per case: the load condition's drive force and deflection (analytic and simulated at 20
    elements), the ideal circle, and its grip at preload -0.005 L (analytic at 40 elements,
    simulated at 20)."""
    out = {}
    for name, cfg in _cases():
        upper, lower = bend_lines(cfg)
        load = simulate_grip(cfg, settings=SimSettings(elements=20))
        circle = fit_ellipse(upper, lower, shape="circle").ellipse
        grip = solve_grip(cfg, circle, -0.005 * L, settings=GripSettings(elements=40), method="discrete")
        sim = simulate_grip(cfg, GraspObject(circle), SimSettings(elements=20), preload=-0.005 * L, pulls=False)
        out[name] = {
            "analytic_drive_force_x": float(upper.drive_force[0] + lower.drive_force[0]),
            "analytic_max_deflection": float(upper.max_deflection),
            "sim_load_drive_force": load.drive_force,
            "circle_radius": float(circle.semi_axes[0]),
            "circle_x": float(circle.center[0]),
            "analytic_grip_normal_force": grip.normal_force_total,
            "analytic_grip_drive_force": grip.drive_force,
            "analytic_grip_object_x": grip.object_pose[0],
            "sim_grip_normal_force": sim.normal_force_total,
            "sim_grip_drive_force": sim.drive_force,
            "sim_grip_object_x": sim.object_pose[0],
            "sim_grip_contact_length": sim.contact_length,
        }
    return out


FLEX_REFERENCE_ELEMENTS = (40, 80)
"""Resolutions of the flex fingers' grip that the cable fingers are compared with (``flex_reference``)."""


def flex_reference() -> dict:
    """The flex fingers' grip of the default gripper's ideal circle at preload -0.005 L (pulls off)
    at each of FLEX_REFERENCE_ELEMENTS: N_total (N) and the contact length of each finger (m). The
    cable fingers run in another environment (mujoco 3.17, where the flex rods cannot be built), so
    their tests compare with these numbers (tests/data/flex_reference.json, written by
    ``python scripts/regenerate_golden.py`` under mujoco >= 4)."""
    from ..analytic.catalogue import default_gripper
    from ..sim.report import ideal_object

    cfg = default_gripper()
    obj, _ = ideal_object(cfg, "circle")
    out = {}
    for n in FLEX_REFERENCE_ELEMENTS:
        r = simulate_grip(cfg, obj, SimSettings(elements=n), preload=-0.005 * cfg.finger.length, pulls=False)
        out[f"default-circle-{n}"] = {
            "normal_force_total": r.normal_force_total,
            "contact_length_upper": float(r.contact_lengths[0]),
            "contact_length_lower": float(r.contact_lengths[1]),
        }
    return out


def compare(new: dict, old: dict, rel: float) -> list[str]:
    """Lines describing every number that moved by more than ``rel`` (relative), or appeared/vanished."""
    lines = []
    for case in sorted(set(new) | set(old)):
        a, b = new.get(case, {}), old.get(case, {})
        for key in sorted(set(a) | set(b)):
            if key not in a or key not in b:
                lines.append(f"{case}.{key}: {'new' if key in a else 'removed'}")
                continue
            scale = max(abs(b[key]), 1e-300)
            if abs(a[key] - b[key]) > rel * scale:
                lines.append(f"{case}.{key}: {b[key]:.10g} -> {a[key]:.10g} ({a[key] / b[key] - 1:+.3e})")
    return lines
