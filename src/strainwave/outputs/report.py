"""The design report: one self-contained HTML file a designer can hand on.

:func:`report_html` gathers, for one :class:`~strainwave.design.pipeline.Evaluation`, the inputs, the derived
values, the key figures, the checks table (pass / fail marked), the warnings and every figure of
:data:`strainwave.outputs.plots.FIGURES` embedded as inline SVG, each with a one-line caption saying what to
look for. The page has no scripts, no external files and no web fonts (SVG text is drawn as paths), so
it opens the same anywhere, offline.
"""

from __future__ import annotations

import html
import io
import itertools
import math
import re

import matplotlib

from strainwave.outputs.plots import figures_for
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
        "The FS tooth (grey) moving through one CS space over φ = -90..90° in the CS frame. The CS tooth "
        "profile (black) is the outer boundary of the swept region; coloured curves are the envelopes of "
        "each FS part, those inside the boundary are cut away."),
    "fig6_double_envelopes": lambda ev: (
        "The CS addendum is enveloped twice, by the FS addendum (E_A) and by the FS dedendum (E_D). The "
        "paper wants E_A to contain E_D (gap ≥ 0 everywhere, right panel); here E_A lies outside E_D by "
        f"up to {ev.gap.addendum_outside * 1e3:.3f} µm and E_D outside E_A by up to "
        f"{ev.gap.dedendum_outside * 1e3:.3f} µm. Micrometres: see the sensitivity box before trusting it."),
    "fig7_quarter_meshing": lambda ev: (
        "A quarter of the deformed flexspline in mesh with the circular spline, every tooth where it really "
        "is. Look for full-depth engagement at the major axis (0°), teeth leaving the CS towards 90°, and "
        "no FS tooth crossing a CS tooth in the zooms."),
    "fig8_relative_position": lambda ev: (
        "One FS tooth in its CS space at the major axis (φ = 0, the tooth fills the space) and where "
        f"meshing starts (φ = {ev.figures['meshing_start_deg']:.2f}°, the FS tip just touches the CS tooth)."),
    "clearance": lambda ev: (
        "Gap between the FS tooth and the CS along the quarter wave; shaded where the tooth is in conjugate "
        f"contact (an FS envelope point on the CS boundary): {ev.figures['contact_percent']:.1f} % of the "
        "quarter. A clearance below zero would be interference."),
    "cs_composition": lambda ev: (
        "Which FS part forms which stretch of the CS tooth profile (left) and at which φ of the motion "
        "(right). A stretch formed by the FS tip corner is edge contact: a sharp corner, not a flank, "
        "shapes the CS there."),
    "wave_generator": lambda ev: (
        "The wave generator's radial deformation w, tangential displacement v, the tilt μ of the FS tooth "
        "axis and the curvature change of the neutral curve over one turn, in the design's kinematic "
        f"reading ({ev.motion.kinematics}), dotted: the cosine cam of the same w0. Look for smooth curves, "
        "w = w0 at the major axis and v = 0 at 0°, 90°, 180°."),
}

#: Labels and units of the key figures in Evaluation.figures, in report order.
FIGURE_LABELS = (
    ("fs_tip_thickness_mm", "FS tip thickness (arc, on r_aR)", "mm"),
    ("meshing_start_deg", "meshing start φ (tip corner included)", "deg"),
    ("meshing_start_smooth_deg", "meshing start φ, smooth flanks only", "deg"),
    ("meshing_area_percent", "meshing area (start / 90°)", "%"),
    ("contact_percent", "share of the quarter wave in conjugate contact", "%"),
    ("contact_intervals_deg", "conjugate contact intervals", "deg"),
    ("contact_interval_parts", "  … FS parts in contact", ""),
    ("root_contact_intervals_deg", "root contact (tip on the CS root, no torque)", "deg"),
    ("conjugate_tolerance_mm", "on-boundary tolerance of conjugate contact", "mm"),
    ("near_contact_percent", "near contact (clearance within the near-contact tolerance)", "%"),
    ("near_contact_tolerance_mm", "  … near-contact tolerance", "mm"),
    ("gap_addendum_outside_mm", "E_A outside E_D, largest", "mm"),
    ("gap_addendum_outside_radius_mm", "  … at R", "mm"),
    ("gap_dedendum_outside_mm", "E_D outside E_A, largest", "mm"),
    ("gap_dedendum_outside_radius_mm", "  … at R", "mm"),
    ("gap_addendum_outside_with_tip_corner_mm", "E_A with the tip corner's path outside E_D", "mm"),
    ("min_clearance_mm", "smallest clearance over the motion", "mm"),
    ("min_clearance_phi_deg", "  … at φ", "deg"),
    ("min_clearance_part", "  … on FS part", ""),
    ("max_clearance_in_meshing_zone_mm", "largest clearance while meshing", "mm"),
    ("interference", "interference", ""),
    ("edge_contact", "edge contact (FS tip corner forms a CS flank)", ""),
    ("cs_root_radius_mm", "CS root radius", "mm"),
    ("cs_tip_half_space_deg", "CS space half-angle at r_aG", "deg"),
)

#: The paper's symbol (Fig. 1) of each rack parameter.
RACK_SYMBOLS = {
    "addendum": "h_a", "dedendum": "h_f", "convex_radius": "ρ_a", "concave_radius": "ρ_f",
    "convex_center_shift": "e_a", "concave_center_shift": "e_f", "convex_center_offset": "l_a",
    "concave_center_offset": "l_f", "tip_fillet_radius": "R_a", "root_fillet_radius": "R_f",
}

GLOSSARY = (
    ("FS, flexspline", "the thin, elastic outer-toothed gear that the wave generator deforms"),
    ("CS, circular spline", "the rigid inner-toothed ring the FS meshes with"),
    ("wave generator", "the cam or ring inside the FS; its major axis is where the teeth mesh deepest"),
    ("φ", "angle of an FS tooth from the wave generator's major axis (the paper's polar angle)"),
    ("w, v, μ", "radial and tangential displacement of the FS neutral curve and the tilt of the tooth axis"),
    ("r, r2, r_aR", "FS neutral radius, FS reference radius m Z_R / 2, FS tip radius r2 + h_n/2"),
    ("r_G, r_aG", "CS reference radius m Z_G / 2 and CS tip radius r_G - h_n/2"),
    ("E_A, E_D", "the CS addendum as enveloped by the FS addendum and by the FS dedendum"),
    ("meshing start", "the largest φ at which the FS tooth touches the CS; the paper's meshing area is it / 90°"),
)

STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 2em auto; max-width: 1100px;
       color: #222; line-height: 1.45; padding: 0 1em; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
.pass { color: #14632b; background: #e3f4e7; font-weight: bold; }
.fail { color: #8a1111; background: #fbe3e3; font-weight: bold; }
.verdict { font-size: 1.15em; padding: 0.6em 1em; border-radius: 6px; display: inline-block; }
.warn { background: #fff6dc; border-left: 4px solid #e0a800; padding: 0.4em 0.8em; margin: 0.3em 0; }
figure { margin: 1.5em 0; } figcaption { margin-top: 0.4em; color: #333; }
figure svg { width: 100%; height: auto; display: block; }
.cols { display: flex; gap: 2em; flex-wrap: wrap; } .cols > div { flex: 1 1 320px; }
"""


def _fmt(value, unit: str = "") -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if not math.isfinite(value):
            return "n/a"
        text = f"{value:.6g}"
    elif isinstance(value, (list, tuple)):
        if value and isinstance(value[0], (list, tuple)) and value[0] and isinstance(value[0][0], str):
            return "; ".join(" + ".join(group) for group in value)
        if value and isinstance(value[0], (list, tuple)):
            return ", ".join("–".join(f"{v:.2f}" for v in pair) for pair in value) + (f" {unit}" if unit else "")
        text = "(" + ", ".join(_fmt(v) for v in value) + ")"
    elif value is None:
        return "—"
    else:
        text = str(value)
    return f"{text} {unit}".strip()


def _table(header, rows) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(cell if cell.startswith("<td") else f"<td>{html.escape(cell)}</td>"
                                    for cell in row) + "</tr>" for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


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


def _wave_generator_rows(g: dict) -> list:
    """The wave generator's description and figures (strainwave.drive.rim.wave_generator_figures)."""
    rows = [("wave generator", g["description"]), ("kinematics", g["kinematics"])]
    if "cam_semi_major_mm" in g:
        rows += [("cam semi-axes a_c, b_c", f"{g['cam_semi_major_mm']:.6f}, {g['cam_semi_minor_mm']:.6f} mm")]
    if "fit_rms_mm" in g:
        rows += [("fit of the measured curve (rms, largest)",
                  f"{g['fit_rms_mm'] * 1e3:.3f}, {g['fit_max_mm'] * 1e3:.3f} µm; perimeter scaled by {g['perimeter_scale']:.9f}")]
    rows += [("minor-axis deformation w(90°)", _fmt(g["minor_axis_deformation_mm"], "mm")),
             ("harmonics of w a0, a2, a4, a6", ", ".join(f"{g['harmonics_mm'][k] * 1e3:.4f}" for k in ("a0", "a2", "a4", "a6")) + " µm"),
             ("largest curvature change |Δκ|", f"{g['max_curvature_change_per_mm']:.5g} 1/mm at φ = "
              f"{g['max_curvature_change_phi_deg']:.2f}° (r²|Δκ|/w0 = {g['max_curvature_change_r2_per_w0']:.4f}; cosine 3)")]
    if g["max_rim_bending_stress_mpa"] is not None:
        rows.append(("rim bending stress E s |Δκ|/2, largest",
                     f"{g['max_rim_bending_stress_mpa']:.2f} MPa (s = {g['rim_thickness_mm']:g} mm, E = {g['youngs_modulus_mpa']:g} MPa)"))
    return rows


def _inputs(ev) -> str:
    d = ev.design
    dr = d.drive
    drive_rows = [
        ("FS teeth Z_R", _fmt(dr.flexspline_teeth)), ("CS teeth Z_G", _fmt(dr.circular_spline_teeth)),
        ("module m", _fmt(dr.module, "mm")), ("neutral radius r", _fmt(dr.neutral_radius, "mm")),
        ("max. radial deformation w0", _fmt(dr.max_radial_deformation, "mm")),
        ("working depth h_n", _fmt(dr.working_depth, "mm")),
        *_wave_generator_rows(ev.figures["wave_generator"]),
    ]
    rack = d.tooth
    rack_rows = []
    for name in rack.__dataclass_fields__:
        value = getattr(rack, name)
        if name == "pressure_angle":
            rack_rows.append(("pressure angle α0", _fmt(math.degrees(value), "deg")))
        elif name != "module":
            label = f"{name.replace('_', ' ')} {RACK_SYMBOLS.get(name, '')}".strip()
            rack_rows.append((label, _fmt(value, "mm") if value is not None else "derived"))
    a = d.analysis
    analysis_rows = [
        ("gap limit", _fmt(a.gap_limit_modules, "m")), ("near-contact tolerance", _fmt(a.near_contact_tolerance, "mm")),
        ("conjugate (on-boundary) tolerance", _fmt(a.conjugate_tolerance, "mm")),
        ("containment tolerance", _fmt(a.containment_tolerance, "mm")),
        ("interference tolerance", _fmt(a.interference_tolerance, "mm")),
        ("normal rotation μ", "exact deformed normal" if a.exact_normal else "μ = -(dw/dφ)/r"),
    ]
    return ("<div class='cols'>"
            f"<div><h3>Drive</h3>{_table(('input', 'value'), drive_rows)}"
            f"<h3>Analysis settings</h3>{_table(('setting', 'value'), analysis_rows)}</div>"
            f"<div><h3>{'Rack' if d.rack is not None else 'FS tooth'} ({html.escape(rack.type)})</h3>"
            f"{_table(('input', 'value'), rack_rows)}</div></div>")


def _derived(ev) -> str:
    dr = ev.design.drive
    radii = [("FS reference radius r2 = m Z_R / 2", _fmt(dr.fs_pitch_radius, "mm")),
             ("FS tip radius r_aR = r2 + h_n / 2", _fmt(dr.fs_tip_radius, "mm")),
             ("CS reference radius r_G = m Z_G / 2", _fmt(dr.cs_pitch_radius, "mm")),
             ("CS tip radius r_aG = r_G - h_n / 2", _fmt(dr.cs_tip_radius, "mm")),
             ("reduction ratio Z_R / (Z_G - Z_R)", _fmt(dr.ratio))]
    rack_rows = [(k.replace("_mm", "").replace("_", " "), _fmt(v, "mm")) for k, v in ev.tooth.derived.items()
                 if v is not None]
    comp = [(_fmt(r["r_min_mm"]), _fmt(r["r_max_mm"]), f"{r['phi_min_deg']:.2f} … {r['phi_max_deg']:.2f}", r["source"])
            for r in sorted(ev.composition, key=lambda r: -r["r_max_mm"])]
    return ("<div class='cols'>"
            f"<div><h3>Radii</h3>{_table(('value', ''), radii)}"
            f"<h3>CS tooth: which FS part forms which zone</h3>"
            f"{_table(('R from (mm)', 'R to (mm)', 'φ (deg)', 'formed by'), comp)}</div>"
            f"<div><h3>{'Rack' if ev.rack is not None else 'FS tooth'}, derived (mm)</h3>{_table(('value', ''), rack_rows)}</div></div>")


def _key_figures(ev) -> str:
    f = ev.figures
    rows = [(label, _fmt(f[key], unit)) for key, label, unit in FIGURE_LABELS if key in f]
    for key, g in ev.gap_sensitivity.items():
        rows.append((f"gap with {key} (E_A out / E_D out)",
                     f"{g['gap_addendum_outside_mm'] * 1e3:.3f} / {g['gap_dedendum_outside_mm'] * 1e3:.3f} µm"))
    return _table(("figure", "value"), rows)


def _checks(ev) -> str:
    rows = []
    for c in ev.checks:
        mark = "<td class='pass'>pass</td>" if c.passed else "<td class='fail'>FAIL</td>"
        rows.append((mark, c.name, f"<td class='num'>{html.escape(_fmt(c.value))}</td>", c.rule, c.note))
    return _table(("", "check", "value", "limit", "note"), rows)


def report_html(ev, progress=None) -> str:
    """The whole report of ``ev`` as one HTML document. ``progress(i, n, name)`` is called per figure."""
    d = ev.design
    failed = [c.name for c in ev.checks if not c.passed]
    verdict = ("<p class='verdict pass'>All checks pass.</p>" if not failed else
               f"<p class='verdict fail'>{len(failed)} of {len(ev.checks)} checks fail: "
               f"{html.escape(', '.join(failed))}.</p>")
    warnings = "".join(f"<div class='warn'>{html.escape(w)}</div>" for w in ev.warnings) or "<p>None.</p>"
    glossary = _table(("term", "meaning"), GLOSSARY)
    figures = []
    drawn = figures_for(ev.rack is not None)
    for i, (name, function) in enumerate(drawn):
        fig = function(ev)
        caption = CAPTIONS[name](ev)
        figures.append(f"<figure id='{name}'>{figure_svg(fig, name)}"
                       f"<figcaption>{html.escape(caption)}</figcaption></figure>")
        if progress is not None:
            progress(i + 1, len(drawn), name)
    f = ev.figures
    headline = (f"FS tip thickness {f['fs_tip_thickness_mm']:.4f} mm · meshing starts at "
                f"φ = {f['meshing_start_deg']:.2f}° (meshing area {f['meshing_area_percent']:.1f} %) · "
                f"contact on {f['contact_percent']:.1f} % of the quarter wave")
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>strainwave report: {html.escape(d.name)}</title>
<style>{STYLE}</style>
</head>
<body>
<h1>Strain wave gear design report: {html.escape(d.name)}</h1>
<p>Tooth profiles of a harmonic drive with a double-circular-arc basic rack, designed and verified by
strainwave after Zheng et al., <em>The design for the basic rack tooth profile of the harmonic gear
drive with double-circular-arc</em>. The rack cuts the flexspline (FS); the circular spline (CS) is the
envelope of the FS tooth moving with the wave generator; the checks are the paper's design criteria.</p>
{verdict}
<p>{html.escape(headline)}</p>
<h2>Checks</h2>
{_checks(ev)}
<h2>Warnings</h2>
{warnings}
<h2>Key figures</h2>
{_key_figures(ev)}
<h2>Inputs</h2>
{_inputs(ev)}
<h2>Derived values</h2>
{_derived(ev)}
{asbuilt_section(ev)}
<h2>Figures</h2>
{''.join(figures)}
<h2>Terms</h2>
{glossary}
</body>
</html>
"""

