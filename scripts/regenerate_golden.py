"""Rewrite tests/data/golden.json and tests/data/flex_reference.json (the flex fingers' grip that the
cable fingers' tests compare with) from the current code, and print what changed. Needs mujoco >= 4."""

import json
import sys
from pathlib import Path

from leafgrip.validation.golden import compare, flex_reference, golden_numbers

DATA = Path(__file__).resolve().parents[1] / "tests" / "data"


def main() -> int:
    for name, numbers in (("golden.json", golden_numbers), ("flex_reference.json", flex_reference)):
        path = DATA / name
        new = numbers()
        old = json.loads(path.read_text()) if path.exists() else {}
        changes = compare(new, old, rel=0.0)
        print("\n".join(changes) if changes else f"{name}: no change")
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(new, indent=2, sort_keys=True) + "\n")
        tmp.replace(path)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
