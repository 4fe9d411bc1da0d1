"""The layers, read from the source: analytic (numpy, scipy, numba) <- sim (mujoco) <- validation <-
design <- cli.
No module imports a layer above its own, and analytic never imports mujoco."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = {"analytic": 0, "sim": 1, "validation": 2, "design": 3, "cli": 4}
FOLDERS = {"analytic": "analytic", "sim": "sim", "validation": "validation", "design": "design"}


def _imports(path: Path, package: str):
    """(line, leafgrip layer or module name) of every import in ``path`` (module of ``package``)."""
    tree = ast.parse(path.read_text(), str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                yield node.lineno, node.module or ""
            else:
                own = ["leafgrip"] + ([package] if package else [])  # the module's package
                base = ".".join(own[: len(own) - (node.level - 1)])
                yield node.lineno, f"{base}.{node.module}" if node.module else base


def _layer(name: str):
    parts = name.split(".")
    if parts[0] != "leafgrip" or len(parts) < 2:
        return None
    return LAYERS.get(parts[1])


def _modules():
    for package, folder in FOLDERS.items():
        for path in sorted((ROOT / folder).rglob("*.py")):
            yield package, path
    yield "cli", ROOT / "leafgrip" / "cli.py"


@pytest.mark.parametrize("package, path", list(_modules()), ids=lambda v: v if isinstance(v, str) else v.name)
def test_no_module_imports_a_layer_above_its_own(package, path):
    own = LAYERS[package]
    for line, name in _imports(path, package if package != "cli" else ""):
        layer = _layer(name)
        assert layer is None or layer <= own, f"{path.relative_to(ROOT)}:{line} imports {name}"
        assert not name.startswith(("analytic", "sim", "validation", "design")), (
            f"{path.relative_to(ROOT)}:{line} imports {name}: use the leafgrip namespace (or a relative import)"
        )
        if package == "analytic":
            assert name.split(".")[0] != "mujoco", f"{path.relative_to(ROOT)}:{line} imports mujoco"


def test_the_reader_sees_relative_imports():
    """The test itself: a relative import in sim resolves to leafgrip.analytic, one layer down."""
    names = [n for _, n in _imports(ROOT / "sim" / "objects.py", "sim")]
    assert "leafgrip.analytic.contact" in names
