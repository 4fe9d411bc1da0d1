"""Build the API reference of every leafgrip module from its docstrings (pdoc) into a folder."""

import argparse
import pkgutil
import sys
from pathlib import Path

import pdoc

import leafgrip
import leafgrip.analytic
import leafgrip.sim
import leafgrip.validation


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("out", type=Path, help="output folder (HTML)")
    out = p.parse_args().out
    for name in leafgrip.sim.__all__:  # the simulation's lazily imported names, loaded for pdoc to see
        getattr(leafgrip.sim, name)
    modules = ["leafgrip", "leafgrip.cli"]
    for package in (leafgrip.analytic, leafgrip.sim, leafgrip.validation):
        modules += [package.__name__] + [m.name for m in pkgutil.iter_modules(package.__path__, package.__name__ + ".")]
    pdoc.pdoc(*modules, output_directory=out)
    print(f"{len(modules)} modules documented in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
