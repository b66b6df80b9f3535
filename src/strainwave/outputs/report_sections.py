"""The tables of the design report (:mod:`strainwave.outputs.report`): provenance, checks with their
margins, robustness, warnings that matter, key figures, inputs, derived values, manufacturing and
inspection data, and the scope statement. Every value has its unit in a column of its own.

No equations here (the root clearance at the major axis: meshing.modification.major_axis_clearances).
"""

from __future__ import annotations

import html
import math

from strainwave.meshing.modification import major_axis_clearances
from strainwave.outputs.figure_common import change_label
from strainwave.outputs.spline_names import DYNAMIC, mating_names
from strainwave.text import fixed

#: Labels and units of the key figures in Evaluation.figures, in report order; "{cs}" is the mating
#: spline ("CS", or a pancake's "DS").
FIGURE_LABELS = (
    ("fs_tip_thickness_mm", "FS tip thickness (arc, on r_aR)", "mm"),
    ("meshing_start_deg", "meshing start φ (tip corner included)", "deg"),
    ("meshing_area_percent", "meshing area (start / 90°)", "%"),
    ("meshing_start_smooth_deg", "meshing start φ, smooth flanks only", "deg"),
    ("contact_percent", "share of the quarter wave in conjugate contact", "%"),
    ("contact_intervals_deg", "conjugate contact intervals", "deg"),
    ("contact_interval_parts", "  … FS parts in contact", ""),
    ("root_contact_intervals_deg", "root contact (tip on the {cs} root, no torque)", "deg"),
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
    ("edge_contact", "edge contact (FS tip corner forms a {cs} flank)", ""),
    ("cs_root_radius_mm", "{cs} root radius", "mm"),
    ("cs_tip_half_space_deg", "{cs} space half-angle at r_aG", "deg"),
)

#: The paper's symbol (Fig. 1) of each rack parameter.
RACK_SYMBOLS = {
    "addendum": "h_a", "dedendum": "h_f", "convex_radius": "ρ_a", "concave_radius": "ρ_f",
    "convex_center_shift": "e_a", "concave_center_shift": "e_f", "convex_center_offset": "l_a",
    "concave_center_offset": "l_f", "tip_fillet_radius": "R_a", "root_fillet_radius": "R_f",
}


SCOPE = (
    ("computed", "the nominal tooth geometry in the mid section of the face width: the basic rack, the FS "
                 "tooth it generates, the FS deformed by the wave generator (inextensible neutral curve, "
                 "Eq. 2-4), {spline} as the envelope of the moving FS tooth (Eq. 5), clearance, contact, "
                 "meshing start and the paper's criteria over the quarter wave; the drawings, point lists, "
                 "cutter data and ball dimensions of that geometry"),
    ("not computed", "loads, tooth and rim deflection under torque, stresses and strength, wear, lubrication, "
                     "temperature, coning along the face width and manufacturing or assembly errors (some of "
                     "these by the strainwave analyse command, reported apart), dynamics and the wave generator's bearing"),
    ("accuracy", "every figure converges under the grid refinement of the tests (changes below 1e-6 mm); "
                 "micrometre-scale figures (the E_A/E_D gap) are sensitive to r and w0: see the robustness table"),
)


def fmt(value, digits: int = 6) -> str:
    """A value as text (no unit): booleans as yes / no, NaN as n/a, intervals as a-b."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.{digits}g}" if math.isfinite(value) else "n/a"
    if isinstance(value, (list, tuple)):
        if value and isinstance(value[0], (list, tuple)) and value[0] and isinstance(value[0][0], str):
            return "; ".join(" + ".join(group) for group in value)
        if value and isinstance(value[0], (list, tuple)):
            return ", ".join("–".join(f"{v:.2f}" for v in pair) for pair in value)
        return "(" + ", ".join(fmt(v, digits) for v in value) + ")"
    if value is None:
        return "—"
    return str(value)


def num(value, digits: int = 6) -> str:
    """A right-aligned numeric table cell."""
    return f"<td class='num'>{html.escape(fmt(value, digits))}</td>"


def table(header, rows, cls: str = "") -> str:
    """An HTML table; a cell starting with ``<td`` is inserted as is, anything else escaped."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(cell if str(cell).startswith("<td") else f"<td>{html.escape(str(cell))}</td>"
                                    for cell in row) + "</tr>" for row in rows)
    return f"<table class='{cls}'><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def section(title: str, body: str, anchor: str = "") -> str:
    """A heading kept on the page of what follows it (see the print styles)."""
    ident = f" id='{anchor}'" if anchor else ""
    return f"<section class='keep'{ident}><h2>{html.escape(title)}</h2>{body}</section>"


def provenance(ev, source=None, command=None, date: str = "") -> str:
    from strainwave.design.results import settings_dict, strainwave_version
    settings = settings_dict(ev)
    accuracy = ", ".join(f"{k} {fmt(v)}" for k, v in settings["accuracy"].items())
    origin = ev.design.origin
    rows = [("design", ev.design.name), ("strainwave", strainwave_version()), ("written", date or "—"),
            ("input", "—" if source is None or source.path is None else source.path),
            ("input SHA-256", "—" if source is None else f"{source.sha256} ({source.hashed})"),
            ("command", "— (from Python)" if not command else " ".join(command)),
            ("accuracy", accuracy)]
    if origin:
        rows.insert(1, ("derived from", origin))
    return "<table class='provenance'><tbody>" + "".join(
        f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in rows) + "</tbody></table>"


def _margin(check):
    margin = getattr(check, "margin", None)
    return margin if isinstance(margin, (int, float)) and not isinstance(margin, bool) else None


def _numeric(value):
    return value if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def checks_table(ev) -> str:
    """Verdict, check, value, unit, limit (the number, where the checks carry one), margin, rule, note."""
    rows = []
    has_margin = any(_margin(c) is not None for c in ev.checks)
    for c in ev.checks:
        mark = {"pass": "<td class='pass'>pass</td>", "FAIL": "<td class='fail'>FAIL</td>",
                "n/a": "<td class='na'>n/a</td>"}[c.verdict]
        value = c.value if not isinstance(c.value, bool) else ("yes" if c.value else "no")
        limit = _numeric(getattr(c, "limit", None))
        rule = getattr(c, "rule", None) or ("" if limit is not None else str(c.limit))
        shown = "—" if value is None else num(value) if isinstance(value, float) else str(value)
        row = [mark, c.name, shown, getattr(c, "unit", "") or ""]
        if has_margin:
            row += [num(limit) if limit is not None else "—", num(_margin(c)) if _margin(c) is not None else "—"]
        rows.append(row + [rule, c.note])
    header = ["", "check", "value", "unit"] + (["limit", "margin"] if has_margin else []) + ["rule", "note"]
    note = "" if has_margin else ("<p class='small'>Check margins (value against limit) appear here when the "
                                  "checks carry them.</p>")
    return table(header, rows, "checks") + note


def robustness_table(ev) -> str:
    """How the micrometre figures move when r and w0 change by 0.1 %, and any robustness rows the
    evaluation carries (``ev.robustness``: dicts of id / value / limit / margin)."""
    rows = [(change_label(key), num(g["gap_addendum_outside_mm"] * 1e3, 4), num(g["gap_dedendum_outside_mm"] * 1e3, 4),
             "µm") for key, g in ev.gap_sensitivity.items()]
    out = ""
    if rows:
        out += table(("change", "E_A outside E_D", "E_D outside E_A", "unit"),
                     [("as designed", num(ev.gap.addendum_outside * 1e3, 4), num(ev.gap.dedendum_outside * 1e3, 4),
                       "µm")] + rows, "robust")
    extra = getattr(ev, "robustness", None)
    if extra:
        keys = list(extra[0].keys())
        out += table(keys, [[num(r[k]) if isinstance(r[k], float) else str(r[k]) for k in keys] for r in extra])
    return out or "<p>No sensitivity runs in this evaluation.</p>"


def key_figures(ev) -> str:
    f = ev.figures
    cs = ev.design.drive.mating_spline
    rows = []
    for key, label, unit in FIGURE_LABELS:
        if key in f:
            value = f[key]
            rows.append((label.format(cs=cs), num(value) if isinstance(value, float) else fmt(value), unit))
    d = ev.design.drive
    rows.append(("root clearance at the major axis",
                 num(major_axis_clearances(ev.fs, ev.wall, d, d.max_radial_deformation)["root_clearance_mm"]), "mm"))
    return table(("figure", "value", "unit"), rows)


def _wave_generator_rows(g: dict) -> list:
    """(label, value, unit) rows of the wave generator's description and figures
    (strainwave.drive.rim.wave_generator_figures)."""
    rows = [("wave generator", g["description"], ""), ("kinematics", g["kinematics"], "")]
    if "cam_semi_major_mm" in g:
        rows += [("cam semi-axes a_c, b_c", f"{g['cam_semi_major_mm']:.6f}, {g['cam_semi_minor_mm']:.6f}", "mm")]
    if "fit_rms_mm" in g:
        rows += [("fit of the measured curve (rms, largest)",
                  f"{g['fit_rms_mm'] * 1e3:.3f}, {g['fit_max_mm'] * 1e3:.3f}", "µm"),
                 ("perimeter of the measured curve scaled by", f"{g['perimeter_scale']:.9f}", "")]
    rows += [("minor-axis deformation w(90°)", fmt(g["minor_axis_deformation_mm"]), "mm"),
             ("harmonics of w a0, a2, a4, a6", ", ".join(fixed(g['harmonics_mm'][k] * 1e3, 4, plus=True) for k in ("a0", "a2", "a4", "a6")),
              "µm"),
             ("largest curvature change |Δκ|", f"{g['max_curvature_change_per_mm']:.5g}", "1/mm"),
             ("... at φ", f"{g['max_curvature_change_phi_deg']:.2f}", "deg"),
             ("... r²|Δκ|/w0 (cosine cam: 3)", f"{g['max_curvature_change_r2_per_w0']:.4f}", "")]
    if g.get("max_rim_bending_stress_mpa") is not None:
        rows += [("rim bending stress E s |Δκ|/2, largest", f"{g['max_rim_bending_stress_mpa']:.2f}", "MPa"),
                 ("... rim thickness s", f"{g['rim_thickness_mm']:g}", "mm"),
                 ("... Young's modulus E", f"{g['youngs_modulus_mpa']:g}", "MPa")]
    return rows


def inputs(ev) -> str:
    d = ev.design
    dr, wg = d.drive, d.wave_generator
    names = mating_names(dr)
    # Seen from a pancake's dynamic spline the drive's circular spline keeps its own Z_G (the ratio's).
    cs_teeth = [("CS teeth Z_G", num(dr.cs_teeth), "")] if names is DYNAMIC else []
    drive_rows = [("FS teeth Z_R", num(dr.flexspline_teeth), ""),
                  (f"{names.abbreviation} teeth {names.teeth_symbol}", num(dr.circular_spline_teeth), ""), *cs_teeth,
                  ("module m", num(dr.module), "mm"), ("neutral radius r", num(dr.neutral_radius), "mm"),
                  ("max. radial deformation w0", num(dr.max_radial_deformation), "mm"),
                  ("working depth h_n", num(dr.working_depth), "mm")]
    if "wave_generator" in ev.figures:
        drive_rows += _wave_generator_rows(ev.figures["wave_generator"])
    else:
        drive_rows.append(("wave generator", wg.type, ""))
    rack = d.tooth
    rack_rows = []
    for name in rack.__dataclass_fields__:
        value = getattr(rack, name)
        if name == "pressure_angle":
            rack_rows.append(("pressure angle α0", num(math.degrees(value)), "deg"))
        elif name not in ("module", "type") and isinstance(value, (int, float, type(None))):
            label = f"{name.replace('_', ' ')} {RACK_SYMBOLS.get(name, '')}".strip()
            rack_rows.append((label, num(value) if value is not None else "derived", "mm" if value is not None else ""))
    a = d.analysis
    analysis_rows = [("gap limit", num(a.gap_limit_modules), "m_n"),
                     *((("near-contact tolerance", num(a.near_contact_tolerance), "mm"),
                        ("conjugate (on-boundary) tolerance", num(a.conjugate_tolerance), "mm"))
                       if hasattr(a, "near_contact_tolerance") else
                       (("contact tolerance", num(a.contact_tolerance), "mm"),)),
                     ("containment tolerance", num(a.containment_tolerance), "mm"),
                     ("interference tolerance", num(a.interference_tolerance), "mm"),
                     ("normal rotation μ", "exact deformed normal" if a.exact_normal else "μ = -(dw/dφ)/r", "")]
    head = ("input", "value", "unit")
    return ("<div class='cols'>"
            f"<div><h3>Drive</h3>{table(head, drive_rows)}"
            f"<h3>Analysis settings</h3>{table(('setting', 'value', 'unit'), analysis_rows)}</div>"
            f"<div><h3>{'Rack' if d.rack is not None else 'FS tooth'} ({html.escape(str(rack.type))})</h3>"
            f"{table(head, rack_rows)}</div></div>")


def derived(ev) -> str:
    dr = ev.design.drive
    cs = dr.mating_spline
    radii = [("FS reference radius r2 = m Z_R / 2", num(dr.fs_pitch_radius), "mm"),
             ("FS tip radius r_aR = r2 + h_n / 2", num(dr.fs_tip_radius), "mm"),
             (f"{cs} reference radius r_G = m Z_G / 2", num(dr.cs_pitch_radius), "mm"),
             (f"{cs} tip radius r_aG = r_G - h_n / 2", num(dr.cs_tip_radius), "mm"),
             ("reduction ratio Z_R / (Z_G - Z_R)", num(dr.ratio), "")]
    rack_rows = []
    for k, v in ev.tooth.derived.items():
        if v is None:
            continue
        label = k.replace("_mm", "").replace("_", " ")
        rack_rows.append((label, num(v) if isinstance(v, float) else fmt(v), "mm"))
    comp = [(num(r["r_min_mm"]), num(r["r_max_mm"]), f"{r['phi_min_deg']:.2f} … {r['phi_max_deg']:.2f}"
             if math.isfinite(r["phi_min_deg"]) else "—", r["source"])
            for r in sorted(ev.composition, key=lambda r: -r["r_max_mm"])]
    return ("<div class='cols'>"
            f"<div><h3>Radii</h3>{table(('quantity', 'value', 'unit'), radii)}"
            f"<h3>{cs} tooth: which FS part forms which zone</h3>"
            f"{table(('R from (mm)', 'R to (mm)', 'φ (deg)', 'formed by'), comp)}</div>"
            f"<div><h3>{'Rack' if ev.rack is not None else 'FS tooth'}, derived</h3>"
            f"{table(('quantity', 'value', 'unit'), rack_rows)}</div></div>")


def inspection(data: dict) -> str:
    """The tables of :func:`strainwave.outputs.inspection.inspection_data`."""
    parts = []
    for title, rows in data.items():
        cells = [(label, num(value, 7) if isinstance(value, float) else fmt(value), unit, note)
                 for label, value, unit, note in rows]
        parts.append(f"<div class='keep'><h3>{html.escape(title)}</h3>"
                     f"{table(('quantity', 'value', 'unit', 'note'), cells)}</div>")
    return "".join(parts)


def scope(drive) -> str:
    """What is and is not computed, the mating spline named as ``drive``'s."""
    spline = mating_names(drive).in_full
    return table(("", ""), [(head, text.format(spline=spline)) for head, text in SCOPE])
