"""The report's as-built section: backlash, transmission error, sections and load (docs/asbuilt.md).

:func:`asbuilt_section` returns the HTML for :func:`strainwave.outputs.report.report_html`; it is empty
for a design without ``[modification]``, ``[errors]``, a face width or a torque (the ideal drive's
as-built figures are the design's own).
"""

from __future__ import annotations

import html

from strainwave.outputs.asbuilt_plots import figures


def has_asbuilt(design) -> bool:
    e = design.errors
    return bool(design.modification.any or e.offsets or e.cam_amplitude or e.fs_thickness or e.cs_thickness
                or design.face.face_width is not None or design.load.torque_nm > 0)


def asbuilt_section(ev) -> str:
    from strainwave.asbuilt.analysis import analyse
    from strainwave.outputs.report import figure_svg

    if not has_asbuilt(ev.design):
        return ""
    result = analyse(ev.design, ev=ev)
    f = result.figures
    rows = [("root clearance at the major axis", f"{f['root_clearance_um']:.3f} um"),
            ("tip clearance at the major axis", f"{f['tip_clearance_um']:.3f} um"),
            ("backlash (dead band) over a turn", f"{f['backlash_min_arcsec']:.3f} .. {f['backlash_max_arcsec']:.3f} arcsec"
             + (f" — interference (the flanks overlap by {f['cs_thickness_allowance_to_clear_um']:.3f} µm on r_G, "
                f"beyond the interference tolerance {f['interference_tolerance_um']:g} µm; a CS thickness allowance "
                f"of {f['cs_thickness_allowance_to_clear_um']:.2f} µm clears it)" if f["interference_as_built"] else "")),
            ("lost motion (mean dead band)", f"{f['lost_motion_arcsec']:.3f} arcsec"),
            ("transmission error p-p (drive / reverse)",
             f"{f['transmission_error_pp_arcsec']:.4f} / {f['transmission_error_reverse_pp_arcsec']:.4f} arcsec"),
            (f"engaged teeth (within {f['engaged_clearance_um']:g} um)", f"{f['engaged_teeth_min']} .. {f['engaged_teeth_max']}")]
    ld = f.get("load", {})
    if "peak_tooth_load_n" in ld:
        rows += [(f"peak tooth load at {ld['torque_nm']:g} N m", f"{ld['peak_tooth_load_n']:.2f} N "
                  f"(uniform estimate {ld['uniform_estimate_n']:.2f} N), {ld['loaded_teeth_min']} .. {ld['loaded_teeth_max']} teeth"),
                 ("mesh torsional stiffness", f"{ld['mesh_stiffness_nm_per_arcmin']:.1f} N m/arcmin"),
                 ("root stress at the peak-loaded tooth", f"{ld['root_stress_mpa']:.1f} MPa"),
                 ("Hertz contact stress", f"{ld['contact_stress_mpa']:.1f} MPa at the peak-loaded tooth"
                  if "contact_stress_mpa" in ld else ld.get("contact_stress_note", "")
                  + (f"; {ld['smooth_contact_stress_mpa']:.1f} MPa at the most loaded smooth contact "
                     f"({ld['smooth_load_n']:.1f} N)" if "smooth_contact_stress_mpa" in ld else ""))]
    table = "<table>" + "".join(f"<tr><th>{html.escape(a)}</th><td>{html.escape(b)}</td></tr>" for a, b in rows) + "</table>"
    secs = ""
    if result.sections:
        head = ("z (mm)", "w0 (mm)", "near contact ends (deg)", "near contact (%)", "min clearance (um)", "backlash (arcsec)", "relief (um)", "flag")
        body = "".join(
            "<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in (
                f"{s['z_mm']:.2f}", f"{s['w0_mm']:.5f}", f"{s['near_contact_end_deg']:.2f}", f"{s['near_contact_percent']:.1f}", f"{s['min_clearance_um']:.3f}",
                f"{s['backlash_min_arcsec']:.2f} .. {s['backlash_max_arcsec']:.2f}", f"{s['suggested_relief_um']:.3f}",
                ("interference " if s["interference"] else "") + ("contact lost" if s["contact_lost"] else ""))) + "</tr>"
            for s in result.sections)
        secs = ("<h3>Sections across the face width</h3><table><tr>" + "".join(f"<th>{h}</th>" for h in head)
                + "</tr>" + body + "</table>")
    figs = "".join(f"<figure id='{name}'>{figure_svg(fn(result), name)}</figure>" for name, fn in figures(result))
    return f"<h2>The drive as built</h2>\n{table}\n{secs}\n{figs}\n"
