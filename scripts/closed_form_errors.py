"""Print the rod solver's largest differences from the closed-form elastica (strokes 1e-3..0.6 L)."""

import sys

from leafgrip.analytic.report import closed_form_errors


def main() -> int:
    for kind, e in closed_form_errors().items():
        print(
            f"{kind:16s} {e['strokes']} strokes: position {e['position_L']:.1e} L, "
            f"drive force {e['force_rel']:.1e} of the load"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
