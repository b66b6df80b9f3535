"""The report's as-built section: backlash, transmission error, sections and load (docs/asbuilt.md).

:func:`asbuilt_section` returns the HTML for :func:`strainwave.outputs.report.report_html`; it is empty
for a design without ``[modification]``, ``[errors]``, a face width or a torque (the ideal drive's
as-built figures are the design's own).
"""

from __future__ import annotations

import html
import math

from strainwave.text import fixed


def lost_motion_note(lost_motion_arcsec: float) -> str:
    """Why a negative lost motion is no play: the dead band is an overlap (interference) there; empty
    for one that does not print as negative."""
    if math.isfinite(lost_motion_arcsec) and float(fixed(lost_motion_arcsec)) < 0:
        return ("negative: the dead band is an overlap (interference), so the lost motion is a mean overlap "
                "(the drive preloaded), not a play")
    return ""


def half_steps_note(ld) -> str:
    """What the load figures at half the steps say (asbuilt.load_steps), in the summary's notes and the
    report's row alike: why they were not checked, or that the load peak is not converged in the step
    count; empty where they agree with those at every step."""
    if ld["load_peak_moves_at_half_steps"] is None:
        return f"the load peak's convergence in the step count is {ld['load_step_convergence_note']}"
    if not ld["load_peak_moves_at_half_steps"]:
        return ""
    return (f"the load peak is not converged in the step count: at half the steps "
            f"({ld['load_sampled_steps_per_cs_pitch'] // 2} per CS pitch) the peak tooth load reads "
            f"{ld['peak_tooth_load_at_half_steps_n']:.2f} N and its root stress {ld['root_stress_at_half_steps_mpa']:.1f} "
            f"MPa, {100 * ld['load_change_from_half_steps']:.2f} % from these, beyond the tolerance "
            f"{100 * ld['load_step_convergence_tolerance']:g} %: raise --steps")


def has_asbuilt(design) -> bool:
    e = design.errors
    return bool(design.modification.any or e.offsets or e.cam_amplitude or e.fs_thickness or e.cs_thickness
                or design.face.face_width is not None or design.load.torque_nm > 0)


def asbuilt_section(ev) -> str:
    # Imported here: the summary helpers above are used by every command's start (cli.main).
    from strainwave.asbuilt.analysis import analyse
    from strainwave.outputs.asbuilt_plots import figures
    from strainwave.outputs.report import figure_svg

    if not has_asbuilt(ev.design):
        return ""
    result = analyse(ev.design, ev=ev)
    f = result.figures
    lost_note = lost_motion_note(f["lost_motion_arcsec"])
    rows = [("root clearance at the major axis, the cam error included", f"{fixed(f['root_clearance_um'])} um"),
            ("tip clearance at the major axis, the cam error included", f"{fixed(f['tip_clearance_um'])} um"),
            ("backlash (dead band) over a turn", f"{fixed(f['backlash_min_arcsec'])} .. {fixed(f['backlash_max_arcsec'])} arcsec"
             + (f" — interference (the flanks overlap by {f['cs_thickness_allowance_to_clear_um']:.3f} µm on r_G, "
                f"beyond the interference tolerance {f['interference_tolerance_um']:g} µm; a CS thickness allowance "
                f"of {f['cs_thickness_allowance_to_clear_um']:.2f} µm clears it)" if f["interference_as_built"] else "")),
            ("lost motion (mean dead band)", f"{fixed(f['lost_motion_arcsec'])} arcsec"
             + (f" ({lost_note})" if lost_note else "")),
            ("transmission error p-p (drive / reverse)",
             f"{fixed(f['transmission_error_pp_arcsec'], 4)} / {fixed(f['transmission_error_reverse_pp_arcsec'], 4)} arcsec"),
            (f"engaged teeth (within {f['engaged_clearance_um']:g} um)", f"{f['engaged_teeth_min']} .. {f['engaged_teeth_max']}")]
    ld = f.get("load", {})
    if "peak_tooth_load_n" in ld:
        rows += [(f"peak tooth load at {ld['torque_nm']:g} N m, the largest over the "
                  f"{ld['load_sampled_steps_per_cs_pitch']} sampled generator steps per CS pitch",
                  f"{ld['peak_tooth_load_n']:.2f} N "
                  f"normal (uniform estimate {ld['uniform_estimate_normal_n']:.2f} N), {ld['loaded_teeth_min']} .. {ld['loaded_teeth_max']} teeth"),
                 ("the same at half the steps", half_steps_note(ld) or
                  f"{ld['peak_tooth_load_at_half_steps_n']:.2f} N, root stress {ld['root_stress_at_half_steps_mpa']:.1f} MPa"),
                 ("mesh torsional stiffness", f"{ld['mesh_stiffness_n_m_per_arcmin']:.1f} N m/arcmin ({ld['stiffness_note']})"
                  + (f"; {ld['third_contact_note']}" if "third_contact_note" in ld else "")),
                 ("root stress at the peak-loaded tooth", f"{ld['root_stress_mpa']:.1f} MPa"
                  + "".join(f" ({ld[k]})" for k in ("root_stress_note", "stress_concentration_note") if k in ld)),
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
                f"{s['z_mm']:.2f}", f"{s['w0_mm']:.5f}", "none" if s["near_contact_end_deg"] is None else f"{s['near_contact_end_deg']:.2f}",
                f"{s['near_contact_percent']:.1f}",
                fixed(s['min_clearance_um']), f"{fixed(s['backlash_min_arcsec'], 2)} .. {fixed(s['backlash_max_arcsec'], 2)}",
                fixed(s['suggested_relief_um']),
                " ".join(flag for flag, on in (("main", s["main"]), ("interference", s["interference"]),
                                               ("contact lost", s["contact_lost"])) if on))) + "</tr>"
            for s in result.sections)
        secs = ("<h3>Sections across the face width</h3><table><tr>" + "".join(f"<th>{h}</th>" for h in head)
                + "</tr>" + body + "</table>")
    figs = "".join(f"<figure id='{name}'>{figure_svg(fn(result), name)}</figure>" for name, fn in figures(result))
    return f"<h2>The drive as built</h2>\n{table}\n{secs}\n{figs}\n"
