"""Output files checked before the work that fills them: a plot, a clip or a report that cannot be
written is refused before a long run, not after it."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .errors import EnvironmentProblem, ParameterError


def probe_folder(folder: str | Path, name: str) -> Path:
    """``folder`` if a file can be created in it (tried: permission bits say nothing for root or on a
    read-only mount); EnvironmentProblem naming ``name`` and the folder if not."""
    folder = Path(folder)
    try:
        fd, tmp = tempfile.mkstemp(prefix=".leafgrip-probe.", dir=folder)
    except OSError as err:
        raise EnvironmentProblem(
            f"{name} {str(folder)!r}", f"cannot write there ({err.strerror or err})", "choose a writable folder"
        ) from None
    os.close(fd)
    os.unlink(tmp)
    return folder


def check_output_file(path: str | Path, name: str, suffixes: tuple[str, ...]) -> Path:
    """An output file path that can be written: its extension one of ``suffixes`` (lower case,
    with the dot), not an existing folder, its folder existing and writable. ParameterError for a
    bad path, EnvironmentProblem for a folder this machine cannot write."""
    text = str(path)
    if not text.strip():
        raise ParameterError(name, text, "a file path (an empty value, e.g. an unset shell variable?)")
    path = Path(text)
    if path.suffix.lower() not in suffixes:
        raise ParameterError(name, text, f"a path ending in {' or '.join(suffixes)} (the extension decides the format)")
    if path.is_dir():
        raise ParameterError(name, text, "a file path, not an existing folder")
    parent = path.parent
    if not parent.is_dir():
        what = "a file" if parent.exists() else "missing"
        raise ParameterError(name, text, f"in an existing folder ({str(parent)!r} is {what})")
    probe_folder(parent, name)
    return path
