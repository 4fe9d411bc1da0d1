"""Building blocks of leafgrip's typed results: read-only arrays for frozen dataclasses (a result's
arrays cannot be changed through it) and ``TextEnum``, the base of its enums."""

from __future__ import annotations

from dataclasses import fields
from enum import Enum

import numpy as np


def readonly(value):
    """``value`` with every numpy array in it (itself, or the items of a tuple) replaced by a
    read-only view: the result cannot be changed through it, while whoever made the array keeps
    a writeable one."""
    if isinstance(value, np.ndarray):
        view = value.view()
        view.flags.writeable = False
        return view
    if isinstance(value, tuple):
        return tuple(readonly(v) for v in value)
    return value


def freeze_arrays(result) -> None:
    """Make the arrays of the frozen dataclass instance ``result`` read-only (in ``__post_init__``)."""
    for f in fields(result):
        value = getattr(result, f.name)
        frozen = readonly(value)
        if frozen is not value:
            object.__setattr__(result, f.name, frozen)


class TextEnum(str, Enum):
    """An enum whose members are their text: ``Model.CLAMPED_PINNED == "clamped-pinned"``, in
    f-strings and in JSON too; constructing one from text that is no member raises ValueError."""

    def __str__(self) -> str:
        return str.__str__(self)

    def __format__(self, spec: str) -> str:
        return str.__format__(self, spec)
