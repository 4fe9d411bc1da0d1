"""``leafgrip design`` as a library call: the search, the MuJoCo check of the best design and the
report (``run_design``); the shipped design files (``shipped_design``)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..analytic.errors import ParameterError
from .problem import DesignProblem, load_design
from .report import SimulationCheck, check_in_mujoco, write_design_report
from .search import DesignResult, search

DEFAULT_DESIGN = "circle-60mm"
"""The embedded default design file (design/designs/circle-60mm.toml)."""


def shipped_designs() -> list[str]:
    return sorted(
        p.name[:-5] for p in resources.files(__package__).joinpath("designs").iterdir() if p.name.endswith(".toml")
    )


def shipped_design(name_or_path: str | None = None) -> DesignProblem:
    """A design file by path, or a shipped one by name (None: the embedded default)."""
    name = DEFAULT_DESIGN if name_or_path is None else str(name_or_path)
    if name in shipped_designs():
        with resources.as_file(resources.files(__package__).joinpath("designs", f"{name}.toml")) as p:
            return load_design(p)
    if not Path(name).exists():
        raise ParameterError("design file", name, f"a TOML file or a shipped design ({', '.join(shipped_designs())})")
    return load_design(name)


def run_design(problem: DesignProblem, out, simulate: bool = True, progress=None, force: bool = False):
    """Search ``problem``, check its best design in MuJoCo (``simulate``; only where one is
    feasible) and write the report into ``out``. Returns (DesignResult, SimulationCheck or None,
    the report folder)."""
    from ..validation.reportdir import ReportFolder

    ReportFolder(out, force).check()  # before the search: a report it could not write is refused now
    say = progress or (lambda text: None)
    result: DesignResult = search(problem, progress=say)
    check: SimulationCheck | None = None
    if simulate and result.feasible:
        say("MuJoCo check of the best design")
        check = check_in_mujoco(result)
    folder = write_design_report(result, out, check, force=force)
    return result, check, folder
