"""The ``leafgrip`` command with the simulation: ``leafgrip simulate`` here, bend and fit from
``analytic.cli``. Parse, call one library function, print."""

from __future__ import annotations

import json
import math
import sys
import tomllib
from dataclasses import fields, replace

from analytic.cli import ERRORS, _reinforcement, build_parser, degrees_option, every_command, guarded, run
from analytic.errors import ParameterError
from analytic.finger import Finger
from analytic.gripper import ARRANGEMENTS, MODELS, GripperConfig

from . import defaults
from .errors import SimulationError, with_settings_hint
from .settings import SimSettings


def _add_simulate(sub) -> None:
    s = sub.add_parser("simulate", parents=[every_command()], help="the gripper simulated in MuJoCo (SI units)",
                       description="Simulate the load condition, or the grip of an object and its pull tests, "
                                   "in MuJoCo. Defaults: the embedded gripper (Model 2, y0 = 10 mm, phi0 = 23 deg, "
                                   "d = 15 mm, 100 x 10 x 0.3 mm spring steel).")
    s.add_argument("--model", choices=MODELS, default="clamped-clamped")
    s.add_argument("--y0", type=float, default=0.1 * defaults.LENGTH, help="base offset from the axis (m)")
    s.add_argument("--phi0", type=float, default=None, help="base clamp angle in DEGREES (Model 2; default 23)")
    s.add_argument("--stroke", type=float, default=0.15 * defaults.LENGTH, help="stroke d (m)")
    s.add_argument("--arrangement", choices=[a for a in ARRANGEMENTS if a != "custom"], default="symmetric")
    s.add_argument("--length", type=float, default=defaults.LENGTH, help="finger length L (m)")
    s.add_argument("--strip", nargs=3, type=float, metavar=("WIDTH", "THICKNESS", "E"),
                   default=(defaults.WIDTH, defaults.THICKNESS, defaults.YOUNGS_MODULUS),
                   help="strip width (m), thickness (m), Young's modulus (Pa)")
    s.add_argument("--density", type=float, default=defaults.DENSITY, help="strip density (kg/m^3)")
    s.add_argument("--reinforce", type=_reinforcement, action="append", default=[], metavar="START:END:FACTOR",
                   help="reinforced segment (fractions of L) with stiffness factor; repeatable")
    s.add_argument("--elements", type=int, default=40, help="bending cells per finger")
    s.add_argument("--object", choices=("none", "circle", "ellipse", "rectangle", "triangle"), default="none",
                   help="grip the ideal object of this shape (analytic fit at the stroke); none: load condition")
    s.add_argument("--preload", type=float, default=None,
                   help="grip stroke change delta_d (m); default -0.005 L (the return stroke closes on an "
                        "object in the middle of the lens, docs/model.md)")
    s.add_argument("--friction", type=float, default=0.5, help="finger-object Coulomb friction mu")
    s.add_argument("--object-density", type=float, default=1200.0, help="object density (kg/m^3)")
    s.add_argument("--no-pulls", action="store_true", help="skip the z and x pull tests")
    s.add_argument("--sim-setting", action="append", default=[], metavar="NAME=VALUE",
                   help="a simulation setting (sim.SimSettings field, TOML value: settle_time_limit=20, "
                        "drag=5.0); repeatable")
    s.add_argument("--clip", default=None, help="render the run to this clip, .mp4 or .gif by its extension (and "
                                                "a PNG of the final state beside it, same name)")
    s.add_argument("--gif", default=None, help="also write the clip as this .gif")
    s.add_argument("--json", action="store_true", help="print the results as JSON")
    s.add_argument("--quiet", action="store_true", help="no progress on stderr")


def _add_validate(sub) -> None:
    v = sub.add_parser("validate", parents=[every_command()], help="analytic prediction vs MuJoCo over a study of cases",
                       description="Run a validation study (the embedded default, or --config FILE.toml): for each "
                                   "case the bend lines, the ideal object, the analytic grip and pull-out, the MuJoCo "
                                   "grip with both pull tests and a convergence study, compared with the targets. "
                                   "Exit status 1 when a case is outside its targets.")
    v.add_argument("--config", default=None, help="a study TOML file, or the name of a shipped study "
                   "(model2-y0-circle; default: the embedded default study)")
    v.add_argument("--out", default="validation-report",
                   help="report folder: a new path, an empty folder or an earlier report (replaced whole, and "
                        "only once the new one is complete)")
    v.add_argument("--force", action="store_true",
                   help="let --out replace a folder that is not a leafgrip report, or a file")
    v.add_argument("--quiet", action="store_true", help="no progress on stderr")


def _sim_settings(args) -> SimSettings:
    """SimSettings from --elements and every --sim-setting NAME=VALUE (VALUE read as TOML)."""
    values = {}
    names = {f.name for f in fields(SimSettings)} - {"elements"}
    for item in args.sim_setting:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or name not in names:
            raise ParameterError("--sim-setting", item, f"NAME=VALUE with NAME one of {sorted(names)}")
        try:
            value = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            raise ParameterError(f"--sim-setting {name}", text, "a TOML value: a number, true/false or [a, b]") from None
        values[name] = tuple(value) if isinstance(value, list) else value
    try:
        return replace(SimSettings(elements=args.elements), **values)
    except ParameterError as err:
        option = "--elements" if err.parameter == "elements" else f"--sim-setting {err.parameter}"
        raise ParameterError(option, err.value, err.bound) from None


def _validate(args) -> int:
    from .study import load_study
    from .validate import run_study, table

    study = load_study(args.config)
    say = None if args.quiet else _progress_line()
    try:
        report = run_study(study, args.out, progress=say, force=args.force)
    except SimulationError as err:
        raise with_settings_hint(err, "validate") from None
    if not args.quiet and sys.stderr.isatty():
        sys.stderr.write("\n")
    print("\n".join(table(report["results"])))
    print(f"report: {args.out}/summary.md, {args.out}/report.json")
    return 0 if report["pass"] else 1


def _progress_line():
    """Progress messages on one terminal line (carriage return and erase), or one line each when
    stderr is not a terminal (a log file gets no escape codes)."""
    tty = sys.stderr.isatty()

    def say(message: str) -> None:
        sys.stderr.write(f"\r\033[K  {message}" if tty else f"  {message}\n")
        sys.stderr.flush()

    return say


def _config(args) -> GripperConfig:
    w, t, E = args.strip
    finger = Finger.from_strip(args.length, w, t, E, tuple(args.reinforce), density=args.density)
    phi0 = degrees_option("phi0", args.phi0, args.model)
    phi0 = None if phi0 is None else math.radians(phi0)
    return GripperConfig(model=args.model, y0=args.y0, stroke=args.stroke, finger=finger, phi0=phi0,
                         arrangement=args.arrangement)


def _progress(quiet: bool):
    """Progress of one simulation: the phase and its percentage on one terminal line, or one line
    per phase when stderr is not a terminal (no carriage returns in a log file)."""
    if quiet:
        return None
    state = {"phase": None}
    tty = sys.stderr.isatty()

    def report(phase: str, fraction: float) -> None:
        if phase != state["phase"]:
            if state["phase"] is not None and tty:
                sys.stderr.write("\n")
            state["phase"] = phase
            if not tty:
                sys.stderr.write(f"  {phase}\n")
        if tty:
            sys.stderr.write(f"\r  {phase}: {100 * min(fraction, 1.0):3.0f}%")
        sys.stderr.flush()

    return report


def _simulate(args) -> None:
    from . import load_mujoco

    load_mujoco()
    from .report import simulate_report

    try:
        summary = simulate_report(_config(args), shape=None if args.object == "none" else args.object,
                                  settings=_sim_settings(args), preload=args.preload,
                                  friction=args.friction, object_density=args.object_density,
                                  pulls=not args.no_pulls, clip=args.clip, gif=args.gif,
                                  progress=_progress(args.quiet))
    except SimulationError as err:
        raise with_settings_hint(err, "simulate") from None
    if not args.quiet and sys.stderr.isatty():
        sys.stderr.write("\n")
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        for key, value in summary["table"]:
            print(f"{key:<34} {value}")


def main(argv=None) -> int:
    parser, sub = build_parser()
    _add_simulate(sub)
    _add_validate(sub)
    args = parser.parse_args(argv)
    errors = ((SimulationError, 4, "simulation failed"),) + ERRORS
    if args.command == "simulate":
        return guarded(lambda: _simulate(args), errors, debug=args.debug)
    if args.command == "validate":
        return guarded(lambda: _validate(args), errors, debug=args.debug)
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
