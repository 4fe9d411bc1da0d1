"""The ``leafgrip`` command: parse, call one library function, print."""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from .errors import ConvergenceError, ParameterError
from .finger import Finger, Reinforcement
from .gripper import ARRANGEMENTS, MODELS, GripperConfig


def _reinforcement(text: str) -> Reinforcement:
    try:
        start, end, factor = (float(v) for v in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--reinforce {text!r}: expected START:END:FACTOR, e.g. 0.2:0.4:50")
    try:
        return Reinforcement(start, end, factor)
    except ParameterError as err:
        raise argparse.ArgumentTypeError(str(err))


def _gripper_arguments() -> argparse.ArgumentParser:
    g = argparse.ArgumentParser(add_help=False)
    g.add_argument("--model", choices=MODELS, default="clamped-clamped")
    g.add_argument("--y0", type=float, default=0.1, help="base offset from the axis (length units)")
    g.add_argument("--phi0", type=float, default=None,
                   help="base clamp angle in DEGREES (Model 2 only; default 23 for clamped-clamped)")
    g.add_argument("--stroke", type=float, default=0.15, help="stroke d: drive at x = L - d (length units)")
    g.add_argument("--arrangement", choices=[a for a in ARRANGEMENTS if a != "custom"], default="symmetric")
    g.add_argument("--branch", type=int, choices=(1, -1), default=1, help="+1: fingers bow away from the axis")
    g.add_argument("--length", type=float, default=1.0, help="finger length L")
    g.add_argument("--EI", type=float, default=None, help="bending stiffness (default 1, or E w t^3/12 with --strip)")
    g.add_argument("--thickness", type=float, default=None,
                   help="strip thickness t for the contact surfaces (default 0, or the --strip thickness)")
    g.add_argument("--strip", nargs=3, type=float, metavar=("WIDTH", "THICKNESS", "E"),
                   help="SI strip: width (m), thickness (m), Young's modulus (Pa); then --length is in m")
    g.add_argument("--reinforce", type=_reinforcement, action="append", default=[], metavar="START:END:FACTOR",
                   help="reinforced segment (fractions of L) with stiffness factor; repeatable")
    return g


def build_parser() -> tuple[argparse.ArgumentParser, argparse._SubParsersAction]:
    """The ``leafgrip`` parser with the analytic subcommands, and its subparsers for more."""
    p = argparse.ArgumentParser(prog="leafgrip", description="Leaf-spring gripper design and validation.")
    sub = p.add_subparsers(dest="command", required=True)
    common = _gripper_arguments()
    b = sub.add_parser("bend", parents=[common], help="bend lines of both fingers in the load condition",
                       description="Solve and plot the load-condition bend lines. Defaults: the thesis's "
                                   "Model 2 geometry, nondimensional (L = 1, EI = 1).")
    b.add_argument("--out", default="bend.png", help="plot path (.png/.pdf/.svg); 'none' for no plot")
    b.add_argument("--json", action="store_true", help="print the summary as JSON")
    f = sub.add_parser("fit", parents=[common], help="the ideal object the bent fingers hold best",
                       description="Fit the object with the largest contact length in the gripping zone of "
                                   "the load condition and print it as JSON.")
    f.add_argument("--shape", choices=("ellipse", "circle", "rectangle", "triangle"), default="ellipse")
    f.add_argument("--method", choices=("max-contact", "thesis", "segments", "range"), default=None,
                   help="ellipse/circle: max-contact (default) or thesis (chapter 4, ellipse only); "
                        "rectangle: segments (default) or range (thesis 5.3's two approaches)")
    f.add_argument("--out", default="fit.png", help="plot path (.png/.pdf/.svg); 'none' for no plot")
    return p, sub


def _parser() -> argparse.ArgumentParser:
    return build_parser()[0]


def _config(args) -> GripperConfig:
    if args.strip is not None:
        if args.EI is not None:
            raise ParameterError("EI", args.EI, "unset when --strip gives the section")
        if args.thickness is not None:
            raise ParameterError("thickness", args.thickness, "unset when --strip gives the section")
        w, t, E = args.strip
        finger = Finger.from_strip(args.length, w, t, E, tuple(args.reinforce))
    else:
        finger = Finger(args.length, 1.0 if args.EI is None else args.EI, tuple(args.reinforce),
                        thickness=0.0 if args.thickness is None else args.thickness)
    phi0 = args.phi0
    if phi0 is None and args.model == "clamped-clamped":
        phi0 = 23.0
    return GripperConfig(args.model, args.y0, args.stroke, finger,
                         phi0=None if phi0 is None else np.radians(phi0),
                         arrangement=args.arrangement, branch=args.branch)


def _clean(v: float) -> float:
    """Round-off zeros print as 0, not -0."""
    return 0.0 if abs(v) < 1e-12 else v


def _print_bend(summary: dict, si: bool) -> None:
    u = "m, N, N m, J" if si else "lengths in L, forces in EI/L^2, moments in EI/L, energy in EI/L"
    c = summary["config"]
    phi = "" if c["phi0_deg"] is None else f", phi0 = {c['phi0_deg']:g} deg"
    print(f"{c['model']} ({c['arrangement']}), y0 = {c['y0']:g}, stroke = {c['stroke']:g}{phi}   [{u}]")
    rows = [("max deflection from chord", "max_deflection", "{:.6f}"),
            ("drive force on finger (x, y)", "drive_force", "({:.6g}, {:.6g})"),
            ("base force on finger (x, y)", "base_force", "({:.6g}, {:.6g})"),
            ("base moment", "base_moment", "{:.6g}"),
            ("drive moment", "drive_moment", "{:.6g}"),
            ("base angle (deg)", "base_angle_deg", "{:.4f}"),
            ("peak |moment|", "peak_moment", "{:.6g}"),
            ("strain energy", "strain_energy", "{:.6g}"),
            ("peak bending stress (Pa)", "peak_bending_stress", "{:.4g}"),
            ("residual / error estimate", None, None),
            ]
    print(f"{'':32s}{'upper':>26s}{'lower':>26s}")
    for label, key, fmt in rows:
        if key is None:
            vals = [f"{summary[f]['residual']:.1e} / {summary[f]['error_estimate']:.1e}" for f in ("upper", "lower")]
        elif key not in summary["upper"]:
            continue
        else:
            vals = []
            for f in ("upper", "lower"):
                v = summary[f][key]
                vals.append(fmt.format(*v) if isinstance(v, list) else fmt.format(v))
        print(f"{label:32s}{vals[0]:>26s}{vals[1]:>26s}")
    g = summary["gripper"]
    fx, fy = (_clean(-v) for v in g["drive_force_total"])
    x0, x1 = (_clean(v) for v in g["zone_x_range"])
    print(f"total force on the drive body: ({fx:.6g}, {fy:.6g})   gripping zone height {g['zone_height']:.6f}, "
          f"x in [{x0:.4f}, {x1:.4f}]")
    if "plot" in summary:
        print(f"plot: {summary['plot']}")


def main(argv=None) -> int:
    return run(_parser().parse_args(argv))


ERRORS = ((ParameterError, 2, "error"), (ConvergenceError, 3, "solver failed"))
"""Failures the command reports: exception class, exit status, label."""


def guarded(action, errors=ERRORS) -> int:
    """Run ``action()`` and return its exit status (None: 0); a failure in ``errors`` is printed
    with its label and gives that failure's status."""
    try:
        status = action()
    except tuple(kind for kind, _, _ in errors) as err:
        code, label = next((c, lab) for kind, c, lab in errors if isinstance(err, kind))
        print(f"leafgrip: {label}: {err}", file=sys.stderr)
        return code
    return 0 if status is None else int(status)


def run(args) -> int:
    """Run a parsed analytic subcommand (bend, fit); the exit status."""
    return guarded(lambda: _run(args))


def _run(args) -> None:
    if args.command == "bend":
        from .report import bend_report

        summary = bend_report(_config(args), out=None if args.out.lower() == "none" else args.out)
        if args.json:
            print(json.dumps(summary, indent=2))
        else:
            _print_bend(summary, si=args.strip is not None)
    elif args.command == "fit":
        from .report import fit_report

        allowed = {"rectangle": ("segments", "range"), "triangle": ("segments",)}.get(
            args.shape, ("max-contact", "thesis"))
        method = args.method or allowed[0]
        if method not in allowed:
            raise ParameterError("method", method, f"one of {allowed} for the {args.shape}")
        summary = fit_report(_config(args), shape=args.shape, method=method,
                             out=None if args.out.lower() == "none" else args.out)
        print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    sys.exit(main())
