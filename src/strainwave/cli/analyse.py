"""``strainwave analyse``: the drive as built, over a turn, across the face width and under load."""

from __future__ import annotations

import json
from pathlib import Path

from strainwave.cli.common import UsageError, check_folder_writable, check_writable, design_argument, float_in, int_in, load_from_args


def modification_lines(ev) -> list[str]:
    """The design summary's lines on a [modification] (empty without one): major-axis clearances, um."""
    m = ev.figures.get("modification")
    if m is None:
        return []
    return [f"  as built ([modification]; every figure above, the plots and exports use the modified pair): "
            f"root clearance {m['root_clearance_um']:.3f} um, tip clearance {m['tip_clearance_um']:.3f} um at the "
            f"major axis; play from the thickness allowances {m['angular_play_from_allowances_arcsec']:.2f} arcsec"]


def summary(result) -> str:
    f = result.figures
    d = result.evaluation.design
    e = d.errors
    lines = [f"strainwave analyse: {d.name} (the drive as built; angles at the output, arcsec)", ""]
    m = d.modification
    lines.append(f"Modifications: root clearance {m.root_clearance * 1e3:g} um, thickness allowance FS "
                 f"{m.fs_thickness_allowance * 1e3:g} / CS {m.cs_thickness_allowance * 1e3:g} um, tip relief "
                 f"{m.tip_relief * 1e3:g} um")
    lines.append(f"Errors: cam {e.cam_amplitude * 1e3:g} um, WG runout {e.wg_runout * 1e3:g} um, CS runout "
                 f"{e.cs_runout * 1e3:g} um, misalignment {e.misalignment * 1e3:g} um, thickness FS "
                 f"{e.fs_thickness * 1e3:g} / CS {e.cs_thickness * 1e3:g} um")
    lines.append(f"  clearance at the major axis: root (FS tip to CS root) {f['root_clearance_um']:.3f} um, "
                 f"tip (CS tip to FS root) {f['tip_clearance_um']:.3f} um")
    lines.append("")
    lines.append(f"Over one wave-generator turn ({f['wg_steps_per_cs_pitch']} steps per CS pitch; it repeats "
                 f"{d.drive.ratio:g} times per output turn)")
    overlap, tolerance = f["cs_thickness_allowance_to_clear_um"], f["interference_tolerance_um"]
    lines.append(f"  backlash (dead band)        {f['backlash_min_arcsec']:.3f} .. {f['backlash_max_arcsec']:.3f}"
                 + (f"   INTERFERENCE: the flanks overlap by {overlap:.3f} um on r_G" if f["interference_as_built"] else ""))
    if f["interference_as_built"]:
        lines.append(f"    (beyond the interference tolerance {tolerance:g} um: the rigid drive cannot take these errors "
                     f"without deflecting, it is preloaded; a CS thickness allowance of {overlap:.2f} um clears it, "
                     "first order)")
    elif overlap > 0:
        lines.append(f"    (zero backlash: the flanks overlap by {overlap * 1e3:.2g} nm on r_G at the most, within the "
                     f"interference tolerance {tolerance:g} um)")
    lines.append(f"  lost motion (mean band)     {f['lost_motion_arcsec']:.3f}")
    if f["closures_not_polished"]:
        lines.append(f"  {f['closures_not_polished']} closing angles stand at the sampled solve (the clearance jumps "
                     "there: a contact leaving over the CS tip corner), not polished on the exact outline")
    lines.append(f"  transmission error p-p      {f['transmission_error_pp_arcsec']:.4f} (drive), "
                 f"{f['transmission_error_reverse_pp_arcsec']:.4f} (reverse)")
    top = sorted(f["transmission_error_harmonics"], key=lambda h: -h["amplitude_arcsec"])[:4]
    lines.append("  TE harmonics (order per WG turn: amplitude) " +
                 ", ".join(f"{h['order_per_wg_turn']}: {h['amplitude_arcsec']:.4f}" for h in top))
    lines.append(f"  engaged teeth (within {f['engaged_clearance_um']:g} um) {f['engaged_teeth_min']} .. "
                 f"{f['engaged_teeth_max']} (drive), {f['engaged_teeth_reverse_min']} .. {f['engaged_teeth_reverse_max']} (reverse)")
    if f["offsets_first_order"]:
        c = f["offset_model_check"]
        lines.append(f"  runout and misalignment enter to first order (docs/asbuilt.md); exact solves at WG "
                     f"{', '.join(f'{a:.0f}' for a in c['psi_deg'])} deg differ by up to {c['te_arcsec']:.3f} (TE), "
                     f"{c['tooth_arcsec']:.3f} (any tooth)" + (f", {c['jammed_teeth']} teeth jammed radially" if c["jammed_teeth"] else ""))
        lines.append(f"  smallest root clearance over the turn (ring offset along the major axis) "
                     f"{f['root_clearance_min_um']:.3f} um")
    if result.sections:
        lines.append("")
        lines.append("Sections across the face width (z from the diaphragm; near contact: clearance <= "
                     f"{result.sections[0]['near_contact_tolerance_um']:g} um, [analysis] near_contact_tolerance)")
        lines.append(f"  {'z mm':>6s} {'w0 mm':>8s} {'near end':>9s} {'near %':>9s} {'min cl um':>9s} "
                     f"{'backlash arcsec':>19s} {'TE pp':>7s} {'relief um':>9s}")
        for s in result.sections:
            flag = " interference" if s["interference"] else ""
            flag += " contact lost" if s["contact_lost"] else ""
            lines.append(f"  {s['z_mm']:6.2f} {s['w0_mm']:8.5f} {s['near_contact_end_deg']:9.2f} {s['near_contact_percent']:9.1f} "
                         f"{s['min_clearance_um']:9.3f} {s['backlash_min_arcsec']:9.2f}..{s['backlash_max_arcsec']:8.2f} "
                         f"{s['transmission_error_pp_arcsec']:7.3f} {s['suggested_relief_um']:9.3f}"
                         + (" (main)" if s["main"] else "") + flag)
        r = f["relief"]
        lines.append(f"  suggested FS relief from z_main towards both faces: {r['linear_um_per_mm']:.3f} um/mm linear or "
                     f"{r['parabolic_um_per_mm2']:.4f} um/mm^2 parabolic")
    ld = result.load
    if ld:
        lines.append("")
        if "note" in ld:
            lines.append(f"Load: {ld['note']}")
        else:
            lines.append(f"Load sharing at T = {ld['torque_nm']:g} N m (tooth stiffness {ld['tooth_stiffness_n_per_mm']:.4g} "
                         f"N/mm: {ld['tooth_stiffness_source']})")
            lines.append(f"  loaded teeth {ld['loaded_teeth_min']} .. {ld['loaded_teeth_max']}; peak tooth load "
                         f"{ld['peak_tooth_load_n']:.2f} N (tangential {ld['peak_tangential_load_n']:.2f} N; uniform "
                         f"estimate pi T/(r_G Z_R) = {ld['uniform_estimate_n']:.2f} N)")
            lines.append(f"  mesh stiffness {ld['mesh_stiffness_nm_per_arcmin']:.1f} N m/arcmin; wind-up past first "
                         f"contact {ld['windup_arcsec']:.3f} arcsec")
            hertz = (f"Hertz contact {ld['contact_stress_mpa']:.1f} MPa (R_x {ld['relative_radius_mm']:.3f} mm)"
                     if "contact_stress_mpa" in ld else ld["contact_stress_note"])
            if "smooth_contact_stress_mpa" in ld:
                hertz += (f"; the most loaded smooth contact then ({ld['smooth_load_n']:.2f} N, phi "
                          f"{ld['smooth_contact_phi_deg']:.2f} deg, {ld['smooth_contact_part']}): Hertz "
                          f"{ld['smooth_contact_stress_mpa']:.1f} MPa (R_x {ld['smooth_relative_radius_mm']:.3f} mm)")
            if "rim_share_of_compliance" in ld:
                lines.append(f"  rim bending (rim {ld['rim_thickness_mm']:.3f} mm) is {100 * ld['rim_share_of_compliance']:.1f} % "
                             "of the tooth-pair compliance")
            lines.append(f"  at the peak-loaded tooth (phi {ld['peak_tooth_phi_deg']:.2f} deg, {ld['peak_contact_part']}, "
                         f"{ld['peak_contact_height_mm']:.3f} mm above the neutral curve):")
            lines.append(f"  root stress {ld['root_stress_mpa']:.1f} MPa (Lewis {ld['lewis_mpa']:.1f} x K_t "
                         f"{ld['stress_concentration']:.3f}); {hertz}")
            if "root_stress_note" in ld:
                lines.append(f"  note: {ld['root_stress_note']}")
    return "\n".join(lines)


def _cmd(args) -> int:
    from strainwave.asbuilt.analysis import analyse
    from strainwave.design.results import jsonable
    design = load_from_args(args)
    if args.json is not None:
        check_writable(args.json, args.force)
    if args.out is not None:
        check_folder_writable(args.out)
        if args.out.is_dir() and any(args.out.glob("asbuilt_*")) and not args.force:
            raise UsageError(f"{args.out} already holds as-built figures or curves; pass --force to overwrite them")
    result = analyse(design, args.torque, args.sections, args.steps)
    print(summary(result))
    if args.json is not None:
        data = {"name": design.name, "figures": result.figures,
                "load_per_tooth_at_psi0_n": result.load.get("forces_at_psi0_n", [])}
        args.json.write_text(json.dumps(jsonable(data), indent=2) + "\n", encoding="utf-8")
        print(f"\nwrote {args.json}")
    if args.out is not None:
        from strainwave.outputs.asbuilt_plots import write_curves, write_figures
        for path in write_curves(result, args.out) + write_figures(result, args.out):
            print(f"wrote {path}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("analyse", help="the drive as built: backlash, transmission error, sections, load")
    design_argument(p)
    p.add_argument("--torque", type=float_in(0.0, 1e6), default=None, metavar="N_M",
                   help="output torque for the load sharing (N m); default [load] torque_nm")
    p.add_argument("--sections", type=int_in(1, 41, "face-width sections"), default=3, help="face-width sections (default 3)")
    p.add_argument("--steps", type=int_in(1, 64, "a finer step only refines the curves"), default=4, help="wave-generator steps per CS pitch (default 4)")
    p.add_argument("--json", type=Path, help="write the figures as JSON to this file")
    p.add_argument("--out", type=Path, metavar="FOLDER", help="write the figures (PNG, SVG) and curves (CSV) here")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(func=_cmd)
