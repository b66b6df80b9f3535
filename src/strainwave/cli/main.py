"""Command line: ``strainwave design|plot|report|suggest|optimise|export|serve|sweep|sweep-plot``.

Every user error (bad design file, existing output) is one line on stderr and exit code 2.
Each subcommand other than ``design`` lives in its own module with a ``register(subparsers)``
function that adds its parser and sets ``func``.
"""

from __future__ import annotations

import argparse
import importlib
import math
import sys
from pathlib import Path

from strainwave import __version__
from strainwave.cli.analyse import modification_lines
from strainwave.cli.common import (Parser, _fmt, check_folder_writable, check_writable, design_argument, json_to_stdout,
                                   load_with_source, write_json)
from strainwave.errors import (EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_OK, DesignError, GeometryError,
                               UsageError, exit_codes_text)
from strainwave.text import fixed, in_modules

#: Modules that add further subcommands (each has ``register(subparsers)``).
COMMAND_MODULES: tuple[str, ...] = ("plot", "optimise", "export", "serve", "analyse", "sweep", "compare")


def _micrometres(mm: float) -> str:
    """A length in um to 0.1 nm; one below that (a contact, solved to ~1e-12 mm) in full,
    so that it does not read as a rounded "-0.0000"."""
    um = mm * 1e3
    return f"{um:.4f} um" if um == 0 or abs(um) >= 5e-5 else f"{um:.1e} um (numerically zero)"


def summary(ev) -> str:
    """The readable summary of an evaluation."""
    d = ev.design
    dr = d.drive
    f = ev.figures
    lines = [f"strainwave design: {d.name}", *([f"  derived from {d.origin}"] if d.origin else []), ""]
    lines.append("Drive")
    # Seen from a pancake drive's dynamic spline, the mating spline has Z_D = Z_R teeth; the radii, the
    # ratio and the nominal deformation are the CS stage's (design.pancake).
    cs_teeth = getattr(dr, "cs_teeth", None)
    mating = (f"Z_D = {dr.circular_spline_teeth} (the dynamic spline; the CS has Z_G = {cs_teeth})" if cs_teeth
              else f"Z_G = {dr.circular_spline_teeth}")
    lines.append(f"  Z_R = {dr.flexspline_teeth}, {mating}, m = {dr.module} mm, ratio {dr.ratio:.1f}")
    lines.append(f"  neutral radius r = {dr.neutral_radius} mm, w_0 = {dr.max_radial_deformation:.9g} mm "
                 f"(m (Z_G - Z_R)/2 = {dr.nominal_deformation:.4g}), h_n = {dr.working_depth} mm")
    lines += wave_generator_lines(f["wave_generator"])
    lines.append(f"  r2 = {dr.fs_pitch_radius:.4f}, r_aR = {dr.fs_tip_radius:.4f}, r_G = {dr.cs_pitch_radius:.4f}, "
                 f"r_aG = {dr.cs_tip_radius:.4f} mm")
    lines.append("")
    family = d.family
    lines.append(f"{'Rack' if family.section == 'rack' else 'Flexspline tooth given directly'} ({family.type}): "
                 f"{family.summary}")
    pairs = False
    for key, value in ev.tooth.derived.items():
        if value is None:
            continue
        if isinstance(value, tuple):
            pairs = True
            value = "(" + ", ".join(f"{v:.6f}" for v in value) + ")"
        lines.append(f"  {key:34s} {_fmt(value)}")
    if pairs and family.section == "rack":
        lines.append("  (a *_point_mm is (x, y) in the rack frame: x from the tooth's axis along the pitch line, y up "
                     "from it; a height_*_mm is the part's (lowest, highest) y)")
    lines.append("")
    lines.append("Flexspline tooth (right flank, root to tip)")
    for seg in ev.fs.flank:
        made = f"from rack {seg.rack_segment.name}" if hasattr(seg, "rack_segment") else "as given"
        lines.append(f"  {seg.name:16s} {made}")
    lines.append(f"  tip thickness on r_aR: {f['fs_tip_thickness_mm']:.5f} mm; undercut: {', '.join(ev.fs.undercut) or 'none'}")
    lines.append("")
    lines.append(f"{'Dynamic spline (DS)' if dr.mating_spline == 'DS' else 'Circular spline'} tooth: which FS part forms which zone "
                 "(R from the centre, mm)")
    lines.append(f"  {'R from':>9s} {'R to':>9s}  {'phi (deg)':>15s}  formed by")
    for row in sorted(ev.composition, key=lambda r: -r["r_max_mm"]):
        # An imported CS was not formed at any phi.
        phi = (f"{fixed(row['phi_min_deg'], 2, 6)} .. {fixed(row['phi_max_deg'], 2, 6)}" if math.isfinite(row["phi_min_deg"])
               else f"{'-':>15s}")
        lines.append(f"  {row['r_min_mm']:9.4f} {row['r_max_mm']:9.4f}  {phi}  {row['source']}")
    lines.append("")
    lines.append("Figures")
    lines.append(f"  meshing start {f['meshing_start_deg']:.3f} deg (smooth flanks only {f['meshing_start_smooth_deg']:.3f}), "
                 f"meshing area {f['meshing_area_percent']:.1f} % (start / 90 deg)")
    lines.append(f"  conjugate contact {f['contact_percent']:.1f} % of the quarter wave: " +
                 ", ".join(f"{a:.3f}-{b:.3f} ({'+'.join(p)})" for (a, b), p in
                           zip(f["contact_intervals_deg"], f["contact_interval_parts"])) + " deg"
                 f"; root contact {', '.join(f'{a:.2f}-{b:.2f}' for a, b in f['root_contact_intervals_deg']) or 'none'} deg"
                 f" (on the {dr.mating_spline} boundary within {f['conjugate_tolerance_mm']:g} mm)")
    lines.append(f"  near contact (clearance <= {f['near_contact_tolerance_mm']:g} mm) {f['near_contact_percent']:.1f} %: " +
                 ", ".join(f"{a:.2f}-{b:.2f}" for a, b in f["near_contact_intervals_deg"]) + " deg")
    lines.append(edge_contact_line(f, dr))
    if f["gap_addendum_outside_mm"] == f["gap_addendum_outside_mm"]:
        lines.append(f"  double envelopes on R {f['gap_zone_radius_mm'][0]:.4f}-{f['gap_zone_radius_mm'][1]:.4f}: "
                     f"E_A outside E_D by up to {f['gap_addendum_outside_mm'] * 1e3:.3f} um (R {f['gap_addendum_outside_radius_mm']:.4f}), "
                     f"E_D outside E_A by up to {f['gap_dedendum_outside_mm'] * 1e3:.3f} um (R {f['gap_dedendum_outside_radius_mm']:.4f}); "
                     f"E_A with the tip corner's path outside E_D by up to "
                     f"{f['gap_addendum_outside_with_tip_corner_mm'] * 1e3:.3f} um")
        # The third is the value the double-envelope gap check judges.
        lines.append("    sensitivity (E_A outside / E_D outside / E_A with the tip corner outside, the gap check's):")
        for key, g in f["gap_sensitivity"].items():
            lines.append(f"      {key:28s} {g['gap_addendum_outside_mm'] * 1e3:7.3f} um / {g['gap_dedendum_outside_mm'] * 1e3:7.3f} um"
                         f" / {g['gap_addendum_outside_with_tip_corner_mm'] * 1e3:7.3f} um")
    else:
        why = next((c.note for c in ev.checks if c.name == "double-envelope gap" and c.note), "")
        lines.append(f"  double envelopes: {why or 'not applicable (no FS addendum and dedendum arcs)'}")
    lines.append(f"  min clearance {_micrometres(f['min_clearance_mm'])} at phi {f['min_clearance_phi_deg']:.2f} deg "
                 f"({f['min_clearance_part']}); largest clearance while meshing {fixed(f['max_clearance_in_meshing_zone_mm'] * 1e3, 3)} um")
    lines += modification_lines(ev)
    lines.append("")
    # The rules write lengths in modules as the paper does ("0.2 m"); here as m_n, not to read as metres.
    lines.append(f"Checks (m_n: the module, {dr.module:g} mm)")
    for c in ev.checks:
        unit = c.unit if c.applicable and c.unit != "count" else ""
        lines.append(f"  [{c.verdict:4s}] {c.name:22s} {_fmt(c.value):>14s} {unit:5s} "
                     f"{c.note if not c.applicable else in_modules(c.rule)}")
    if not ev.passed:
        from strainwave.design.results import failed_checks_phrase
        searched = "rack" if ev.design.family.section == "rack" else "tooth (its family's own parameters)"
        lines.append(f"  {failed_checks_phrase(ev.checks)}: docs/readings.md says how each figure is read "
                     f"(the paper's own example fails two); `strainwave optimise` searches for a {searched} that "
                     "passes all, robustly")
    if ev.warnings:
        lines.append("")
        lines.append("Warnings")
        for w in ev.warnings:
            lines.append(f"  - {w}")
    return "\n".join(lines)


def edge_contact_line(f: dict, drive) -> str:
    """Where the FS tip corner's path lies on the mating spline's wall (the edge-contact check's figure),
    beside the composition table's stretch the corner forms (that one without the tolerance)."""
    cs = drive.mating_spline
    if not f.get("edge_contact"):
        return f"  edge contact: none (the FS tip corner's path forms no {cs} flank)"
    extent = f["edge_contact_radial_extent_mm"]
    phi = ", ".join(f"{a:.3f}-{b:.3f}" for a, b in f["edge_contact_phi_deg"])
    return (f"  edge contact: the FS tip corner's path lies on the {cs} wall (within {f['conjugate_tolerance_mm']:g} mm) "
            f"from r_aG up to R {drive.cs_tip_radius + extent:.4f} mm ({extent * 1e3:.3f} um) at phi {phi} deg (a little "
            f"more than the tip corner's row above, where it is the wall itself)")


def wave_generator_lines(g: dict) -> list[str]:
    """Summary lines of the wave generator's figures (strainwave.drive.rim.wave_generator_figures)."""
    lines = [f"  wave generator: {g['description']}; {g['kinematics']} kinematics"]
    if "cam_semi_major_mm" in g:
        lines.append(f"    cam a_c = {g['cam_semi_major_mm']:.6f} mm, b_c = {g['cam_semi_minor_mm']:.6f} mm; neutral "
                     f"curve {g['neutral_semi_major_mm']:.6f} x {g['neutral_semi_minor_mm']:.6f} mm")
    if "fit_rms_mm" in g:
        lines.append(f"    fit of {g['points']} points: rms {g['fit_rms_mm'] * 1e3:.3f} um, largest "
                     f"{g['fit_max_mm'] * 1e3:.3f} um; perimeter {g['measured_perimeter_mm']:.6f} mm scaled by "
                     f"{g['perimeter_scale']:.9f}")
    h = g["harmonics_mm"]
    lines.append(f"    w(0) = {g['max_radial_deformation_mm']:.6f} mm, minor axis w(90 deg) = "
                 f"{g['minor_axis_deformation_mm']:.6f} mm; harmonics of w (um): "
                 + ", ".join(f"{k} {fixed(v * 1e3, 4, plus=True)}" for k, v in h.items()))
    lines.append(f"    curvature change: largest |dkappa| {g['max_curvature_change_per_mm']:.5e} /mm at phi "
                 f"{g['max_curvature_change_phi_deg']:.2f} deg (r^2 |dkappa| / w_0 = "
                 f"{g['max_curvature_change_r2_per_w0']:.4f}; cosine cam 3)")
    if g["max_rim_bending_stress_mpa"] is not None:
        lines.append(f"    rim bending stress sigma = E s dkappa / 2: largest {g['max_rim_bending_stress_mpa']:.2f} MPa at "
                     f"phi {g['max_curvature_change_phi_deg']:.2f} deg (s = {g['rim_thickness_mm']:g} mm, "
                     f"E = {g['youngs_modulus_mpa']:g} MPa)")
    else:
        lines.append("    rim bending stress: give drive.rim_thickness and [material] youngs_modulus")
    return lines


def _cmd_design(args) -> int:
    from strainwave.design.pipeline import evaluate
    from strainwave.design.results import evaluation_dict
    from strainwave.outputs.exports_csv import write_profiles
    design, source = load_with_source(args)
    to_stdout = json_to_stdout(args.json)
    if args.json is not None and not to_stdout:
        check_writable(args.json, args.force)
    if args.out is not None and args.out.exists():
        if not args.out.is_dir():
            raise UsageError(f"--out {args.out} is a file; give a folder for the CSV profiles")
        if any(args.out.iterdir()) and not args.force:
            raise UsageError(f"{args.out} exists and is not empty; pass --force to write into it")
    if args.out is not None:
        check_folder_writable(args.out)
    ev = evaluate(design)
    stream = sys.stderr if to_stdout else sys.stdout
    # With --json - the JSON is standard output's only content; the summary goes to stderr.
    print(summary(ev), file=stream)
    result = evaluation_dict(ev, source, args.command_line)
    if design.drive.dynamic_spline and args.spline == "circular":
        # A pancake drive: its dynamic spline too (`--spline dynamic` gives it alone, to every command).
        from strainwave.design.pancake import dynamic_spline_design
        dynamic = evaluate(dynamic_spline_design(design))
        print("\n" + summary(dynamic), file=stream)
        result["dynamic_spline"] = evaluation_dict(dynamic, source, args.command_line)
    if args.json is not None and write_json(result, args.json):
        print(f"\nwrote {args.json}")
    if args.out is not None:
        for path in write_profiles(ev, args.out, args.force):
            print(f"wrote {path}", file=sys.stderr if to_stdout else sys.stdout)
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="strainwave", description="Design and verify the tooth profiles of strain wave gears "
                                                   "(harmonic drives).\n'strainwave COMMAND --help' describes a command.",
                                     epilog=exit_codes_text(),
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"strainwave {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    p = sub.add_parser("design", help="compute rack, FS, CS and every check; print a summary")
    design_argument(p)
    p.add_argument("--json", type=Path, metavar="FILE",
                   help="write every figure and check as JSON (layout: strainwave/data/result.schema.json) "
                        "to FILE; '-' writes it to standard output and the summary to standard error")
    p.add_argument("--out", type=Path, metavar="FOLDER",
                   help="write the rack, FS and CS profiles as CSV (x_mm, y_mm, unit normal, segment) into "
                        "FOLDER (created if missing)")
    p.add_argument("--force", action="store_true", help="overwrite existing output files (default: refuse)")
    p.set_defaults(func=_cmd_design)
    for name in COMMAND_MODULES:
        importlib.import_module(f"strainwave.cli.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default: ``sys.argv[1:]``); return the exit code (EXIT_CODES)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    args.command_line = ["strainwave", *argv]
    from strainwave.memory import retain_freed_memory
    retain_freed_memory()       # an evaluation reuses the last one's freed temporaries (strainwave.memory)
    try:
        return args.func(args)
    except (DesignError, UsageError) as exc:
        print(f"strainwave: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except GeometryError as exc:
        print(f"strainwave: error: the geometry cannot be built: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:
        # A file or folder the user named cannot be read or written (permissions, a full disk...).
        print(f"strainwave: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("strainwave: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
