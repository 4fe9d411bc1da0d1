"""Errors of the simulation: a run that cannot give a trustworthy number says why, where and what to change."""

from __future__ import annotations


class SimulationError(RuntimeError):
    """A simulation that went wrong (NaN, a MuJoCo warning, a violated constraint, penetration,
    no settling, the wrong buckling branch). ``what`` is the diagnosis, ``where`` the constraint or
    body by name, ``advice`` what to change; ``value`` the offending number where there is one."""

    def __init__(self, what: str, where: str, advice: str, value: float | None = None):
        self.what = what
        self.where = where
        self.advice = advice
        self.value = value
        super().__init__(f"{what} at {where}: {advice}")


SETTINGS_HINT = {
    "simulate": "simulation settings are set with --sim-setting NAME=VALUE",
    "validate": "simulation settings are set in the study's [simulation] table",
}
"""How each command sets the SimSettings fields that an error's advice may name."""


def with_settings_hint(err: SimulationError, command: str) -> SimulationError:
    """``err`` with a note on how ``command`` sets the simulation settings its advice names (the
    advice names SimSettings fields, which are no command-line options)."""
    from dataclasses import fields

    from .settings import SimSettings

    if not any(f.name in err.advice for f in fields(SimSettings)) or SETTINGS_HINT[command] in err.advice:
        return err
    return SimulationError(err.what, err.where, f"{err.advice}; {SETTINGS_HINT[command]}", err.value)
