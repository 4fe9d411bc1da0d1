"""The ``leafgrip`` command: parse, call one library function, print.

``bend`` and ``fit`` need numpy and scipy only; ``simulate`` and ``validate`` import the simulation
(and MuJoCo) when they run, so the analytic subcommands work where MuJoCo is missing or its
renderer is misconfigured."""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import tomllib
import traceback
from dataclasses import fields, replace

import numpy as np

from .analytic import catalogue
from .analytic.errors import ConvergenceError, EnvironmentProblem, ParameterError
from .analytic.finger import Finger, Reinforcement
from .analytic.gripper import ARRANGEMENTS, MODELS, GripperConfig
from .analytic.sweep import SCHEDULER_ENV
from .sim.settings import FINGERS


def _reinforcement(text: str) -> Reinforcement:
    try:
        start, end, factor = (float(v) for v in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--reinforce {text!r}: expected START:END:FACTOR, e.g. 0.2:0.4:50")
    try:
        return Reinforcement(start, end, factor)
    except ParameterError as err:
        raise argparse.ArgumentTypeError(str(err))


ELEMENT_HELP = "the thesis's finger element A-D (the catalogue's segments, as a study's element); not with --reinforce"

FINGERS_HELP = (
    "finger model: flex (1D flex rods, mujoco >= 4) or cable (the cable plugin, mujoco 3.17 in an "
    "environment of its own: docs/cable.md)"
)
UNITS = (
    "units: SI (m, N, Pa, kg/m^3) unless an option's name says otherwise: -L, a fraction of the finger "
    "length L (--y0-L, --stroke-L, --preload-L); -deg, degrees (--phi0-deg); --reinforce's START and END "
    "are fractions of L"
)
"""The one convention of every door (options, study TOML keys, messages), said in every --help."""

RENAMED = {"--y0": "--y0-L", "--stroke": "--stroke-L", "--phi0": "--phi0-deg", "--preload": "--preload-L"}
"""Options renamed in leafgrip 0.3 (their unit now in the name): the old spelling is refused with the
new one. They stay defined so that argparse does not take them for abbreviations of the new names,
which would read the same number in other units."""


class _Renamed(argparse.Action):
    """An old spelling of a renamed option (RENAMED): recorded, refused by ``refuse_renamed``."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, "renamed", [*getattr(namespace, "renamed", []), (option_string, values)])


def _renamed_arguments(parser: argparse.ArgumentParser, options) -> None:
    for option in options:
        parser.add_argument(option, action=_Renamed, dest="renamed", default=[], help=argparse.SUPPRESS)


def refuse_renamed(args) -> None:
    """A ParameterError for the first old spelling given (RENAMED), saying the new one and, for a
    length, the value it takes there (the old one was in the units of --length: metres)."""
    for option, text in getattr(args, "renamed", []):
        new = RENAMED[option]
        try:
            value = float(text)
        except ValueError:
            value = text
        if new.endswith("-L"):
            hint = f"a fraction of the finger length L, e.g. {option} {text} with --length {args.length:g} is "
            hint += f"{new} {value / args.length:g}" if isinstance(value, float) else f"{new} <{option} / L>"
        else:
            hint = f"in degrees, the same number: {new} {text}"
        raise ParameterError(option, value, f"given as {new}, {hint}", "renamed in leafgrip 0.3")


def _geometry_arguments() -> argparse.ArgumentParser:
    """The gripper's geometry, the same on bend, fit and simulate (lengths as fractions of L)."""
    g = argparse.ArgumentParser(add_help=False)
    g.add_argument("--model", choices=MODELS, default="clamped-clamped")
    g.add_argument("--y0-L", type=float, default=0.1, help="base offset from the axis (fraction of L)")
    g.add_argument(
        "--phi0-deg",
        type=float,
        default=None,
        help="base clamp angle in degrees (Model 2 only; default 23 for clamped-clamped)",
    )
    g.add_argument("--stroke-L", type=float, default=0.15, help="stroke d: drive at x = L - d (fraction of L)")
    g.add_argument("--arrangement", choices=[a for a in ARRANGEMENTS if a != "custom"], default="symmetric")
    g.add_argument(
        "--reinforce",
        type=_reinforcement,
        action="append",
        default=[],
        metavar="START:END:FACTOR",
        help="reinforced segment, START and END fractions of L, with its stiffness factor; repeatable",
    )
    g.add_argument("--element", choices=sorted(catalogue.ELEMENTS), default=None, help=ELEMENT_HELP)
    _renamed_arguments(g, ("--y0", "--stroke", "--phi0"))
    return g


def _gripper_arguments() -> argparse.ArgumentParser:
    """bend's and fit's gripper: the geometry, and the finger nondimensional or an SI strip."""
    g = argparse.ArgumentParser(add_help=False, parents=[_geometry_arguments()])
    g.add_argument("--branch", type=int, choices=(1, -1), default=1, help="+1: fingers bow away from the axis")
    g.add_argument(
        "--length",
        type=float,
        default=1.0,
        help="finger length L (m; default 1 m with EI = 1 N m^2: the thesis's nondimensional gripper)",
    )
    g.add_argument(
        "--EI", type=float, default=None, help="bending stiffness (N m^2; default 1, or E w t^3/12 of --strip)"
    )
    g.add_argument(
        "--thickness",
        type=float,
        default=None,
        help="strip thickness t for the contact surfaces (m; default 0, or the --strip thickness)",
    )
    g.add_argument(
        "--strip",
        nargs=3,
        type=float,
        metavar=("WIDTH", "THICKNESS", "E"),
        help="the finger as a strip: width (m), thickness (m), Young's modulus (Pa); not with --EI, --thickness",
    )
    return g


def every_command() -> argparse.ArgumentParser:
    """The options every subcommand has."""
    g = argparse.ArgumentParser(add_help=False)
    g.add_argument("--debug", action="store_true", help="on a failure, print the Python traceback too")
    g.add_argument("--version", action="version", version=_version(), help="print leafgrip's version and exit")
    return g


def _version() -> str:
    from . import __version__

    return f"leafgrip {__version__}"


EXIT_CODES = (
    (0, "ok"),
    (1, "targets missed (validate only): the run is complete, some comparison is outside its target"),
    (2, "bad input: the message names the parameter or option and its bound"),
    (3, "the analytic solver failed"),
    (4, "the simulation failed (the message says what happened and what to change)"),
    (
        5,
        "an environment problem: an output folder that cannot be written, no offscreen renderer, a report "
        "folder another run is writing",
    ),
    (70, "an internal error (a bug): rerun with --debug and report the traceback"),
    (130, "interrupted (Ctrl-C); 143: terminated (SIGTERM); an earlier report is left as it was"),
)
"""Exit status of every ``leafgrip`` subcommand, with what it means (README: exit codes)."""


def build_parser() -> tuple[argparse.ArgumentParser, argparse._SubParsersAction]:
    """The ``leafgrip`` parser with the analytic subcommands, and its subparsers for more."""
    p = argparse.ArgumentParser(
        prog="leafgrip",
        description="Leaf-spring gripper design and validation.",
        epilog="exit status: " + "; ".join(f"{c} {m.split(':')[0]}" for c, m in EXIT_CODES),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--version", action="version", version=_version(), help="print leafgrip's version and exit")
    sub = p.add_subparsers(dest="command", required=True)
    common = _gripper_arguments()
    b = sub.add_parser(
        "bend",
        parents=[common, every_command()],
        help="bend lines of both fingers in the load condition",
        description="Solve and plot the load-condition bend lines. Defaults: the thesis's "
        "Model 2 geometry, nondimensional (L = 1 m, EI = 1 N m^2).",
        epilog=UNITS,
    )
    b.add_argument("--out", default="bend.png", help="plot path (.png/.pdf/.svg); 'none' for no plot")
    b.add_argument("--json", action="store_true", help="print the summary as JSON")
    f = sub.add_parser(
        "fit",
        parents=[common, every_command()],
        help="the ideal object the bent fingers hold best",
        description="Fit the object with the largest contact length in the gripping zone of "
        "the load condition and print it as JSON.",
        epilog=UNITS,
    )
    f.add_argument("--shape", choices=("ellipse", "circle", "rectangle", "triangle"), default="ellipse")
    f.add_argument(
        "--method",
        choices=("max-contact", "thesis", "segments", "range"),
        default=None,
        help="ellipse/circle: max-contact (default) or thesis (chapter 4, ellipse only); "
        "rectangle: segments (default) or range (thesis 5.3's two approaches)",
    )
    f.add_argument("--out", default="fit.png", help="plot path (.png/.pdf/.svg); 'none' for no plot")
    return p, sub


OPTION_OF = {
    "model": "--model",
    "y0": "--y0-L",
    "stroke": "--stroke-L",
    "phi0": "--phi0-deg",
    "arrangement": "--arrangement",
    "branch": "--branch",
    "length": "--length",
    "EI": "--EI",
    "thickness": "--thickness",
    "width": "--strip WIDTH",
    "youngs_modulus": "--strip E",
    "density": "--density",
    "reinforcements": "--reinforce",
}
"""The command-line option of each gripper parameter, for error messages that name what was typed."""


LENGTHS = {"length", "thickness", "width"}
"""The gripper parameters given in metres (their errors say so)."""


def _as_option(err: ParameterError, in_L: bool = False) -> ParameterError:
    """``err`` naming the option the user typed (``OPTION_OF``), and for a length its unit (``in_L``:
    the error of the geometry solved at L = 1, whose lengths are fractions of L); else ``err``
    itself."""
    name = err.parameter.rsplit(".", 1)[-1]
    option = OPTION_OF.get(name)
    if option is None:
        return err
    unit = " (lengths in L)" if in_L else " (lengths in m)" if name in LENGTHS else ""
    return ParameterError(option, err.value, err.bound + unit)


def _reinforcements(args) -> tuple[Reinforcement, ...]:
    """The reinforced segments of --element (the catalogue's) or of --reinforce, not both."""
    if args.element is not None:
        if args.reinforce:
            raise ParameterError("--element", args.element, "unset when --reinforce gives the segments")
        return catalogue.element(args.element)
    return tuple(args.reinforce)


def _config(args) -> GripperConfig:
    """bend's and fit's gripper: the geometry checked in fractions of L, then the finger (SI)."""
    refuse_renamed(args)
    _geometry_in_L(args)
    try:
        return _analytic_config(args)
    except ParameterError as err:
        raise _as_option(err) from None


def _geometry_in_L(args) -> None:
    """The geometry options (--y0-L, --stroke-L, --phi0-deg, --reinforce) checked on a finger of
    length 1, so that an error names the option in its own unit (a fraction of L, not metres)."""
    phi0 = degrees_option("phi0-deg", args.phi0_deg, args.model)
    try:
        GripperConfig(
            args.model,
            args.y0_L,
            args.stroke_L,
            Finger(1.0, 1.0, _reinforcements(args)),
            phi0=None if phi0 is None else np.radians(phi0),
            arrangement=args.arrangement,
        )
    except ParameterError as err:
        raise _as_option(err, in_L=True) from None


def _analytic_config(args) -> GripperConfig:
    if args.strip is not None:
        if args.EI is not None:
            raise ParameterError("EI", args.EI, "unset when --strip gives the section")
        if args.thickness is not None:
            raise ParameterError("thickness", args.thickness, "unset when --strip gives the section")
        w, t, E = args.strip
        finger = Finger.from_strip(args.length, w, t, E, _reinforcements(args))
    else:
        finger = Finger(
            args.length,
            1.0 if args.EI is None else args.EI,
            _reinforcements(args),
            thickness=0.0 if args.thickness is None else args.thickness,
        )
    phi0 = degrees_option("phi0-deg", args.phi0_deg, args.model)
    return GripperConfig(
        args.model,
        args.y0_L * finger.length,
        args.stroke_L * finger.length,
        finger,
        phi0=None if phi0 is None else np.radians(phi0),
        arrangement=args.arrangement,
        branch=args.branch,
    )


def degrees_option(
    name: str, value: float | None, model: str, default: float = catalogue.DEFAULT_PHI0_DEG
) -> float | None:
    """A clamp angle given in degrees on the command line, checked in degrees (its bound said in the
    unit it was given in): the default for Model 2, refused for Model 1."""
    if model == "clamped-pinned":
        if value is not None:
            raise ParameterError(f"--{name}", value, "unset for the clamped-pinned model (its base is pinned)")
        return None
    value = default if value is None else value
    if not math.isfinite(value):
        raise ParameterError(f"--{name}", value, "a finite angle in degrees")
    if not -90.0 < value < 90.0:
        raise ParameterError(f"--{name}", value, "in (-90, 90) degrees")
    return value


def _clean(v: float) -> float:
    """Round-off zeros print as 0, not -0."""
    return 0.0 if abs(v) < 1e-12 else v


def _print_bend(summary: dict, nondimensional: bool) -> None:
    u = "m, N, N m, J"
    if nondimensional:
        u += "; L = 1 m, EI = 1 N m^2: lengths in L, forces in EI/L^2, moments and energy in EI/L"
    c = summary["config"]
    phi = "" if c["phi0_deg"] is None else f", phi0 = {c['phi0_deg']:g} deg"
    print(f"{c['model']} ({c['arrangement']}), y0 = {c['y0_L']:g} L, stroke = {c['stroke_L']:g} L{phi}   [{u}]")
    rows = [
        ("max deflection from chord", "max_deflection", "{:.6f}"),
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
    if g["finger_crossings"]:
        x, y = g["finger_crossings"][0]
        zone = (
            f"the fingers cross each other at ({x:.4g}, {y:.4g}): NO gripping zone "
            f"({len(g['finger_crossings'])} crossing{'s' if len(g['finger_crossings']) > 1 else ''})"
        )
    else:
        x0, x1 = (_clean(v) for v in g["zone_x_range"])
        zone = f"gripping zone height {g['zone_height']:.6f}, x in [{x0:.4f}, {x1:.4f}]"
    print(f"total force on the drive body: ({fx:.6g}, {fy:.6g})   {zone}")
    if "plot" in summary:
        print(f"plot: {summary['plot']}")


ERRORS = (
    (ParameterError, 2, "error"),
    (ConvergenceError, 3, "solver failed"),
    (EnvironmentProblem, 5, "environment problem"),
    (OSError, 5, "environment problem"),
)
"""Failures the command reports: exception class, exit status, label (the first that matches)."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread so that every ``finally`` runs (temporary files go)."""


def _terminate(signum, frame):
    raise Terminated()


def guarded(action, errors=ERRORS, debug: bool = False) -> int:
    """Run ``action()`` and return its exit status (None: 0). A failure in ``errors`` is printed as
    one line with its label and gives that failure's status; an interruption gives 130 (SIGTERM:
    143); any other exception is a bug (70). ``debug``: print the traceback as well."""
    previous = None
    try:
        previous = signal.signal(signal.SIGTERM, _terminate)
    except ValueError:  # not the main thread: leave SIGTERM alone
        pass
    try:
        status = action()
    except KeyboardInterrupt as err:
        if debug:
            traceback.print_exc()
        terminated = isinstance(err, Terminated)
        print(
            f"leafgrip: {'terminated' if terminated else 'interrupted'}; nothing was left half-written", file=sys.stderr
        )
        return 143 if terminated else 130
    except tuple(kind for kind, _, _ in errors) as err:
        if debug:
            traceback.print_exc()
        code, label = next((c, lab) for kind, c, lab in errors if isinstance(err, kind))
        print(f"leafgrip: {label}: {err}", file=sys.stderr)
        return code
    except Exception as err:
        if debug:
            traceback.print_exc()
        print(
            f"leafgrip: internal error (a bug): {type(err).__name__}: {err}; rerun with --debug for the "
            "traceback and report it",
            file=sys.stderr,
        )
        return 70
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    return 0 if status is None else int(status)


def run(args) -> int:
    """Run a parsed analytic subcommand (bend, fit); the exit status."""
    return guarded(lambda: _run(args), debug=args.debug)


def plot_path(value: str, name: str = "--out"):
    """The plot path of an ``--out`` option (None for 'none'), checked writable before any work."""
    from .analytic.outputs import check_output_file
    from .analytic.plot import PLOT_SUFFIXES

    if value.lower() == "none":
        return None
    return check_output_file(value, name, PLOT_SUFFIXES)


def _run(args) -> None:
    if args.command == "bend":
        from .analytic.report import bend_report

        out = plot_path(args.out)
        summary = bend_report(_config(args), out=out)
        if args.json:
            print(json.dumps(summary, indent=2))
        else:
            _print_bend(summary, nondimensional=args.strip is None and args.length == 1.0 and args.EI in (None, 1.0))
    elif args.command == "fit":
        from .analytic.report import fit_report

        allowed = {"rectangle": ("segments", "range"), "triangle": ("segments",)}.get(
            args.shape, ("max-contact", "thesis")
        )
        method = args.method or allowed[0]
        if method not in allowed:
            raise ParameterError("method", method, f"one of {allowed} for the {args.shape}")
        out = plot_path(args.out)
        summary = fit_report(_config(args), shape=args.shape, method=method, out=out)
        print(json.dumps(summary, indent=2))


def _add_simulate(sub) -> None:
    s = sub.add_parser(
        "simulate",
        parents=[_geometry_arguments(), every_command()],
        help="the gripper simulated in MuJoCo",
        description="Simulate the load condition, or the grip of an object and its pull tests, "
        "in MuJoCo. Defaults: the embedded gripper (Model 2, y0 = 0.1 L, phi0 = 23 deg, "
        "d = 0.15 L, 100 x 10 x 0.3 mm spring steel).",
        epilog=UNITS,
    )
    s.add_argument("--length", type=float, default=catalogue.LENGTH, help="finger length L (m)")
    s.add_argument(
        "--strip",
        nargs=3,
        type=float,
        metavar=("WIDTH", "THICKNESS", "E"),
        default=(catalogue.WIDTH, catalogue.THICKNESS, catalogue.YOUNGS_MODULUS),
        help="strip width (m), thickness (m), Young's modulus (Pa)",
    )
    s.add_argument("--density", type=float, default=catalogue.DENSITY, help="strip density (kg/m^3)")
    s.add_argument("--elements", type=int, default=40, help="bending cells per finger")
    s.add_argument("--fingers", choices=FINGERS, default="flex", help=FINGERS_HELP)
    s.add_argument(
        "--object",
        choices=("none", "circle", "ellipse", "rectangle", "triangle"),
        default="none",
        help="grip the ideal object of this shape (analytic fit at the stroke); none: load condition",
    )
    s.add_argument(
        "--preload-L",
        type=float,
        default=None,
        help="grip stroke change delta_d (fraction of L); default -0.005 (the return stroke closes on an "
        "object in the middle of the lens, docs/model.md)",
    )
    _renamed_arguments(s, ("--preload",))
    s.add_argument("--friction", type=float, default=0.5, help="finger-object Coulomb friction mu")
    s.add_argument("--object-density", type=float, default=1200.0, help="object density (kg/m^3)")
    s.add_argument("--no-pulls", action="store_true", help="skip the z and x pull tests")
    s.add_argument(
        "--sim-setting",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a simulation setting (sim.SimSettings field, TOML value: settle_time_limit=20, drag=5.0); repeatable",
    )
    s.add_argument(
        "--clip",
        default=None,
        help="render the run to this clip, .mp4 or .gif by its extension (and "
        "a PNG of the final state beside it, same name)",
    )
    s.add_argument("--gif", default=None, help="also write the clip as this .gif")
    s.add_argument("--json", action="store_true", help="print the results as JSON")
    s.add_argument("--quiet", action="store_true", help="no progress on stderr")


def _add_validate(sub) -> None:
    v = sub.add_parser(
        "validate",
        parents=[every_command()],
        help="analytic prediction vs MuJoCo over a study of cases",
        description="Run a validation study (the embedded default, or --config FILE.toml): for each "
        "case the bend lines, the ideal object, the analytic grip and pull-out, the MuJoCo "
        "grip with both pull tests and a convergence study, compared with the targets. "
        "Exit status 1 when a case is outside its targets.",
    )
    v.add_argument(
        "--config",
        default=None,
        help="a study TOML file, or the name of a shipped study "
        "(model2-y0-circle; default: the embedded default study)",
    )
    v.add_argument(
        "--out",
        default="validation-report",
        help="report folder: a new path, an empty folder or an earlier report (replaced whole, and "
        "only once the new one is complete)",
    )
    v.add_argument(
        "--force", action="store_true", help="let --out replace a folder that is not a leafgrip report, or a file"
    )
    v.add_argument(
        "--case",
        action="append",
        default=[],
        metavar="NAME",
        help="run only this case of the study (repeatable; default: every case)",
    )
    v.add_argument("--no-clips", action="store_true", help="render no clips (each takes a minute or more)")
    v.add_argument(
        "--fingers",
        choices=FINGERS,
        default=None,
        help=FINGERS_HELP + "; default: the study's. Cable runs take about 5 times as long as flex runs at 40 "
        "elements, 17 times at 80, and are not refined past the study's finest resolution",
    )
    v.add_argument(
        "--beside",
        default=None,
        metavar="REPORT",
        help="another report (its folder or report.json; e.g. the same study on the other finger model) whose "
        "runs are set beside this one's, in the terminal and in summary.md",
    )
    v.add_argument(
        "--quick",
        action="store_true",
        help="a first look at the grips in about a minute (Study.quick): 40 elements, no convergence runs, "
        "no pulls (no F_z, F_x), no clips, each case's first preload; its numbers are not converged",
    )
    v.add_argument("--list", action="store_true", help="list the study's cases with their estimated times and exit")
    v.add_argument(
        "--jobs",
        type=int,
        default=None,
        metavar="N",
        help="tasks at a time (a run's analytic phase and each of its simulations), each in a worker process "
        "of its own (default: this machine's cores; 1: the runs one after another in this process, each run's "
        "phases in the progress)",
    )
    v.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help=f"run on the Dask cluster whose scheduler is at ADDRESS, e.g. tcp://host:8786 (default: ${SCHEDULER_ENV}; "
        'needs pip install "leafgrip[dask]")',
    )
    v.add_argument("--quiet", action="store_true", help="no progress on stderr")


def _sim_settings(args):
    """SimSettings from --elements and every --sim-setting NAME=VALUE (VALUE read as TOML)."""
    from .sim.settings import SimSettings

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
            raise ParameterError(
                f"--sim-setting {name}", text, "a TOML value: a number, true/false or [a, b]"
            ) from None
        values[name] = tuple(value) if isinstance(value, list) else value
    try:
        return replace(SimSettings(elements=args.elements, fingers=args.fingers), **values)
    except ParameterError as err:
        option = "--elements" if err.parameter == "elements" else f"--sim-setting {err.parameter}"
        raise ParameterError(option, err.value, err.bound) from None


def _validate(args) -> int:
    from .validation.study import load_study
    from .validation.views import case_list

    study = load_study(args.config)
    if args.case:
        try:
            study = study.only(args.case)
        except ParameterError as err:
            raise ParameterError("--case", err.value, err.bound) from None
    if args.fingers is not None:
        study = study.with_fingers(args.fingers)
    beside = None
    if args.beside is not None:
        from .validation.views import load_beside

        beside = load_beside(args.beside)
    if args.quick:
        study = study.quick()
    elif args.no_clips:
        study = study.without_clips()
    if args.jobs is not None and args.jobs < 1:
        raise ParameterError("--jobs", args.jobs, ">= 1")
    if args.list:
        from .analytic.sweep import machine_cores, scheduler_address

        workers = 1 if scheduler_address(args.scheduler) is not None else args.jobs or machine_cores()
        print("\n".join(case_list(study, workers)))
        return 0
    from .sim import load_mujoco
    from .sim.errors import SimulationError, with_settings_hint

    load_mujoco()
    from .sim.cable import check_backend

    for fingers in sorted({study.simulation_of(c).fingers for c in study.cases}):
        check_backend(fingers)  # before anything runs: this MuJoCo builds that finger model
    from .validation.run import run_study
    from .validation.views import notice_lines, table

    say = None if args.quiet else _progress_line()
    try:
        report = run_study(
            study, args.out, progress=say, force=args.force, jobs=args.jobs, scheduler=args.scheduler, beside=beside
        )
    except SimulationError as err:
        raise with_settings_hint(err, "validate") from None
    if not args.quiet and sys.stderr.isatty():
        sys.stderr.write("\n")
    print("\n".join(table(report.results) + notice_lines(report.results)))
    if beside is not None:
        from .validation.views import side_by_side

        print("\n".join(side_by_side(report, beside)))
    if study.quick_look:
        print("a quick look (--quick): coarse and not converged; run without --quick for the comparison")
    print(f"report: {args.out}/summary.md, {args.out}/summary.json, {args.out}/report.json")
    return 0 if report.passed else 1


def _progress_line():
    """Progress messages on one terminal line (carriage return and erase), or, when stderr is not a
    terminal, plain lines without escape codes: one per message, but a message that only moves a
    trailing percentage on is written at each quarter."""
    tty = sys.stderr.isatty()
    last = {"stem": None, "quarter": -1}

    def say(message: str) -> None:
        if tty:
            sys.stderr.write(f"\r\033[K  {message}")
        else:
            stem, percent = _percent_split(message)
            quarter = -1 if percent is None else min(int(percent // 25), 4)
            if stem == last["stem"] and quarter == last["quarter"]:
                return
            last.update(stem=stem, quarter=quarter)
            sys.stderr.write(f"  {message}\n")
        sys.stderr.flush()

    return say


def _percent_split(message: str) -> tuple[str, float | None]:
    """(the message without a trailing "NN%", NN), or (message, None) without one."""
    head, _, tail = message.rpartition(" ")
    if head and tail.endswith("%"):
        try:
            return head, float(tail[:-1])
        except ValueError:
            pass
    return message, None


def _sim_config(args) -> GripperConfig:
    """The gripper of ``leafgrip simulate``'s options: the geometry checked in fractions of L, then
    the strip (SI)."""
    refuse_renamed(args)
    _geometry_in_L(args)
    w, t, E = args.strip
    phi0 = degrees_option("phi0-deg", args.phi0_deg, args.model)
    phi0 = None if phi0 is None else math.radians(phi0)
    try:
        finger = Finger.from_strip(args.length, w, t, E, _reinforcements(args), density=args.density)
        return GripperConfig(
            model=args.model,
            y0=args.y0_L * args.length,
            stroke=args.stroke_L * args.length,
            finger=finger,
            phi0=phi0,
            arrangement=args.arrangement,
        )
    except ParameterError as err:
        raise _as_option(err) from None


def _preload(args) -> float | None:
    """--preload-L in metres, checked in fractions of L (None: simulate's default)."""
    from .sim.report import MAX_PRELOAD_L

    if args.preload_L is None:
        return None
    if not math.isfinite(args.preload_L) or abs(args.preload_L) > MAX_PRELOAD_L:
        raise ParameterError("--preload-L", args.preload_L, f"within +-{MAX_PRELOAD_L:g} (a fraction of L)")
    return args.preload_L * args.length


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
    from .sim import load_mujoco
    from .sim.errors import SimulationError, with_settings_hint

    load_mujoco()
    from .sim.report import simulate_report

    config = _sim_config(args)
    try:
        summary = simulate_report(
            config,
            shape=None if args.object == "none" else args.object,
            settings=_sim_settings(args),
            preload=_preload(args),
            friction=args.friction,
            object_density=args.object_density,
            pulls=not args.no_pulls,
            clip=args.clip,
            gif=args.gif,
            progress=_progress(args.quiet),
        )
    except SimulationError as err:
        raise with_settings_hint(err, "simulate") from None
    if not args.quiet and sys.stderr.isatty():
        sys.stderr.write("\n")
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        for key, value in summary["table"]:
            print(f"{key:<34} {value}")


def _add_design(sub) -> None:
    d = sub.add_parser(
        "design",
        parents=[every_command()],
        help="a gripper for a given object (object 2): search, MuJoCo check, report",
        description="Find the gripper geometry that holds a given object with the most contact "
        "(the exact grip at the grip stroke) within the requirements of a [design] TOML file "
        "(default: the shipped circle-60mm): differential evolution, then a local polish; the best "
        "design is checked in MuJoCo and written with plots and a study file that leafgrip validate "
        "runs. Exit status 1 when no design within the bounds meets the requirements or the MuJoCo "
        "check misses.",
    )
    d.add_argument("file", nargs="?", default=None, help="a design TOML file, or the name of a shipped design")
    d.add_argument("--out", default="design-report", help="report folder (replaced whole once the new one is complete)")
    d.add_argument("--force", action="store_true", help="let --out replace a folder that is not a leafgrip report")
    d.add_argument("--seed", type=int, default=None, help="the search's seed (default: the file's)")
    d.add_argument("--jobs", type=int, default=None, help="worker processes (default: the file's, else one per core)")
    d.add_argument("--no-sim", action="store_true", help="skip the MuJoCo check of the best design")
    d.add_argument("--pareto", action="store_true", help="print the Pareto front of contact, F_z and stress")
    d.add_argument("--quiet", action="store_true", help="no progress on stderr")


def _design(args) -> int:
    from .design.run import run_design, shipped_design

    problem = shipped_design(args.file)
    changes = {}
    if args.seed is not None:
        if args.seed < 0:
            raise ParameterError("--seed", args.seed, ">= 0")
        changes["seed"] = args.seed
    if args.jobs is not None:
        if args.jobs < 1:
            raise ParameterError("--jobs", args.jobs, ">= 1")
        changes["jobs"] = args.jobs
    problem = problem.with_search(**changes) if changes else problem
    if not args.no_sim:
        from .sim import load_mujoco

        load_mujoco()
    say = None if args.quiet else _progress_line()
    result, check, folder = run_design(problem, args.out, simulate=not args.no_sim, progress=say, force=args.force)
    if not args.quiet and sys.stderr.isatty():
        sys.stderr.write("\n")
    from .design.report import summary_text

    print(summary_text(result, check).rstrip())
    if args.pareto:
        print("\nPareto front (contact mm, F_z N, peak stress MPa, model, y0_L, phi0_deg, stroke_L, preload_L, L mm):")
        for e in result.front:
            d = e.design
            print(
                f"  {1e3 * e.contact_length:8.3f} {e.holding_force_z:8.3f} {e.peak_stress / 1e6:8.1f}  "
                f"{d.model} {d.y0_L:.4f} {d.phi0_deg:7.3f} {d.stroke_L:.4f} {d.preload_L:+.5f} {1e3 * d.length:7.2f}"
            )
    print(f"report: {folder}/summary.md, {folder}/design.json")
    return 0 if result.feasible and (check is None or check.passed) else 1


def parser() -> argparse.ArgumentParser:
    """The whole ``leafgrip`` parser: bend, fit, simulate, validate, design."""
    p, sub = build_parser()
    _add_simulate(sub)
    _add_validate(sub)
    _add_design(sub)
    return p


def main(argv=None) -> int:
    """The ``leafgrip`` console script; returns the exit status (EXIT_CODES)."""
    args = parser().parse_args(argv)
    if args.command in ("simulate", "validate", "design"):
        from .sim.errors import SimulationError

        errors = ((SimulationError, 4, "simulation failed"),) + ERRORS
        action = {"simulate": _simulate, "validate": _validate, "design": _design}[args.command]
        return guarded(lambda: action(args), errors, debug=args.debug)
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
