"""Rewrite tests/data/golden.json from the current code and print what changed."""

import json
import sys
from pathlib import Path

from leafgrip.validation.golden import compare, golden_numbers

PATH = Path(__file__).resolve().parents[1] / "tests" / "data" / "golden.json"


def main() -> int:
    new = golden_numbers()
    old = json.loads(PATH.read_text()) if PATH.exists() else {}
    changes = compare(new, old, rel=0.0)
    print("\n".join(changes) if changes else "no change")
    tmp = PATH.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(new, indent=2, sort_keys=True) + "\n")
    tmp.replace(PATH)
    print(f"wrote {PATH}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
