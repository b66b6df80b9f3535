"""Several designs side by side (``strainwave compare``): a table of the key figures and checks with
the best of each row marked, the FS and CS teeth overlaid, the clearance against phi of all of them in
one plot, and the contact intervals. The HTML is self-contained like the report (inline SVG, no
scripts, no external links); the JSON (:func:`compare_dict`) is strict, n/a figures as ``null``.

A figure is best where it beats the others by more than the figures' accuracy
(:data:`strainwave.design.results.FIGURE_ACCURACY`: 1e-6 mm, 1e-4 deg, and for a % of the quarter wave
1e-4 deg of its 90; what a run with every grid refined 4x agrees to, benchmarks/bench_evaluate.py):
values within it of the best tie with it, and a row where every value ties has no best. "checks
passed" counts the passes of the checks that apply to a design, the others named as n/a ("1 of 4
(5 n/a)"); the tooth families judge different checks, so the counts are not ranked: the row marks the
designs that pass every check that applies to them (:data:`CHECKS_LEGEND`).

A pancake drive's dynamic spline is a column of its own (``strainwave compare`` adds it beside the
drive's CS, named "NAME dynamic spline (Z_D = Z_R = N)"); rows and figures that name the mating
spline then say "CS / DS", and each profile is labelled with its own.

The overlay uses each design's pitch frame: x along the pitch line from the FS tooth axis (CS space
axis), y radial from the gear's own pitch circle (FS: y_r - (r2 - r); CS: R - r_G along the space
axis), so teeth of drives with different radii lie on one drawing.
"""

from __future__ import annotations

import html
import math

import numpy as np

from strainwave.design.results import FIGURE_ACCURACY, check_counts, evaluation_dict, jsonable
from strainwave.outputs.exports_csv import cs_points, fs_points
from strainwave.outputs.figure_common import new_figure
from strainwave.outputs.spline_names import CIRCULAR

#: (figure key, label, unit, which is best: +1 the largest, -1 the smallest, 0 none); "{cs}" is the
#: mating spline (:func:`splines_named`).
ROWS = (
    ("fs_tip_thickness_mm", "FS tip thickness", "mm", +1),
    ("meshing_start_deg", "meshing start", "deg", +1),
    ("meshing_area_percent", "meshing area", "%", +1),
    ("contact_percent", "contact on the quarter wave", "%", +1),
    ("min_clearance_mm", "smallest clearance (negative: penetration)", "mm", +1),
    ("max_clearance_in_meshing_zone_mm", "largest clearance while meshing", "mm", -1),
    ("gap_addendum_outside_mm", "E_A outside E_D", "mm", -1),
    ("gap_dedendum_outside_mm", "E_D outside E_A", "mm", -1),
    ("edge_contact_radial_extent_mm", "{cs} flank formed by the FS tip corner", "mm", -1),
    ("minor_axis_tip_clearance_mm", "minor-axis tip clearance", "mm", +1),
)


#: What the mark on the "checks passed" row means, in every table's legend.
CHECKS_LEGEND = ("checks passed: marked where a design passes every check that applies to it, none where "
                 "every design does (the tooth families judge different checks, so the counts are not ranked)")


def splines_named(evs) -> str:
    """The mating splines of ``evs`` as a row or title names them: "CS", or "CS / DS" where a column is
    a pancake's dynamic spline."""
    names = dict.fromkeys(ev.design.drive.mating_spline for ev in evs)
    return " / ".join(sorted(names, key=lambda n: n != CIRCULAR.abbreviation))


def _number(value):
    if isinstance(value, bool) or value is None:
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _best(nums: list, sense: int, tie: float) -> list[int]:
    """Indices of the values within ``tie`` of the largest (``sense`` +1) or smallest (-1) known
    value; none where every known value is within it (nothing stands out) or ``sense`` is 0."""
    known = [v for v in nums if v is not None]
    if not known or sense == 0:
        return []
    lead = max(known) if sense > 0 else min(known)
    best = [i for i, v in enumerate(nums) if v is not None and abs(v - lead) <= tie]
    return [] if len(best) == len(known) else best


def _checks_passed(ev) -> tuple[bool, str]:
    """Whether ``ev`` passes every check (an n/a check is held as passed), and the cell counting the
    passes among the checks that apply: "1 of 4 (5 n/a)"."""
    passed, applicable, na = check_counts(ev.checks)
    return ev.passed, f"{passed} of {applicable}" + (f" ({na} n/a)" if na else "")


def table(evs) -> list[dict]:
    """One row per figure and check: label, unit, the values (None where n/a), and the indices of the
    best (module doc)."""
    rows = []
    cs = splines_named(evs)
    for key, label, unit, sense in ROWS:
        nums = [_number(ev.figures.get(key)) for ev in evs]
        rows.append({"label": label.format(cs=cs), "unit": unit, "values": nums, "best": _best(nums, sense, FIGURE_ACCURACY[unit])})
    rows.append({"label": "contact intervals", "unit": "deg",
                 "values": [", ".join(f"{a:.2f}-{b:.2f}" for a, b in ev.figures["contact_intervals_deg"]) or "none"
                            for ev in evs], "best": []})
    every, cells = zip(*(_checks_passed(ev) for ev in evs))
    rows.append({"label": "checks passed", "unit": "", "values": list(cells),
                 "best": _best([float(e) for e in every], +1, 0)})
    names = []
    for ev in evs:
        names += [c.name for c in ev.checks if c.name not in names]
    for name in names:
        cells = []
        for ev in evs:
            c = next((c for c in ev.checks if c.name == name), None)
            cells.append("-" if c is None else c.verdict)
        rows.append({"label": f"check: {name}", "unit": "", "values": cells, "best": []})
    return rows


def compare_dict(evs, sources, command: list[str] | None) -> dict:
    """The comparison as JSON types (what ``compare --json`` writes): the design names, the
    :func:`table` and every design's evaluation in the layout of ``design --json``, with its source
    (``sources``: one :class:`~strainwave.design.results.InputSource` or None a design) and the
    ``command`` line (None: not recorded)."""
    return jsonable({"designs": [ev.design.name for ev in evs], "table": table(evs),
                     "evaluations": [evaluation_dict(ev, s, command) for ev, s in zip(evs, sources)]})


def _cell(value) -> str:
    if value is None:
        return "n/a"
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def text_table(evs) -> str:
    """The comparison table as plain text; the best value of each row is starred."""
    rows = table(evs)
    width = max(len(r["label"]) + len(r["unit"]) + 3 for r in rows)
    names = [ev.design.name for ev in evs]
    col = max(14, *(len(n) + 1 for n in names))
    lines = [" " * width + "".join(f"{n:>{col}s}" for n in names)]
    for r in rows:
        label = f"{r['label']} ({r['unit']})" if r["unit"] else r["label"]
        cells = [(_cell(v) + ("*" if i in r["best"] else " ")) for i, v in enumerate(r["values"])]
        lines.append(f"{label:{width}s}" + "".join(f"{c:>{col}s}" for c in cells))
    lines.append(f"* best in the row; {CHECKS_LEGEND}")
    return "\n".join(lines)


def markdown_table(evs) -> str:
    """The comparison table as Markdown (for a README), the best value of each row in bold, and its legend."""
    rows = table(evs)
    out = ["| | " + " | ".join(ev.design.name for ev in evs) + " |", "|---|" + "---|" * len(evs)]
    for r in rows:
        label = f"{r['label']} ({r['unit']})" if r["unit"] else r["label"]
        cells = [f"**{_cell(v)}**" if i in r["best"] else _cell(v) for i, v in enumerate(r["values"])]
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    out += ["", f"Bold: best in the row; {CHECKS_LEGEND}."]
    return "\n".join(out)


def profiles_figure(evs):
    """FS teeth and CS spaces of every design in one pitch frame (module doc)."""
    fig = new_figure(9.0, 6.0)
    ax = fig.add_subplot()
    colours = [f"C{k}" for k in range(10)]
    for k, ev in enumerate(evs):
        d = ev.design.drive
        fs = np.concatenate([p for p, _, _ in fs_points(ev.fs, 0.005)])
        fs_xy = np.stack([fs[:, 0], np.hypot(fs[:, 0], fs[:, 1]) - d.fs_pitch_radius], -1)
        cs = np.concatenate([p for p, _, _ in cs_points(ev, 0.005)])
        cs_xy = np.stack([cs[:, 0], np.hypot(cs[:, 0], cs[:, 1]) - d.cs_pitch_radius], -1)
        c = colours[k % len(colours)]
        ax.plot(*fs_xy.T, color=c, lw=1.4, label=f"{ev.design.name}: FS tooth")
        ax.plot(*cs_xy.T, color=c, lw=1.0, ls="--", label=f"{ev.design.name}: {d.mating_spline} space")
    ax.axhline(0.0, color="k", lw=0.6, ls="-.")
    ax.set_aspect("equal")
    ax.set_xlabel("x along the pitch circle from the tooth axis (mm)")
    ax.set_ylabel("radius minus the gear's pitch radius (mm)")
    ax.set_title(f"FS teeth (solid) and {splines_named(evs)} spaces (dashed), each on its own pitch circle")
    ax.legend(fontsize=7, loc="lower right")
    return fig


def clearance_figure(evs):
    """Tooth clearance against the wave-generator angle phi for every design, contact shaded."""
    fig = new_figure(9.0, 4.5)
    ax = fig.add_subplot()
    for k, ev in enumerate(evs):
        m = ev.meshing
        ax.plot(np.degrees(m.phi), m.clearance * 1e3, color=f"C{k % 10}", lw=1.2, label=ev.design.name)
        for a, b in m.contact_intervals:
            ax.axvspan(math.degrees(a), math.degrees(b), ymin=0.02 * k, ymax=0.02 * (k + 1), color=f"C{k % 10}")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_yscale("symlog", linthresh=1.0)
    ax.set_xlabel("wave-generator angle phi (deg)")
    ax.set_ylabel("tooth clearance (um, symlog)")
    ax.set_title(f"Clearance of the FS tooth against the {splines_named(evs)} over the quarter wave "
                 "(bars: contact intervals)")
    ax.legend(fontsize=8)
    return fig


def compare_html(evs) -> str:
    """The self-contained HTML page (module doc)."""
    from strainwave.outputs.report import figure_svg
    rows = table(evs)
    head = "<tr><th></th>" + "".join(f"<th>{html.escape(ev.design.name)}</th>" for ev in evs) + "</tr>"
    body = []
    for r in rows:
        label = html.escape(f"{r['label']} ({r['unit']})" if r["unit"] else r["label"])
        cells = "".join(f"<td class='{'best' if i in r['best'] else ''}'>{html.escape(_cell(v))}</td>"
                        for i, v in enumerate(r["values"]))
        body.append(f"<tr><th>{label}</th>{cells}</tr>")
    families = "".join(f"<li><b>{html.escape(ev.design.name)}</b>: {html.escape(ev.design.family.summary)}</li>"
                       for ev in evs)
    svg = [figure_svg(profiles_figure(evs), "cmp_profiles"), figure_svg(clearance_figure(evs), "cmp_clearance")]
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>strainwave compare</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:70em}}table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:3px 8px;text-align:right}}th{{text-align:left}}
td.best{{background:#d9f2d9;font-weight:bold}}svg{{max-width:100%;height:auto}}</style></head>
<body><h1>strainwave compare</h1><ul>{families}</ul>
<h2>Key figures and checks</h2><p>Best value of each row in bold on green; {html.escape(CHECKS_LEGEND)}.</p>
<table>{head}{''.join(body)}</table>
<h2>Profiles</h2><figure>{svg[0]}</figure>
<h2>Clearance and contact</h2><figure>{svg[1]}</figure>
</body></html>
"""
