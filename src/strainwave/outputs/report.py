"""The design report: one self-contained HTML file a designer can hand on, and print.

:func:`report_html` gathers, for one :class:`~strainwave.design.pipeline.Evaluation`: provenance (strainwave
version, date, input file and its SHA-256, command line, accuracy), the verdict, the checks with their
margins, the warnings that matter (knife-edge passes, zero root clearance), the robustness table, key
figures, inputs and derived values (a unit column throughout), manufacturing and inspection data
(:mod:`strainwave.outputs.inspection`), a scope statement, every figure of
:data:`strainwave.outputs.plots.FIGURES` as inline SVG with a caption saying what to look for, and the
terms. The tables are in :mod:`strainwave.outputs.report_sections`.

The page has no scripts, no external files and no web fonts (SVG text is drawn as paths), so it opens
the same anywhere, offline. Printed (A4), a running header names the design, the footer numbers the
pages, headings stay with their tables and figures are not split.
"""

from __future__ import annotations

import html
import io
import itertools
import math
import re

import matplotlib

from strainwave.outputs import report_sections as S
from strainwave.outputs.plots import draw, figures_for
from strainwave.outputs.spline_names import DYNAMIC, mating_names
from strainwave.outputs.asbuilt_report import asbuilt_section

#: The one-line caption of each figure: what it shows and what to look for.
CAPTIONS = {
    "fig1_rack": lambda ev: (
        "The basic rack (the hob's normal section) that cuts the flexspline. Each colour is one rack "
        "segment; the legend says which FS part it generates. Look for smooth joins between the arcs and "
        "the straight flank through the pitch point at the pressure angle α0."),
    "fig4_generation": lambda ev: (
        "The rack rolling on the FS pitch circle generates the FS tooth (Eq. 1). The FS tooth should touch "
        "every rack position without being cut into; the dashed meshing curve is the path of the contact "
        "point, a straight line through the pitch point for the straight flank."),
    "fig5_envelopes": lambda ev: (
        f"The FS tooth (grey) moving through one {_cs(ev)} space over φ = -90..90° in the {_cs(ev)} frame. The "
        f"{_cs(ev)} tooth profile (black) is the outer boundary of the swept region; coloured curves are the envelopes of "
        "each FS part, those inside the boundary are cut away."),
    "fig6_double_envelopes": lambda ev: (
        f"The {_cs(ev)} addendum is enveloped twice, by the FS addendum (E_A) and by the FS dedendum (E_D). The "
        "paper wants E_A to contain E_D (gap ≥ 0 everywhere, right panel); " + (
            f"here E_A lies outside E_D by up to {ev.gap.addendum_outside * 1e3:.3f} µm and E_D outside E_A by "
            f"up to {ev.gap.dedendum_outside * 1e3:.3f} µm. Micrometres: see the sensitivity box before "
            "trusting it." if math.isfinite(ev.gap.addendum_outside) and math.isfinite(ev.gap.dedendum_outside)
            else f"this design has no such pair of envelopes on the {_cs(ev)} addendum zone to compare (see the "
            "double-envelope checks' note).")),
    "fig7_quarter_meshing": lambda ev: (
        f"A quarter of the deformed flexspline in mesh with the {mating_names(ev.design.drive).name}, every tooth "
        f"where it really is. Look for full-depth engagement at the major axis (0°), teeth leaving the {_cs(ev)} "
        f"towards 90°, and no FS tooth crossing a {_cs(ev)} tooth in the zooms."),
    "fig8_relative_position": lambda ev: (
        f"One FS tooth in its {_cs(ev)} space at the major axis (φ = 0, the tooth fills the space) and where "
        f"meshing starts (φ = {ev.figures['meshing_start_deg']:.2f}°, the FS tip just touches the {_cs(ev)} tooth)."),
    "clearance": lambda ev: (
        f"Gap between the FS tooth and the {_cs(ev)} along the quarter wave; shaded where the tooth is in "
        f"conjugate contact (an FS envelope point on the {_cs(ev)} boundary): {ev.figures['contact_percent']:.1f} % of the "
        "quarter. A clearance below zero would be interference."),
    "cs_composition": lambda ev: (
        f"Which FS part forms which stretch of the {_cs(ev)} tooth profile (left) and at which φ of the motion "
        "(right). A stretch formed by the FS tip corner is edge contact: a sharp corner, not a flank, "
        f"shapes the {_cs(ev)} there."),
    "deviations": lambda ev: (
        "Micrometres drawn on the true profile: left, E_D off E_A by their normal distance times the stated "
        "factor, with the containment tolerance and the gap limit at the same scale (E_D beyond either "
        f"fails); right, the FS tooth's closest approach to the {_cs(ev)} right wall over the quarter wave, the "
        "clearance times the stated factor off the wall, coloured by φ."),
    "wave_generator": lambda ev: (
        "The wave generator's radial deformation w, tangential displacement v, the tilt μ of the FS tooth "
        "axis and the curvature change of the neutral curve over one turn, in the design's kinematic "
        f"reading ({ev.motion.kinematics}), dotted: the cosine cam of the same w0. Look for smooth curves, "
        "w = w0 at the major axis and v = 0 at 0°, 90°, 180°."),
}

def glossary(drive) -> tuple:
    """The report's terms, the mating spline's named as the drive's (a pancake's DS on the CS's radii)."""
    names = mating_names(drive)
    s, dynamic = names.abbreviation, names is DYNAMIC
    placed = " (the CS's: the DS is placed radially as the CS)" if dynamic else ""
    return (
        ("FS, flexspline", "the thin, elastic outer-toothed gear that the wave generator deforms"),
        ("CS, circular spline", "the rigid inner-toothed ring the FS meshes with"),
        *((("DS, dynamic spline", "a pancake drive's second rigid inner-toothed ring, Z_D = Z_R teeth, turning "
                                  "with the FS (the output): the spline this report is of"),) if dynamic else ()),
        ("wave generator", "the cam or ring inside the FS; its major axis is where the teeth mesh deepest"),
        ("φ", "angle of an FS tooth from the wave generator's major axis (the paper's polar angle)"),
        ("w, v, μ", "radial and tangential displacement of the FS neutral curve and the tilt of the tooth axis"),
        ("r, r2, r_aR", "FS neutral radius, FS reference radius m Z_R / 2, FS tip radius r2 + h_n/2"),
        ("r_G, r_aG", f"{s} reference radius m Z_G / 2{placed} and {s} tip radius r_G - h_n/2"),
        ("E_A, E_D", f"the {s} addendum as enveloped by the FS addendum and by the FS dedendum"),
        ("meshing start", f"the largest φ at which the FS tooth touches the {s}; the paper's meshing area is it / 90°"),
    )


def _cs(ev) -> str:
    """The abbreviation of ``ev``'s mating spline: "CS", or "DS" for a pancake's dynamic spline."""
    return mating_names(ev.design.drive).abbreviation


STYLE = """
body { font-family: "DejaVu Sans", system-ui, -apple-system, "Segoe UI", sans-serif; margin: 2em auto;
       max-width: 1100px; color: #222; line-height: 1.4; padding: 0 1em; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; } td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.provenance th { width: 9em; } table.provenance td { overflow-wrap: anywhere; }
.pass { color: #14632b; background: #e3f4e7; font-weight: bold; }
.fail { color: #8a1111; background: #fbe3e3; font-weight: bold; }
.na { color: #555555; background: #eeeeee; }
.verdict { font-size: 1.15em; padding: 0.6em 1em; border-radius: 6px; display: inline-block; }
.warn { background: #fff6dc; border-left: 4px solid #e0a800; padding: 0.4em 0.8em; margin: 0.3em 0; }
.small { font-size: 0.85em; color: #555; }
figure { margin: 1.5em 0; } figcaption { margin-top: 0.4em; color: #333; }
figure svg { width: 100%; height: auto; display: block; }
.cols { display: flex; gap: 2em; flex-wrap: wrap; } .cols > div { flex: 1 1 320px; }
@media print {
  body { max-width: none; margin: 0; padding: 0; font-size: 9.5pt; }
  h1 { font-size: 16pt; }
  h2 { break-after: avoid; page-break-after: avoid; margin-top: 1em; }
  h3 { break-after: avoid; page-break-after: avoid; }
  section.keep > h2 + *, .keep > h3 + table { break-before: avoid; page-break-before: avoid; }
  table, figure, .keep, .warn { break-inside: avoid; page-break-inside: avoid; }
  section.figures { break-before: page; page-break-before: always; }
  section.figures { page: figure; }
  figure svg { max-height: 150mm; width: auto; max-width: 100%; margin: 0 auto; }
  .cols { display: block; }
  th, td { padding: 0.12em 0.4em; }
}
"""


#: Font sizes (pt) of the report's figures: a 12 in wide figure is printed about 7 in wide on A4, so
#: these print at 6.5-8 pt.
PRINT_FONTS = {"font.size": 12.5, "axes.titlesize": 13, "axes.labelsize": 12.5, "xtick.labelsize": 11.5,
               "ytick.labelsize": 11.5, "legend.fontsize": 11, "figure.titlesize": 14}


def _unique_ids(svg: str, prefix: str) -> str:
    """Renumber every element id as ``prefix-n`` and point href / url() references at the new ids.

    Several inline SVGs share one HTML document: matplotlib's ids (glyphs, clip paths, ``figure_1``)
    repeat between figures, and the gids of plotted lines repeat and hold spaces; none may stay.
    """
    counter = itertools.count()
    mapping = {}

    def renumber(match):
        new = f"{prefix}-{next(counter)}"
        mapping.setdefault(match.group(1), new)   # a reference goes to the first element of that id
        return f'id="{new}"'

    svg = re.sub(r'\bid="([^"]*)"', renumber, svg)
    svg = re.sub(r'href="#([^"]*)"', lambda m: f'href="#{mapping.get(m.group(1), m.group(1))}"', svg)
    return re.sub(r"url\(#([^)]*)\)", lambda m: f"url(#{mapping.get(m.group(1), m.group(1))})", svg)


def figure_svg(fig, prefix: str) -> str:
    """The figure as an inline <svg> element, its ids prefixed so that they are unique in the page."""
    buf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "path"}):   # text as paths: no font needed to view it
        fig.savefig(buf, format="svg")
    text = buf.getvalue()
    return _unique_ids(text[text.index("<svg"):], prefix)


def _css_string(text: str) -> str:
    """``text`` as a CSS string literal (quotes and backslashes escaped, no line breaks)."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", " ").replace("<", "\\3c ") + '"'


def _page_style(name: str, date: str) -> str:
    """A4 pages with the design's name in a running header, the date beside it, numbered pages; the
    figures on landscape pages (a 12 in wide figure then prints at 0.9 of its size, not 0.55, so that
    its 8 pt labels stay legible)."""
    boxes = (f"@top-left {{ content: {_css_string('strainwave design report: ' + name)}; font-size: 8pt; color: #555; }} "
             f"@top-right {{ content: {_css_string(date)}; font-size: 8pt; color: #555; }} "
             '@bottom-right { content: "page " counter(page) " of " counter(pages); font-size: 8pt; color: #555; }')
    return (f"@page {{ size: A4; margin: 16mm 13mm 16mm 13mm; {boxes} }} "
            f"@page figure {{ size: A4 landscape; margin: 14mm 13mm 14mm 13mm; {boxes} }}")


def _introduction(design) -> str:
    """What the report is of, for the design's tooth family (its one-line summary), as HTML."""
    family = design.family
    where = "the rack cuts the flexspline (FS)" if family.section == "rack" else \
        "the flexspline (FS) tooth is given directly, not cut by a rack"
    spline = mating_names(design.drive).in_full
    return (f"Tooth profiles of a harmonic drive: {html.escape(family.summary)}. Designed and verified by "
            "strainwave after Zheng et al., <em>The design for the basic rack tooth profile of the harmonic gear "
            f"drive with double-circular-arc</em>: {where}; {spline} is the envelope of the FS tooth "
            "moving with the wave generator; the checks are the paper's design criteria (n/a where one has no "
            "meaning for the tooth family).")


def report_html(ev, progress=None, source=None, command=None, date: str | None = None, cutter_teeth: int | None = 60,
                extra_sections=()) -> str:
    """The whole report of ``ev`` as one HTML document.

    ``progress(i, n, name)`` is called per figure; ``source`` (an :class:`~strainwave.design.results.InputSource`)
    and ``command`` (the command line as a list) go into the provenance, ``date`` too (default: now, UTC);
    ``cutter_teeth`` None leaves the shaper cutter out of the inspection data; every callable in
    ``extra_sections`` takes ``ev`` and returns (heading, HTML) or None, placed after the inspection data.
    """
    import datetime
    from strainwave.outputs.inspection import inspection_data
    d = ev.design
    date = date or datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    failed = [c.name for c in ev.checks if not c.passed]
    verdict = ("<p class='verdict pass'>All checks pass.</p>" if not failed else
               f"<p class='verdict fail'>{len(failed)} of {len(ev.checks)} checks fail: "
               f"{html.escape(', '.join(failed))}.</p>")
    warnings = "".join(f"<div class='warn'>{html.escape(w)}</div>" for w in ev.warnings) or "<p>None.</p>"
    figures = []
    drawn = figures_for(ev.rack is not None)
    for i, (name, function) in enumerate(drawn):
        with matplotlib.rc_context(PRINT_FONTS):
            fig = draw(name, function, ev)
        caption = CAPTIONS[name](ev) if name in CAPTIONS else ""
        figures.append(f"<figure id='{name}'>{figure_svg(fig, name)}"
                       f"<figcaption>{html.escape(caption)}</figcaption></figure>")
        if progress is not None:
            progress(i + 1, len(drawn), name)
    extra = []
    for hook in extra_sections:
        part = hook(ev)
        if part:
            extra.append(S.section(part[0], part[1]))
    f = ev.figures
    headline = (f"FS tip thickness {f['fs_tip_thickness_mm']:.4f} mm · meshing starts at "
                f"φ = {f['meshing_start_deg']:.2f}° (meshing area {f['meshing_area_percent']:.1f} %) · "
                f"contact on {f['contact_percent']:.1f} % of the quarter wave")
    data = inspection_data(ev, cutter_teeth=cutter_teeth)
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>strainwave report: {html.escape(d.name)}</title>
<style>{STYLE}{_page_style(d.name, date)}</style>
</head>
<body>
<h1>Strain wave gear design report: {html.escape(d.name)}</h1>
{S.provenance(ev, source, command, date)}
<p>{_introduction(d)}</p>
{verdict}
<p>{html.escape(headline)}</p>
{S.section("Checks", S.checks_table(ev), "checks")}
{S.section("Warnings that matter", warnings, "warnings")}
{S.section("Robustness: the E_A / E_D gap when r and w0 change by 0.1 %", S.robustness_table(ev), "robustness")}
{S.section("Key figures", S.key_figures(ev), "figures")}
{S.section("Inputs", S.inputs(ev), "inputs")}
{S.section("Derived values", S.derived(ev), "derived")}
{S.section("Manufacturing and inspection data", S.inspection(data), "inspection")}
{asbuilt_section(ev)}
{''.join(extra)}
{S.section("Scope: what is and is not computed", S.scope(d.drive), "scope")}
<section class='figures'><h2>Figures</h2>
{''.join(figures)}
</section>
{S.section("Terms", S.table(("term", "meaning"), glossary(d.drive)), "terms")}
</body>
</html>
"""
