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
