"""Views of a validation's typed result: the terminal table, summary.md and report.json's text.
Each reads ``CaseResult`` / ``StudyReport`` and computes nothing of its own."""

from __future__ import annotations

import json
from collections.abc import Sequence

import numpy as np

from .results import METRICS, CaseResult, Metric, StudyReport
from .study import Study, duration_text, makespan

SUMMARY_SCHEMA = "leafgrip-summary/1"


def _pct(v: float | None) -> str:
    return "n/a" if v is None else f"{100 * v:+.2f}%"


NOT_RUN = "-"
"""A metric's cell where the run did not compare it (a quick look runs no pulls: no F_z, no F_x)."""


def table(results: Sequence[CaseResult]) -> list[str]:
    """The terminal table: one row per case and preload, relative differences sim vs analytic."""
    head = (
        f"{'case':32s} {'preload':>8s} {'shape':>9s} {'contact up':>11s} {'contact lo':>11s} "
        f"{'N_total':>9s} {'F_z':>9s} {'F_x':>9s}  ok"
    )
    rows = [head, "-" * len(head)]
    for r in results:
        if r.error is not None:
            rows.append(f"{r.case:32s} {1e3 * r.preload:+8.2f}  failed: {r.error}")
            continue
        m = r.metrics

        def mark(k: str) -> str:
            return " " if k not in m or m[k].passed else "*"

        def pct(k: str) -> str:
            return _pct(m[k].value) if k in m else NOT_RUN

        shape = m["shape_L"].value
        turns = "" if r.simulation is None or r.simulation.monotone else "~"
        rows.append(
            f"{r.case:32s} {1e3 * r.preload:+8.2f} "
            f"{'n/a' if shape is None else f'{100 * shape:8.3f}%'}{mark('shape_L')}"
            f"{_pct(m['contact_length_upper'].value):>10s}{mark('contact_length_upper')}"
            f"{_pct(m['contact_length_lower'].value):>10s}{mark('contact_length_lower')}"
            f"{_pct(m['normal_force_total'].value) + turns:>8s}{mark('normal_force_total')}"
            f"{pct('holding_force_z'):>8s}{mark('holding_force_z')}"
            f"{pct('pullout_force_x'):>8s}{mark('pullout_force_x')}"
            f"  {'yes' if r.passed else 'NO'}"
        )
    rows.append("(* outside its target; preload in mm, shape in % of L; the rest sim / analytic - 1)")
    if any(r.error is None and len(r.metrics) < len(METRICS) for r in results):
        rows.append(f"({NOT_RUN} not compared: a quick look runs no pulls, so no F_z and no F_x)")
    if any(r.simulation is not None and not r.simulation.monotone for r in results):
        rows.append("(~ MuJoCo's N_total is not monotone over its resolutions: its finest value, not extrapolated)")
    rows += [line for r in results for line in held_lines(r)]
    return rows


def held_lines(r: CaseResult) -> list[str]:
    """What a held object needs from its holder, and the triangle's non-rollover check (eq. 33)."""
    out = []
    h = r.holder
    if h is not None and h.mu_needed_analytic is not None and h.mu_needed_simulation is not None:
        out.append(
            f"{r.case}: held at its pose; the holder pushes ({h.analytic[0]:+.3g}, {h.analytic[1]:+.3g}) N "
            f"analytic, ({h.simulation[0]:+.3g}, {h.simulation[1]:+.3g}) N sim: friction alone holds it "
            f"only for mu >= {h.mu_needed_analytic:.3f} / {h.mu_needed_simulation:.3f} "
            f"(case mu {r.friction:g})"
        )
    if r.rollover is not None:
        parts = [
            f"{who} margin {v.margin:+.3g} N ({'holds' if v.holds else 'ROLLS'})"
            for who, v in zip(("analytic", "sim"), r.rollover)
            if v is not None
        ]
        out.append(f"{r.case}: non-rollover (thesis eq. 33): " + ("; ".join(parts) if parts else "no load"))
    return out


def exact_contacts_text(a) -> str:
    """The exact grip's contacts per finger, in words."""
    parts = []
    for finger in ("upper", "lower"):
        cs = [c for c in a.contacts if c["finger"] == finger]
        words = ", ".join(
            f"{c['kind']} on the {c['feature']} at {1e3 * c['s_start']:.2f}"
            + (f"-{1e3 * c['s_end']:.2f}" if c["kind"] == "arc" else "")
            + f" mm, {c['normal_force']:.4g} N"
            for c in cs
        )
        parts.append(f"{finger}: {words or 'no contact'}")
    return "; ".join(parts)


def out_of_plane_line(a) -> str:
    """The exact grip pulled along z: where and in which order its contacts slide, how far the
    object moves and how much the fingers twist (first order)."""
    o = a.out_of_plane
    if not o:
        return "Out of plane: not computed."
    if "error" in o:
        line = f"Out of plane: not solved ({o['error']})."
        if "twist_only" in o:
            line += " " + _out_of_plane_words(o["twist_only"], "the twist's moment alone", ", not compared")
        elif "twist_only_error" in o:
            line += f" With the twist's moment alone fed back: not solved either ({o['twist_only_error']})."
        return line
    return _out_of_plane_words(o, "the twist's moment")


def _out_of_plane_words(o, fed: str, note: str = "") -> str:
    """One out-of-plane summary (``phases._out_of_plane_summary``) in words: ``fed``, what was fed
    back into the grip; ``note`` after its heading."""
    first = o["slips"][0]
    return (
        f"Out of plane{note} ({o['torsion']} torsion, {fed} fed back in {o['feedback_iterations']} "
        f"iterations): the contacts slide one after another, the first ({first['finger']}, "
        f"{1e3 * first['s']:.2f} mm) at {first['force_z']:.4g} N, the last at F_z = {o['force_z']:.4g} N "
        f"(mu N at slip, N {o['normal_force_slip']:.4g} N: {100 * o['rise']:+.2f}% on the planar "
        f"{o['planar_force_z']:.4g} N) with the object {1e6 * o['z_slip']:.1f} um along z; the fingers twist "
        f"up to {1e3 * o['max_twist'][0]:.1f} / {1e3 * o['max_twist'][1]:.1f} mrad; initial stiffness "
        f"{o['stiffness_z']:.3g} N/m."
    )


def reference_lines(r: CaseResult) -> list[str]:
    """Why the metrics compare with the discrete grip, where they do."""
    a = r.analytic
    if a is None or a.reference == "exact":
        return []
    k = max(a.admissibility.get("pose_stiffness") or [float("nan")])
    return [
        f"The exact grip's equilibrium is unstable (largest pose stiffness {k:+.4g}, positive: a "
        "disturbed object moves away), so the metrics compare with the discrete grip extrapolated."
    ]


def fz_line(m: Metric, elements: int) -> str:
    """How the simulated F_z came about: the z pull's criterion, the force against mu N of the grip,
    and against mu N where it was read (the pull drags the fingers along z, which changes N)."""
    d = m.details
    if d.get("sliding_ratio") is None:
        return f"F_z: MuJoCo ({elements} elements): {d.get('criterion') or 'no z pull'}."
    line = f"F_z: MuJoCo ({elements} elements), {d['criterion']}: {d['sliding_ratio']:.3f} mu N of the grip"
    if d.get("coulomb_ratio") is not None:
        line += (
            f"; N there was {d['normal_force_change']:+.1%} off the grip's, so the force is "
            f"{d['coulomb_ratio']:.3f} mu N at that moment"
        )
    return line + "."


READING_GUIDE = (
    "How to read it: each row compares the MuJoCo grip with the analytic prediction of the same grip "
    "(same stroke, the object's pose found by both). The analytic side is the exact grip (contact arcs "
    "and points as unknowns of the rods' boundary-value problem, no elements); the discrete grip is run "
    "beside it as a cross-check, and stands in for it only where the exact grip's equilibrium is "
    "unstable (a free object that turns away when disturbed: the case says so). Shape compares the "
    "finest simulation with it; contact lengths and N_total compare the simulation extrapolated to "
    "infinitely many elements (Richardson, the order observed over the resolutions) with it. F_z is the "
    "finest simulation run's sliding force along z, carried to the extrapolated N by Coulomb's law, "
    "against the analytic out-of-plane prediction (mu N at slip, with the fingers' twist and their "
    "shorter projection fed back into the grip; the planar mu N where that has no fixed point, said "
    "so); F_x compares the finest simulation's pull-out along -x with the analytic pull-out on the exact "
    "grip (on the discrete grip where the exact one cannot be followed as far as the strip's yield), "
    "up to where the strip yields, as a number only where both let the object out (a jam in both "
    "agrees; an analytic solver failure before yield is a miss). Plots and the clip of each run are "
    "in its folder."
)


def markdown(report: StudyReport, beside: dict | None = None) -> str:
    """summary.md: the table, then per case its metrics, the numbers behind them and its plots
    (``beside``: another finger model's report.json, whose runs are set beside these first:
    ``side_by_side``)."""
    lines = [
        "# leafgrip validation report",
        "",
        f"Study: `{report.study['source']}`; {len(report.results)} runs; "
        f"all within targets: **{'yes' if report.passed else 'no'}**.",
        "",
        *([f"**{quick_text(report)}**", ""] if report.study.get("quick") else []),
        READING_GUIDE,
        "",
        "```",
        *table(report.results),
        "```",
        "",
    ]
    if beside is not None:
        lines += ["## Finger models side by side", "", "```", *side_by_side(report, beside), "```", ""]
    for r in report.results:
        title = f"## {r.case}, preload {1e3 * r.preload:+.3f} mm"
        if r.error is not None:
            lines += [title, "", f"Failed: {r.error}", ""]
            continue
        assert r.analytic is not None and r.simulation is not None
        lines += [title, "", "| metric | sim vs analytic | target | within |", "|---|---|---|---|"]
        for k, m in r.metrics.items():
            v = "n/a" if m.value is None else (f"{100 * m.value:.3f}% of L" if k == "shape_L" else _pct(m.value))
            lines.append(f"| {k} | {v} | {100 * m.target:g}% | {'yes' if m.passed else 'no'} |")
        lines += [
            "",
            *run_text(r),
            *(["", "Notices:", *(f"- {n}" for n in r.notices)] if r.notices else []),
            "",
            " ".join(f"![{alt}]({r.folder}/{name})" for name, alt in PLOTS if name in r.files),
            *([f"Clip: [{r.folder}/clip.mp4]({r.folder}/clip.mp4)"] if "clip.mp4" in r.files else []),
            "",
        ]
    return "\n".join(lines)


def load_beside(path) -> dict:
    """The report.json of another report (its folder or the file) to set beside this one's runs;
    ParameterError naming ``--beside`` for one that is missing, not a leafgrip report or of another
    schema."""
    from pathlib import Path

    from ..analytic.errors import ParameterError
    from .results import REPORT_SCHEMA

    p = Path(path)
    p = p / "report.json" if p.is_dir() else p
    try:
        other = json.loads(p.read_text())
    except (OSError, ValueError) as err:
        raise ParameterError("--beside", str(path), "a validation report folder or its report.json", str(err)) from None
    if not isinstance(other, dict) or other.get("schema") != REPORT_SCHEMA:
        got = other.get("schema") if isinstance(other, dict) else type(other).__name__
        raise ParameterError("--beside", str(path), f"a report of schema {REPORT_SCHEMA} (it has {got!r})")
    return other


def side_by_side(report: StudyReport, other: dict) -> list[str]:
    """This report's simulated runs beside another's of the same case and preload (another finger
    model, ``SimSettings.fingers``), at the finest resolution both ran: N_total, each contact
    length, and F_z and F_x where both pulled; the difference relative to the other's."""
    mine = report.settings.get("fingers", "flex")
    theirs = other.get("settings", {}).get("fingers", "flex")
    head = (
        f"{'case':32s} {'preload':>8s} {'el.':>4s} {'N ' + mine:>10s} {'N ' + theirs:>10s} {'diff':>8s} "
        f"{'contact up':>10s} {'contact lo':>10s} {'F_z':>8s} {'F_x':>8s}"
    )
    rows = [f"{mine} fingers (this report) beside {theirs} fingers ({other.get('study', {}).get('source', '?')})"]
    rows += [head, "-" * len(head)]
    runs = {(o["case"], round(o["preload"], 12)): o for o in other.get("results", []) if "simulation" in o}
    for r in report.results:
        o = runs.get((r.case, round(r.preload, 12)))
        if r.error is not None or r.simulation is None or o is None:
            rows.append(f"{r.case:32s} {1e3 * r.preload:+8.2f}  not in both")
            continue
        sim, osim = r.simulation, o["simulation"]
        common = sorted(set(sim.elements) & set(osim["elements"]))
        if not common:
            rows.append(f"{r.case:32s} {1e3 * r.preload:+8.2f}  no resolution in both")
            continue
        n = common[-1]
        i, j = sim.elements.index(n), osim["elements"].index(n)
        a, b = sim.normal_force_total[i], osim["normal_force_total"][j]
        contact = [_ratio(x, y) for x, y in zip(sim.contact_lengths[i], osim["contact_lengths"][j])]
        fz = _ratio(sim.holding_force_z_reported, osim.get("holding_force_z_reported"))
        fx = _ratio(sim.pullout_force_x_reported, osim.get("pullout_force_x_reported"))
        rows.append(
            f"{r.case:32s} {1e3 * r.preload:+8.2f} {n:4d} {a:10.4g} {b:10.4g} {_pct(_ratio(a, b)):>8s} "
            f"{_pct(contact[0]):>10s} {_pct(contact[1]):>10s} {_pct(fz):>8s} {_pct(fx):>8s}"
        )
    rows.append(f"(preload in mm, N in N, el.: elements per finger; diff, contacts, F_z, F_x: {mine} / {theirs} - 1)")
    return rows


def _ratio(a, b) -> float | None:
    return None if a is None or b is None or b == 0 else a / b - 1.0


def quick_text(report: StudyReport) -> str:
    """What a quick look is, for its report."""
    return (
        f"A quick look (--quick): the grip only, {report.study['elements']} elements, no convergence runs, no "
        "pulls (no F_z, no F_x), one preload per case, no clips. Its numbers are not converged: a miss may be the "
        "resolution's, and a pass proves nothing."
    )


PLOTS = (
    ("grip.png", "grip"),
    ("contact_force.png", "contact pressure"),
    ("pullout.png", "pull-out"),
    ("convergence.png", "convergence"),
    ("final.png", "final frame"),
)
"""A run's figures in report.html, in order, with their alt texts."""

_HTML_STYLE = """
body { font-family: sans-serif; max-width: 1200px; margin: 1em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }
th { background: #eee; cursor: pointer; }
td:first-child, th:first-child { text-align: left; }
td.miss { background: #fdd; font-weight: bold; }
td.pass { background: #dfd; }
.banner { background: #ffd; padding: 0.5em; border: 1px solid #cc8; }
figure { display: inline-block; margin: 0.3em; }
figure img { max-width: 560px; border: 1px solid #ccc; }
video { max-width: 560px; }
"""

_HTML_SORT = """
document.querySelectorAll("table.sortable th").forEach((th, col) => th.addEventListener("click", () => {
  const body = th.closest("table").tBodies[0];
  const key = (r) => { const t = r.cells[col].dataset.v ?? r.cells[col].textContent; const n = parseFloat(t);
    return isNaN(n) ? t : n; };
  const up = th.dataset.up !== "1"; th.dataset.up = up ? "1" : "0";
  [...body.rows].sort((a, b) => (key(a) > key(b) ? 1 : key(a) < key(b) ? -1 : 0) * (up ? 1 : -1))
    .forEach((r) => body.appendChild(r));
}));
"""

TABLE_METRICS = (
    ("shape_L", "shape (% of L)"),
    ("contact_length_upper", "contact up"),
    ("contact_length_lower", "contact lo"),
    ("normal_force_total", "N_total"),
    ("holding_force_z", "F_z"),
    ("pullout_force_x", "F_x"),
)


def run_anchor(r: CaseResult) -> str:
    """The id of a run's section in report.html."""
    return "run-" + "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in r.folder)


def html_report(report: StudyReport, read) -> str:
    """report.html: one self-contained page (plots embedded as PNG data, the clip as an MP4 that
    plays in the page): the table (sortable by a click on a column; each case linked to its
    section), the notices, and per run its metrics, the numbers behind them and its figures.
    ``read(path)``: the bytes of a file of the report folder (a run's ``folder/name``), or None."""
    from base64 import b64encode
    from html import escape

    def data(path: str, kind: str) -> str | None:
        blob = read(path)
        return None if blob is None else f"data:{kind};base64,{b64encode(blob).decode('ascii')}"

    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8"><title>leafgrip validation report</title>',
        f"<style>{_HTML_STYLE}</style></head><body>",
        "<h1>leafgrip validation report</h1>",
        f"<p>Study: <code>{escape(str(report.study.get('source', '')))}</code>; {len(report.results)} runs; all "
        f"within targets: <strong>{'yes' if report.passed else 'no'}</strong>. Relative differences are "
        "sim / analytic - 1, SI units.</p>",
    ]
    if report.study.get("quick"):
        out.append(f'<p class="banner">{escape(quick_text(report))}</p>')
    out.append(f"<p>{escape(READING_GUIDE)}</p>")
    head = "".join(f"<th>{escape(t)}</th>" for t in ("case", "preload (mm)", *(n for _, n in TABLE_METRICS), "ok"))
    out += ['<table class="sortable" id="results"><thead><tr>', head, "</tr></thead><tbody>"]
    for r in report.results:
        cells = [f'<td><a href="#{run_anchor(r)}">{escape(r.case)}</a></td>', f"<td>{1e3 * r.preload:+.3f}</td>"]
        if r.error is not None:
            cells.append(f'<td class="miss" colspan="{len(TABLE_METRICS) + 1}">failed: {escape(r.error)}</td>')
        else:
            for key, _ in TABLE_METRICS:
                if key not in r.metrics:
                    cells.append(f"<td>{NOT_RUN}</td>")
                    continue
                m = r.metrics[key]
                v = m.value
                text = "n/a" if v is None else (f"{100 * v:.3f}" if key == "shape_L" else f"{100 * v:+.2f}%")
                sort = "" if v is None else f' data-v="{abs(v):.6g}"'
                cells.append(f'<td class="{"pass" if m.passed else "miss"}"{sort}>{text}</td>')
            cells.append(f'<td class="{"pass" if r.passed else "miss"}">{"yes" if r.passed else "NO"}</td>')
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</tbody></table>")
    notices = [(r, n) for r in report.results for n in r.notices]
    if notices:
        out.append("<h2>Notices</h2><ul>")
        out += [f'<li><a href="#{run_anchor(r)}">{escape(r.case)}</a>: {escape(n)}</li>' for r, n in notices]
        out.append("</ul>")
    for r in report.results:
        out.append(f'<h2 id="{run_anchor(r)}">{escape(r.case)}, preload {1e3 * r.preload:+.3f} mm</h2>')
        if r.error is not None:
            out.append(f"<p>Failed: {escape(r.error)}</p>")
            continue
        out.append("<table><thead><tr><th>metric</th><th>sim vs analytic</th><th>target</th><th>within</th>")
        out.append("</tr></thead><tbody>")
        for k, m in r.metrics.items():
            v = "n/a" if m.value is None else (f"{100 * m.value:.3f}% of L" if k == "shape_L" else _pct(m.value))
            out.append(
                f'<tr><td>{escape(k)}</td><td class="{"pass" if m.passed else "miss"}">{v}</td>'
                f"<td>{100 * m.target:g}%</td><td>{'yes' if m.passed else 'no'}</td></tr>"
            )
        out.append("</tbody></table>")
        out += [f"<p>{escape(line)}</p>" for line in run_text(r)]
        if r.notices:
            out += ["<p>Notices:</p><ul>", *(f"<li>{escape(n)}</li>" for n in r.notices), "</ul>"]
        for name, alt in PLOTS:
            src = data(f"{r.folder}/{name}", "image/png") if name in r.files else None
            if src is not None:
                out.append(
                    f'<figure><img src="{src}" alt="{escape(alt)}"><figcaption>{escape(alt)}</figcaption></figure>'
                )
        clip = data(f"{r.folder}/clip.mp4", "video/mp4") if "clip.mp4" in r.files else None
        if clip is not None:
            out.append(
                f'<figure><video controls loop muted src="{clip}"></video><figcaption>clip</figcaption></figure>'
            )
    out += [f"<script>{_HTML_SORT}</script>", "</body></html>"]
    return "\n".join(out)


def run_text(r: CaseResult) -> list[str]:
    """The numbers behind one run's metrics, a line each (summary.md's and report.html's)."""
    assert r.analytic is not None and r.simulation is not None
    a, s = r.analytic, r.simulation
    d = a.discrete
    return [
        f"N_total: exact grip {a.normal_force_total:.6g} N ({exact_contacts_text(a)}); discrete grip "
        f"{', '.join(f'{v:.4g}' for v in d.normal_force_total)} N at {list(d.elements)} elements "
        f"(extrapolated {d.normal_force_extrapolated:.4g} N); MuJoCo "
        f"{', '.join(f'{v:.4g}' for v in s.normal_force_total)} N at {list(s.elements)} elements.",
        *reference_lines(r),
        *(
            [fz_line(r.metrics["holding_force_z"], s.elements[-1]), out_of_plane_line(a)]
            if "holding_force_z" in r.metrics
            else ["F_z: no pulls in a quick look."]
        ),
        f"Pull-out: {r.metrics['pullout_force_x'].note}." if "pullout_force_x" in r.metrics else "Pull-out: not run.",
        *[f"{line}." for line in held_lines(r)],
        "Strength: "
        + ", ".join(f"{k} {v.max_stress / 1e6:.0f} MPa (margin {v.margin:.2f})" for k, v in r.strength.items())
        + ".",
    ]


def notice_lines(results: Sequence[CaseResult]) -> list[str]:
    """The terminal's notices after the table: each run's ``notices``, one line each."""
    out = [f"{r.case} {1e3 * r.preload:+.2f} mm: {n}" for r in results for n in r.notices]
    return ["notices:", *(f"  {line}" for line in out)] if out else []


def case_list(study: Study, workers: int = 1) -> list[str]:
    """``leafgrip validate --list``: the study's cases with their shapes, preloads (mm) and
    estimated wall times on this project's 2-core machine, and the whole study's one after another
    and, with ``workers`` > 1, on that many (its runs' phases as tasks, longest first: ``makespan``)."""
    head = f"{'case':32s} {'model':16s} {'shape':10s} {'pose':5s} {'preloads (mm)':>18s} {'estimate':>9s}"
    rows = [head, "-" * len(head)]
    for c in study.cases:
        pre = ", ".join(f"{1e3 * p:+.2f}" for p in c.preloads)
        est = duration_text(study.run_estimate(c) * len(c.preloads))
        rows.append(f"{c.name:32s} {str(c.config.model):16s} {c.shape:10s} {c.pose:5s} {pre:>18s} {est:>9s}")
    total = f"{study.runs} runs, about {duration_text(study.estimated_seconds())} in all"
    if workers > 1 and study.runs > 1:
        phases = [t for c in study.cases for _ in c.preloads for t in study.phase_estimates(c)]
        total = (
            f"{study.runs} runs: about {duration_text(study.estimated_seconds())} one after another, "
            f"about {duration_text(makespan(phases, workers))} on {workers} workers (--jobs {workers})"
        )
    rows.append(total + (" (quick look: coarse, not converged)" if study.quick_look else ""))
    return rows


def summary_json(report: StudyReport) -> str:
    """summary.json: one entry per run (its metrics' values, targets and passes, whether it
    passed, why not, its notices), beside the full report.json (schema SUMMARY_SCHEMA)."""
    runs = []
    for r in report.results:
        failing = [f"{k}: {m.note}" if m.note else k for k, m in r.metrics.items() if not m.passed]
        runs.append(
            {
                "case": r.case,
                "preload_m": r.preload,
                "folder": r.folder,
                "pass": r.passed,
                "reason": r.error if r.error is not None else ("; ".join(failing) or None),
                "metrics": {k: {"value": m.value, "target": m.target, "pass": m.passed} for k, m in r.metrics.items()},
                "notices": list(r.notices),
            }
        )
    out = {
        "schema": SUMMARY_SCHEMA,
        "report_schema": report.schema,
        "source": report.study.get("source", ""),
        "quick": bool(report.study.get("quick", False)),
        "units": "SI (m, N); metric values are relative (sim / analytic - 1), shape_L in L",
        "pass": report.passed,
        "runs": runs,
    }
    return json.dumps(out, indent=2, default=_json_default)


def _json_default(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(type(o).__name__)


def report_json(report: StudyReport) -> str:
    """report.json's text (schema ``report.schema``, docs/report-schema.md)."""
    return json.dumps(report.to_json(), indent=2, default=_json_default)
