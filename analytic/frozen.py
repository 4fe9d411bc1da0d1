"""Building blocks of leafgrip's typed results: read-only arrays for frozen dataclasses (a result's
arrays cannot be changed through it, unpickled copies included), ``FrozenMap`` for their mappings
and ``TextEnum``, the base of its enums."""

from __future__ import annotations

from collections.abc import Mapping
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


class FrozenMap(Mapping):
    """A read-only mapping over a copy of ``data``: what ``types.MappingProxyType`` gives, but it
    pickles, so that a result travels between processes (``analytic.sweep``)."""

    __slots__ = ("_data",)

    def __init__(self, data=()):
        self._data = dict(data)

    def __getitem__(self, key):
        return self._data[key]

    def __iter__(self):
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __repr__(self) -> str:
        return f"FrozenMap({self._data!r})"

    def __reduce__(self):
        return (FrozenMap, (self._data,))


def freeze_arrays(result) -> None:
    """Make the arrays of the frozen dataclass instance ``result`` read-only (in ``__post_init__``)."""
    for f in fields(result):
        value = getattr(result, f.name)
        frozen = readonly(value)
        if frozen is not value:
            object.__setattr__(result, f.name, frozen)


class ReadOnlyArrays:
    """Base of the results whose ``__post_init__`` calls ``freeze_arrays``: an unpickled copy (a
    result back from a worker process) is read-only too, as unpickling skips ``__post_init__``."""

    def __setstate__(self, state) -> None:
        self.__dict__.update(state)
        freeze_arrays(self)


class TextEnum(str, Enum):
    """An enum whose members are their text: ``Model.CLAMPED_PINNED == "clamped-pinned"``, in
    f-strings and in JSON too; constructing one from text that is no member raises ValueError."""

    def __str__(self) -> str:
        return str.__str__(self)

    def __format__(self, spec: str) -> str:
        return str.__format__(self, spec)
