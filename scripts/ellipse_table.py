"""Print the thesis method against max-contact on the thesis's ellipse cases, as a Markdown table."""

import sys

from leafgrip.analytic.report import ellipse_method_table


def main() -> int:
    print(
        "| model | y0 | phi0 (deg) | d | thesis: contact | a, b (after shrink) | shrink | exit met "
        "| max-contact: contact | a, b |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in ellipse_method_table():
        t, m = r["thesis"], r["max-contact"]
        phi = "-" if r["phi0_deg"] is None else f"{r['phi0_deg']:g}"
        print(
            f"| {r['model']} | {r['y0']:g} | {phi} | {r['stroke']:.2f} | {t['contact_length']:.4f} | "
            f"{t['semi_axes'][0]:.4f}, {t['semi_axes'][1]:.4f} | {t['shrink']:.4f} | "
            f"{'yes' if t['exit_condition_met'] else 'no'} | {m['contact_length']:.4f} | "
            f"{m['semi_axes'][0]:.4f}, {m['semi_axes'][1]:.4f} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
