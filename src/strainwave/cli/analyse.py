"""``strainwave analyse``: the drive as built, over a turn, across the face width and under load."""

from __future__ import annotations

import sys
from dataclasses import asdict
from pathlib import Path

from strainwave.cli.common import (UsageError, check_folder_writable, check_writable, design_argument, float_in, int_in,
                                   json_to_stdout, load_with_source, write_json)
from strainwave.asbuilt import OFFSET_MODES
from strainwave.design import limits
from strainwave.outputs.asbuilt_report import half_steps_note, lost_motion_note
from strainwave.text import fixed

#: Face-width sections when --sections is left out.
DEFAULT_SECTIONS = 3


def modification_notes(design) -> list[str]:
    """Lines on [modification] keys that have no effect (accepted: harmless, docs/asbuilt.md)."""
    m = design.modification
    if m.tip_relief_height is not None and not m.tip_relief:
        return [f"  note: [modification] tip_relief_height = {m.tip_relief_height:g} mm has no effect: "
                "tip_relief is 0, so there is no relief for it to shape"]
    return []


def modification_lines(ev) -> list[str]:
    """The design summary's lines on a [modification] (empty without one): major-axis clearances, um;
    and a note on any modification key that has no effect."""
    m = ev.figures.get("modification")
    notes = modification_notes(ev.design)
    if m is None:
        return notes
    return [f"  as built ([modification]; every figure above, the plots and exports use the modified pair): "
            f"root clearance {fixed(m['root_clearance_um'])} um, tip clearance {fixed(m['tip_clearance_um'])} um at "
            f"the major axis; play from the thickness allowances {fixed(m['angular_play_from_allowances_arcsec'], 2)} "
            "arcsec"] + notes


#: A TE harmonic below this (arcsec) prints as 0.0000 (four decimals): a TE whose every harmonic is, is flat.
FLAT_TE_ARCSEC = 0.5e-4

#: What --offsets exact costs, for the help and the UNRELIABLE line (measured: docs/asbuilt.md).
EXACT_COST = ("slower: about 0.06 s a generator step, 1 min a turn at 4 steps on the paper's drive, each "
              "face-width section a turn of its own")


def _exact_offsets_line(f: dict) -> str:
    n = f["offsets_exact_teeth_not_closing"]
    return ("  runout and misalignment solved exactly at every generator step (--offsets exact; docs/asbuilt.md): "
            "the TE extremes are the samples' (not refined between them)"
            + (f"; {n} tooth {'closing' if n == 1 else 'closings'} of the first-order model not found (no "
               "torque-carrying closing within the search: the flank stays open, or touches only radially)" if n else ""))


def _offset_check_line(f: dict) -> str:
    c = f["offset_model_check"]
    at = f"exact solves at WG {', '.join(f'{a:.0f}' for a in c['psi_deg'])} deg"
    n = c["jammed_teeth"]
    why = "no torque-carrying closing within the search: the flank stays open, or touches only radially"
    jam = f", {n} tooth {'closing' if n == 1 else 'closings'} not found by the exact solve ({why})" if n else ""
    if c["te_arcsec"] is None:
        # No tooth closes in the exact solves: nothing to compare, which is not a zero difference.
        return (f"  runout and misalignment enter to first order (docs/asbuilt.md); {at}: no tooth closes in the "
                f"exact solves ({c['jammed_teeth']} teeth; {why}), so the first-order model could not be checked")
    line = (f"  runout and misalignment enter to first order (docs/asbuilt.md); {at} differ by up to "
            f"{fixed(c['te_arcsec'])} (TE), {fixed(c['tooth_arcsec'])} (any tooth) over the "
            f"{c['compared_teeth']} tooth closings both find{jam}")
    if c["jammed_first"]:
        line += (f"; at {c['jammed_first']} of the checks such a tooth is the model's first to close, which moves "
                 f"its TE by up to {fixed(c['te_jammed_arcsec'])}")
    if not c["reliable"]:
        from strainwave.asbuilt.exact import OFFSET_MODEL_SHARE
        bound = c["bound_arcsec"]
        why = [w for w, v in (("its TE is that far from the exact solves", c["te_arcsec"]),
                              ("teeth only it closes move its TE that far", c["te_jammed_arcsec"])) if v > bound]
        if c["checks_without_exact_closing"]:
            why.append(f"at {c['checks_without_exact_closing']} of the checks the exact solve closes none of the "
                       "teeth it closes")
        line += (f"\n  UNRELIABLE: the first-order offset model: {' and '.join(why)} (more than {OFFSET_MODEL_SHARE:g} "
                 f"of the TE p-p, {fixed(bound)}): the figures of this turn with runout or misalignment do not hold "
                 f"here; --offsets exact solves every step with the offsets ({EXACT_COST})")
    return line


def turn_lines(f: dict, d) -> list[str]:
    """The summary's lines on one wave-generator turn (docs/asbuilt.md, definitions)."""
    spline = d.drive.mating_spline
    lines = [f"Over one wave-generator turn against the {spline} ({f['wg_steps_per_cs_pitch']} step{'s' * (f['wg_steps_per_cs_pitch'] != 1)} per {spline} "
             f"pitch; it repeats {f['wg_turns_per_output_turn']:g} times per output turn)"]
    overlap, tolerance = f["cs_thickness_allowance_to_clear_um"], f["interference_tolerance_um"]
    lines.append(f"  backlash (dead band)        {fixed(f['backlash_min_arcsec'])} .. {fixed(f['backlash_max_arcsec'])}"
                 + (f"   INTERFERENCE: the flanks overlap by {overlap:.3f} um on r_G" if f["interference_as_built"] else ""))
    if f["interference_as_built"]:
        cause = "these errors" if d.errors.any else "this pair as designed, with no errors given,"
        lines.append(f"    (beyond the interference tolerance {tolerance:g} um: the rigid drive cannot take {cause} "
                     f"without deflecting, it is preloaded; a {spline} thickness allowance of {overlap:.2f} um"
                     + (" more than the design's" if d.modification.cs_thickness_allowance else "")
                     + " clears it, first order)")
    elif overlap > 0:
        lines.append(f"    (zero backlash: the flanks overlap by {overlap * 1e3:.2g} nm on r_G at the most, within the "
                     f"interference tolerance {tolerance:g} um)")
    note = lost_motion_note(f["lost_motion_arcsec"])
    lines.append(f"  lost motion (mean band)     {fixed(f['lost_motion_arcsec'])}" + (f"   ({note})" if note else ""))
    if f["tooth_backlash_min_arcsec"] is None:
        lines.append(f"  tooth backlash (both flanks of one tooth): not measured: {f['tooth_backlash_note']}")
    else:
        from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION
        lines.append(f"  smallest tooth backlash     {fixed(f['tooth_backlash_min_arcsec'])} (both flanks of one tooth; "
                     f"contacts with a lever under {f['radial_lever_limit_mm_per_rad']:.2f} mm/rad = "
                     f"{RADIAL_LEVER_FRACTION:g} r_G are radial and close no flank)")
    if f["closures_not_polished"]:
        lines.append(f"  {f['closures_not_polished']} closing angles are not polished on the exact outline: the sampled "
                     "solve stands (the clearance jumps there: a contact leaving over the CS tip corner), or the "
                     "exact outline's clearance at the closing is not nil (a sliding contact not settled)")
    exact = f["offsets_mode"] == "exact"
    extremes = [] if exact else [(side, e) for side, key in (("drive", "transmission_error_extremes"),
                                                             ("reverse", "transmission_error_reverse_extremes"))
                                 for e in f[key]]
    jumps = [f"{e['extreme']} {side} at WG {e['jump_wg_deg']:.2f} deg" for side, e in extremes if e["jump_wg_deg"] is not None]
    unzoomed = [f"{e['extreme']} {side}, its first bracket left unzoomed at WG {e['unzoomed_bracket_wg_deg']:.2f} deg"
                for side, e in extremes if not e["refined"]]
    refined = len(extremes) - len(unzoomed)
    how = ("extremes refined between the samples" if not unzoomed else
           "no extreme refined for sure (below)" if not refined else
           f"{refined} of the {len(extremes)} extremes refined between the samples (below)")
    lines.append(f"  transmission error p-p      {fixed(f['transmission_error_pp_arcsec'], 4)} (drive), "
                 f"{fixed(f['transmission_error_reverse_pp_arcsec'], 4)} (reverse): "
                 + ("at the samples (exact offsets)" if exact else
                    f"{how} (sampled: {fixed(f['transmission_error_pp_sampled_arcsec'], 4)}, "
                    f"{fixed(f['transmission_error_reverse_pp_sampled_arcsec'], 4)})"))
    if jumps:
        lines.append(f"    at a jump of the TE ({'; '.join(jumps)}): the TE's limit beside the jump, where a tooth's "
                     f"closing jumps between features (e.g. its branch ending as its FS tip corner passes under the "
                     f"{spline} tip circle), to within the zoom's last cell of the jump")
    if unzoomed:
        lines.append(f"    not refined ({'; '.join(unzoomed)}): more brackets of the samples may pass it than are zoomed "
                     "(a TE that jumps often), so the p-p may move with --steps")
    top = sorted(f["transmission_error_harmonics"], key=lambda h: -h["amplitude_arcsec"])[:4]
    if top and top[0]["amplitude_arcsec"] < FLAT_TE_ARCSEC:
        # Every amplitude prints as 0.0000: the TE is flat (an ideal pair, or errors that move no tooth).
        lines.append(f"  TE harmonics: none of {FLAT_TE_ARCSEC:g} arcsec or more (the TE is flat over the turn)")
    else:
        lines.append("  TE harmonics (order per WG turn: amplitude) " +
                     ", ".join(f"{h['order_per_wg_turn']}: {fixed(h['amplitude_arcsec'], 4)}" for h in top))
    lines.append(f"  engaged teeth (within {f['engaged_clearance_um']:g} um) {f['engaged_teeth_min']} .. "
                 f"{f['engaged_teeth_max']} (drive), {f['engaged_teeth_reverse_min']} .. {f['engaged_teeth_reverse_max']} (reverse)")
    if f["offsets_mode"] is not None:
        lines.append(_exact_offsets_line(f) if exact else _offset_check_line(f))
        lines.append(f"  smallest root clearance over the turn (ring offset along the major axis) "
                     f"{fixed(f['root_clearance_min_um'])} um")
    return lines


def section_lines(result, sections_option: int | None) -> list[str]:
    """The summary's table of face-width sections, or why there is none."""
    if not result.sections:
        why = "the design gives no [drive] face_width and cup_length (no coning)"
        return [f"Sections across the face width: none: {why}"
                + (f"; --sections {sections_option} has no effect" if sections_option is not None else "")]
    lines = ["Sections across the face width (z from the diaphragm; near contact: clearance <= "
             f"{result.sections[0]['near_contact_tolerance_um']:g} um, [analysis] near_contact_tolerance, its end the "
             "largest phi in it; TE pp at the samples)"]
    lines.append(f"  {'z mm':>6s} {'w0 mm':>8s} {'end deg':>9s} {'near %':>9s} {'min cl um':>9s} "
                 f"{'backlash arcsec':>19s} {'TE pp':>7s} {'relief um':>9s}")
    for s in result.sections:
        flag = " interference" if s["interference"] else ""
        flag += " contact lost" if s["contact_lost"] else ""
        lost = s.get("offsets_exact_teeth_not_closing")
        flag += f" ({lost} exact closing{'' if lost == 1 else 's'} not found)" if lost else ""
        end = "none" if s["near_contact_end_deg"] is None else f"{s['near_contact_end_deg']:.2f}"
        lines.append(f"  {s['z_mm']:6.2f} {s['w0_mm']:8.5f} {end:>9s} {s['near_contact_percent']:9.1f} "
                     f"{fixed(s['min_clearance_um'], 3, 9)} {fixed(s['backlash_min_arcsec'], 2, 9)}.."
                     f"{fixed(s['backlash_max_arcsec'], 2, 8)} {fixed(s['transmission_error_pp_sampled_arcsec'], 3, 7)} "
                     f"{fixed(s['suggested_relief_um'], 3, 9)}" + (" (main)" if s["main"] else "") + flag)
    lines.append("  suggested FS relief (interference beyond the main section's), fitted per face through 0 at z_main; "
                 "misfit: largest |fit - section relief| on the face")
    return lines + [relief_line(result.figures["relief"], face) for face in ("rear", "front")]


def relief_line(r: dict, face: str) -> str:
    """One face's relief fits (asbuilt.coning.relief_per_face), or why it has none."""
    n = r[face + "_section_count"]
    # One section and z_main (relief 0 there) fix both fits: their misfit is 0 by construction.
    head = (f"    {face + ' face':<10s} (edge z {r[face + '_edge_z_mm']:.2f} mm, "
            + ("1 section, which both fits pass through" if n == 1 else f"{n} sections") + "): ")
    lost = "; contact lost there, which no relief restores" if r[face + "_contact_lost"] else ""
    if not n:
        return head + "no section off z_main on this face" + lost
    if not r[face + "_needs_relief"]:
        return head + "none needed (0)" + lost
    fits = [f"{shape} {fixed(r[f'{face}_{shape}_{key}'], digits)} {unit} ({fixed(r[f'{face}_{shape}_edge_relief_um'])} um "
            f"at the edge, misfit {fixed(r[f'{face}_{shape}_max_misfit_um'])} um)"
            for shape, key, digits, unit in (("linear", "slope_um_per_mm", 3, "um/mm"),
                                             ("parabolic", "coefficient_um_per_mm2", 4, "um/mm^2"))]
    return head + " or ".join(fits) + lost


def load_lines(result, torque_option: float | None) -> list[str]:
    """The summary's lines on the load sharing, or why there is none."""
    ld = result.load
    if not ld:
        if torque_option is not None:
            return ["Load: none: --torque 0 asks for no load sharing (give a torque above 0 N m)"]
        return ["Load: none: [load] torque_nm is 0, the unloaded drive (give --torque N_M or [load] torque_nm "
                "for the load sharing)"]
    if "note" in ld:
        return [f"Load: {ld['note']}" + (f" (--torque {torque_option:g} has no effect)" if torque_option is not None else "")]
    lines = [f"Load sharing at T = {ld['torque_nm']:g} N m (contact stiffness {ld['loaded_contact_stiffness_min_n_per_mm']:.4g} "
             f".. {ld['loaded_contact_stiffness_max_n_per_mm']:.4g} N/mm over the loaded contacts, each alone on its "
             f"tooth: {ld['tooth_stiffness_source']})"]
    coupling = ld["two_point_coupling_max"]
    n = ld["load_sampled_steps_per_cs_pitch"]
    steps = f"{n} sampled generator step{'s' if n != 1 else ''} per CS pitch"
    lines.append(f"  over the {ld['load_sampled_generator_angles']} generator angles of the turn ({steps}, --steps): "
                 "the peak tooth, the stresses at it and the ranges and counts below are the extremes at those "
                 "samples; the turn between them may load a tooth more")
    lines.append(f"  loaded teeth {ld['loaded_teeth_min']} .. {ld['loaded_teeth_max']} (at most "
                 f"{ld['teeth_loaded_at_two_points_max']} at two points"
                 + (f", coupled up to C_12/sqrt(C_11 C_22) = {coupling:.3f}" if coupling is not None else "")
                 + f"); peak tooth load {ld['peak_tooth_load_n']:.2f} N normal, the largest over the {steps} ("
                 + (f"{ld['peak_tooth_load_at_half_steps_n']:.2f} N at half the steps; "
                    if ld["peak_tooth_load_at_half_steps_n"] is not None else "")
                 + f"uniform estimate "
                 f"pi T/(Z_R L) = {ld['uniform_estimate_normal_n']:.2f} N, L {ld['loaded_contact_lever_mean_mm_per_rad']:.2f} "
                 f"mm/rad the loaded contacts' mean lever); it carries {ld['peak_tooth_torque_nm']:.3f} N m of the "
                 f"torque, {ld['peak_tooth_force_at_cs_pitch_circle_n']:.2f} N at the CS pitch circle")
    lines.append(f"  mesh stiffness {ld['mesh_stiffness_n_m_per_arcmin']:.1f} N m/arcmin (mean over the turn); wind-up "
                 f"past first contact {fixed(ld['windup_at_psi0_arcsec'])} arcsec (generator at 0 deg)")
    lines.append(f"  note: {ld['stiffness_note']}")
    if "third_contact_note" in ld:
        lines.append(f"  note: {ld['third_contact_note']}")
    hertz = (f"Hertz contact {ld['contact_stress_mpa']:.1f} MPa (R_x {ld['relative_radius_mm']:.3f} mm)"
             if "contact_stress_mpa" in ld else ld["contact_stress_note"])
    if "smooth_contact_stress_mpa" in ld:
        hertz += (f"; the most loaded smooth contact then ({ld['smooth_load_n']:.2f} N, phi "
                  f"{ld['smooth_contact_phi_deg']:.2f} deg, {ld['smooth_contact_part']}): Hertz "
                  f"{ld['smooth_contact_stress_mpa']:.1f} MPa (R_x {ld['smooth_relative_radius_mm']:.3f} mm)")
    two = f", {ld['peak_contact_load_n']:.2f} N of it on this contact" if ld["peak_tooth_contacts_loaded"] > 1 else ""
    lines.append(f"  at the peak-loaded tooth (phi {ld['peak_tooth_phi_deg']:.2f} deg; its most loaded contact: "
                 f"{ld['peak_contact_part']}, {ld['peak_contact_height_mm']:.3f} mm above the neutral curve{two}, "
                 f"{ld['peak_contact_stiffness_n_per_mm']:.4g} N/mm alone on its tooth):")
    if "peak_contact_rim_share_of_compliance" in ld:
        lines.append(f"  its compliance alone: rim bending (rim {ld['rim_thickness_mm']:.3f} mm) "
                     f"{100 * ld['peak_contact_rim_share_of_compliance']:.1f} %, Hertz contact "
                     f"{100 * ld['peak_contact_hertz_share_of_compliance']:.1f} %, the rest the tooth's cantilever")
    lines.append(f"  root stress {ld['root_stress_mpa']:.1f} MPa (Lewis {ld['lewis_mpa']:.1f} x K_t "
                 f"{ld['stress_concentration']:.3f}); {hertz}")
    for note in ("root_stress_note", "stress_concentration_note"):
        if note in ld:
            lines.append(f"  note: {ld[note]}")
    return lines + step_lines(ld)


def step_lines(ld) -> list[str]:
    """Whether the load peak moves with the step count (asbuilt.load_steps), where it was checked."""
    note = half_steps_note(ld)
    return [f"  note: {note}"] if note else []


def summary(result, torque_option: float | None = None, sections_option: int | None = None) -> str:
    """The command's summary; ``torque_option`` and ``sections_option`` are the options as given (None:
    left out), so that one without effect is said to be."""
    f = result.figures
    d = result.evaluation.design
    e = d.errors
    lines = [f"strainwave analyse: {d.name} (the drive as built; angles at the output, arcsec)", ""]
    m = d.modification
    lines.append(f"Modifications: root clearance {m.root_clearance * 1e3:g} um, thickness allowance FS "
                 f"{m.fs_thickness_allowance * 1e3:g} / CS {m.cs_thickness_allowance * 1e3:g} um, tip relief "
                 f"{m.tip_relief * 1e3:g} um")
    lines += modification_notes(d)
    lines.append(f"Errors: cam {e.cam_amplitude * 1e3:g} um, WG runout {e.wg_runout * 1e3:g} um, CS runout "
                 f"{e.cs_runout * 1e3:g} um, misalignment {e.misalignment * 1e3:g} um, thickness FS "
                 f"{e.fs_thickness * 1e3:g} / CS {e.cs_thickness * 1e3:g} um")
    spline = d.drive.mating_spline
    lines.append(f"  clearance at the major axis, the cam error included: root (FS tip to {spline} root) "
                 f"{fixed(f['root_clearance_um'])} um, "
                 f"tip ({spline} tip to FS root) {fixed(f['tip_clearance_um'])} um")
    lines += ["", *turn_lines(f, d), "", *section_lines(result, sections_option), "", *load_lines(result, torque_option)]
    warned = result.evaluation.warnings
    if warned:
        lines += ["", "The design's warnings (strainwave design gives them with its checks):", *(f"  - {w}" for w in warned)]
    return "\n".join(lines)


def _cmd(args) -> int:
    from strainwave.asbuilt.analysis import analyse
    from strainwave.design.results import jsonable, strainwave_version
    design, source = load_with_source(args)
    # --json - is standard output, as for `strainwave design`: the JSON is its only content, and the
    # summary and the "wrote" lines go to standard error.
    to_stdout = json_to_stdout(args.json)
    if args.json is not None and not to_stdout:
        check_writable(args.json, args.force)
    if args.out is not None:
        check_folder_writable(args.out)
        if args.out.is_dir() and any(args.out.glob("asbuilt_*")) and not args.force:
            raise UsageError(f"{args.out} already holds as-built figures or curves; pass --force to overwrite them")
    sections = DEFAULT_SECTIONS if args.sections is None else args.sections
    result = analyse(design, args.torque, sections, args.steps, offsets=args.offsets)
    stream = sys.stderr if to_stdout else sys.stdout
    print(summary(result, args.torque, args.sections), file=stream)
    if args.json is not None:
        # Where the figures came from, as design --json records it, and the design's own warnings (a
        # Young's modulus typed in GPa warns there and scales every stiffness here).
        data = {"strainwave_version": strainwave_version(), "input": asdict(source),
                "command": getattr(args, "command_line", None), "name": design.name,
                "warnings": list(result.evaluation.warnings), "figures": result.figures,
                "load_per_tooth_at_psi0_n": result.load.get("forces_at_psi0_n", [])}
        if write_json(jsonable(data), args.json):
            print(f"\nwrote {args.json}")
    if args.out is not None:
        from strainwave.outputs.asbuilt_plots import write_curves, write_figures
        for path in write_curves(result, args.out) + write_figures(result, args.out):
            print(f"wrote {path}", file=stream)
    return 0


def register(sub) -> None:
    p = sub.add_parser("analyse", help="the drive as built: backlash, transmission error, sections, load")
    design_argument(p)
    top = limits.LOAD_BOUNDS["torque_nm"][1]         # the design file's bound on [load] torque_nm
    top_text = f"{top:.0e}".replace("e+0", "e")       # "1e7", as a person writes it
    p.add_argument("--torque", type=float_in(0.0, top), default=None, metavar="N_M",
                   help=f"output torque for the load sharing, 0 to {top_text} N m (0: none); default [load] torque_nm")
    p.add_argument("--sections", type=int_in(1, 41, "face-width sections"), default=None, metavar="N",
                   help=f"face-width sections, 1 to 41 (default {DEFAULT_SECTIONS}), evenly from the rear face to the "
                        "front, with the main section added where they miss it; needs [drive] face_width and cup_length")
    p.add_argument("--steps", type=int_in(1, 64, "a finer step only refines the curves"), default=4, metavar="N",
                   help="wave-generator steps per CS pitch, 1 to 64 (default 4)")
    p.add_argument("--offsets", choices=OFFSET_MODES, default="first-order",
                   help="how runout and misalignment enter (default first-order): first-order: to first order, "
                        "checked against exact solves at a few steps (UNRELIABLE where it does not hold); exact: every "
                        f"step solved with the offsets ({EXACT_COST}), the TE extremes at the samples")
    p.add_argument("--json", type=Path, metavar="FILE",
                   help="write the figures as JSON to FILE; '-' writes it to standard output and the summary to "
                        "standard error")
    p.add_argument("--out", type=Path, metavar="FOLDER", help="write the figures (PNG, SVG) and curves (CSV) here")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(func=_cmd)
