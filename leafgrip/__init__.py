"""leafgrip: design and validation of compliant grippers whose two fingers are leaf springs.

- ``leafgrip.analytic`` (numpy, scipy): bend lines, ideal objects, the grip condition and its
  predicted contact length and holding forces; the catalogue of strips, elements and the default
  gripper.
- ``leafgrip.sim`` (MuJoCo >= 4.0): the same gripper with elastic rod fingers and the object.
- ``leafgrip.validation``: studies comparing the two, their metrics and reports.
- ``leafgrip.cli``: the ``leafgrip`` command.
- ``leafgrip.sweep(fn, inputs, jobs=..., scheduler=...)``: independent tasks on every core or on a
  Dask cluster, results in input order (``leafgrip.analytic.sweep``).

Layers: analytic <- sim <- validation <- cli; nothing imports upwards (tests/test_layers.py).
"""

import importlib.abc
import importlib.util
import sys
from pathlib import Path

__version__ = "0.3.0"

_SUBPACKAGES = ("analytic", "sim", "validation")
_HERE = Path(__file__).resolve().parent


class _CheckoutFinder(importlib.abc.MetaPathFinder):
    """In a source checkout (this file in ``leafgrip/`` beside ``analytic/``, ``sim/``,
    ``validation/``) the subpackages are those top-level folders, as an install maps them: Python
    finds this folder first when it runs from the checkout (``python -m leafgrip``, ``python -c``),
    and without this its subpackages would be missing."""

    def find_spec(self, fullname, path=None, target=None):
        prefix, _, name = fullname.partition(".")
        if prefix != __name__ or name not in _SUBPACKAGES:
            return None
        folder = _HERE.parent / name
        return importlib.util.spec_from_file_location(
            fullname, folder / "__init__.py", submodule_search_locations=[str(folder)]
        )


if not (_HERE / "analytic").is_dir() and (_HERE.parent / "analytic" / "__init__.py").is_file():
    sys.meta_path.insert(0, _CheckoutFinder())


def __getattr__(name: str):
    """``leafgrip.sweep``: ``leafgrip.analytic.sweep.sweep``, imported when first asked for (so that
    ``import leafgrip`` stays light)."""
    if name == "sweep":
        from .analytic.sweep import sweep

        return sweep
    raise AttributeError(f"module 'leafgrip' has no attribute {name!r}")
