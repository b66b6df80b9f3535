"""``strainwave export``: DXF / SVG drawings and CMM point lists of the FS, CS, rack, hob and cutter.

``--out`` ending in ``.dxf`` / ``.svg`` / ``.csv`` is one file (with ``--part all`` only a DXF can hold
every part: a layer and a block each, laid out side by side); otherwise it is a folder that gets one
``<part>.<format>`` per part. Frames, tolerances and normals: :mod:`strainwave.outputs.exports`.
"""

from __future__ import annotations

import math
from pathlib import Path

from strainwave.cli.common import UsageError, check_writable, design_argument, load_from_args
from strainwave.outputs.export_rules import (DEFAULT_LEAD_ANGLE_DEG, DEFAULT_SPACING, FORMATS, MAX_COARSE_MODULES,
                                             MAX_LEAD_ANGLE_DEG, MAX_PITCHES, MIN_CHORD_TOLERANCE, MIN_SPACING,
                                             RACK_PARTS, TEETH, check_export_options, check_splines, check_suffix,
                                             export_options, require_rack)

def register(subparsers) -> None:
    """Add ``export`` to the ``strainwave`` parser."""
    from strainwave.outputs.drawings.options import PARTS, CutterOptions, DrawingOptions
    p = subparsers.add_parser("export", help="write DXF / SVG drawings or CMM point lists (CSV)")
    design_argument(p)
    p.add_argument("--format", choices=FORMATS, default="dxf",
                   help="dxf: CAD drawing of exact lines and arcs or chords, a layer per part; svg: the same "
                        "as a vector image; csv: CMM points with unit normals out of the material "
                        "(default dxf)")
    p.add_argument("--part", choices=PARTS + ("all",), default="all",
                   help="fs: flexspline, cs: circular spline (on --spline dynamic the pancake's dynamic spline, "
                        "written as ds.*), rack: the basic rack, hob-axial: the hob's axial section, cutter: the "
                        "CS (DS) shaper cutter, all: every part (default all)")
    p.add_argument("--out", type=Path, required=True, metavar="PATH",
                   help="output file (ending in .dxf, .svg or .csv), or folder for one file per part")
    p.add_argument("--chord-tolerance", type=float, default=DrawingOptions.chord_tolerance, metavar="MM",
                   help="largest distance (mm) of the computed profile from the drawn chords, "
                        f"{MIN_CHORD_TOLERANCE:g} mm to {MAX_COARSE_MODULES:g} m_n (default "
                        f"{DrawingOptions.chord_tolerance:g} mm)")
    p.add_argument("--spacing", type=float, default=DEFAULT_SPACING, metavar="MM",
                   help=f"largest step (mm) between CMM points along the profile, {MIN_SPACING:g} mm to "
                        f"{MAX_COARSE_MODULES:g} m_n (default {DEFAULT_SPACING:g} mm)")
    p.add_argument("--cutter-teeth", type=int, default=CutterOptions.teeth, metavar="N",
                   help=f"teeth of the CS shaper cutter, 3 to Z_G - 1 (default {CutterOptions.teeth})")
    p.add_argument("--lead-angle-deg", type=float, default=DEFAULT_LEAD_ANGLE_DEG, metavar="DEG",
                   help=f"hob lead angle (deg) of the axial section, 0 to {MAX_LEAD_ANGLE_DEG:g} "
                        f"(default {DEFAULT_LEAD_ANGLE_DEG:g} deg)")
    p.add_argument("--teeth", choices=TEETH, default="one",
                   help="one: CMM points of tooth (space) 0 only; all: of every tooth (default one)")
    p.add_argument("--pitches", type=int, default=DrawingOptions.rack_pitches, metavar="N",
                   help=f"rack and hob teeth drawn, 1 to {MAX_PITCHES} (default {DrawingOptions.rack_pitches})")
    p.add_argument("--splines", action="store_true",
                   help="DXF: draw the FS, CS and cutter as cubic SPLINE entities within the chord tolerance "
                        "(default: LWPOLYLINE chords)")
    p.add_argument("--force", action="store_true", help="overwrite existing output files (default: refuse)")
    p.set_defaults(func=_cmd_export)


def _targets(args, parts, spline: str = "CS") -> list[tuple[Path, tuple]]:
    """(path, parts in it) for every file to write."""
    if args.out.suffix.lower() in {f".{f}" for f in FORMATS}:
        check_suffix("out", args.out, args.format)
        if len(parts) > 1 and args.format != "dxf":
            raise UsageError(f"--part all needs a folder for --format {args.format} (one file per part)")
        return [(args.out, parts)]
    return [(args.out / f"{file_stem(part, spline)}.{args.format}", (part,)) for part in parts]


def file_stem(part: str, spline: str) -> str:
    """The file name (without suffix) of ``part`` in an export folder, ``spline`` the design's mating
    spline (Drive.mating_spline): a pancake's DS and its cutter (``--spline dynamic``) are ``ds`` and
    ``ds-cutter``, so that they sit beside the CS's files instead of taking their names."""
    if spline == "DS" and part in ("cs", "cutter"):
        return "ds" if part == "cs" else "ds-cutter"
    return part


def part_outlines(ev, parts, pitches: int, lead_angle_deg: float, cutter_teeth: int,
                  report=print) -> dict:
    """The outline of every part in ``parts``; ``report`` receives the cutter's data lines."""
    from strainwave.outputs import exports as X
    d = ev.design.drive
    spline = d.mating_spline
    outlines = {}
    for part in parts:
        if part == "fs":
            outlines[part] = X.fs_outline(ev.fs, d.flexspline_teeth)
        elif part == "cs":
            outlines[part] = X.cs_outline(ev)
        elif part == "rack":
            outlines[part] = X.rack_outline(ev.rack, pitches)
        elif part == "hob-axial":
            outlines[part] = X.hob_axial_outline(ev.rack, math.radians(lead_angle_deg), pitches)
        else:
            options = X.CutterOptions(teeth=cutter_teeth)
            cutter = X.shaper_cutter(ev.wall, ev.cs_tip_theta, d.circular_spline_teeth, d.module, options, spline)
            trip = X.regenerate(cutter, ev.wall, ev.cs_tip_theta, options)
            outlines[part] = X.cutter_outline(cutter)
            report(f"{spline} cutter: {cutter.teeth} teeth, pitch radius {cutter.pitch_radius:.4f} mm, tip radius "
                   f"{cutter.tip_radius:.4f} mm, root radius {cutter.root_radius:.4f} mm, centre distance "
                   f"{cutter.center_distance:.4f} mm"
                   + (f"; steps of up to {cutter.largest_step * 1e3:.4f} um in its outline (where one envelope ends "
                      "and the next takes over) bridged by straight spans" if cutter.largest_step else ""))
            report(f"{spline} cutter round trip: {spline} regenerated from the cutter deviates by {trip.deviation * 1e3:+.4f} um "
                   f"at most on the working flank (R {trip.flank_range[0]:.4f}-{trip.flank_range[1]:.4f} mm, "
                   f"largest at R {trip.radius_at:.4f}); {trip.wall_deviation * 1e3:+.4f} um over the whole "
                   f"wall with the root zone (at R {trip.wall_radius_at:.4f})")
    return outlines


def write_outlines(path: Path, format: str, outlines: dict, names, ev, chord_tolerance: float, pitches: int,
                   spacing: float, teeth: str, splines: bool = False) -> str:
    """Write the parts ``names`` of ``outlines`` to ``path`` in ``format`` (``splines``: the FS, CS and
    cutter of a DXF as SPLINE entities); return what was written."""
    import datetime
    from strainwave import __version__
    from strainwave.outputs import exports as X
    from strainwave.outputs.drawings.dxf import TitleInfo
    from strainwave.outputs.drawings.splines import spline_contour
    today = datetime.datetime.now(datetime.timezone.utc).date().isoformat()
    if format == "csv":
        outline = outlines[names[0]]
        pts = X.cmm_points(outline, spacing, teeth)
        header = {"design": ev.design.name, "part": f"{outline.part} ({outline.title})", "frame": outline.frame,
                  "units": "mm; normals are unit vectors out of the material; z = 0 is the measuring plane",
                  "spacing": f"<= {spacing:g} mm along the profile, equal steps per segment",
                  "teeth": "tooth 0" if teeth == "one" else "all", "points": len(pts.points),
                  "written by": f"strainwave {__version__}, {today}"}
        X.write_cmm_csv(path, pts, header)
        return f"{len(pts.points)} points at <= {spacing} mm, {outline.frame}; normals out of the material"
    drawing = X.DrawingOptions(chord_tolerance=chord_tolerance, rack_pitches=pitches)
    contours = [spline_contour(outlines[n], drawing) if splines and outlines[n].closed
                else X.trace(outlines[n], drawing) for n in names]
    if format == "dxf":
        X.write_dxf(path, contours, ev.rack, drawing, TitleInfo(ev.design.name, __version__, today))
    else:
        X.write_svg(path, contours)
    return "; ".join(_describe(c) for c in contours)


def _describe(contour) -> str:
    """What was drawn of one part: entities, the largest deviation and the shortest span."""
    import numpy as np
    if not hasattr(contour, "vertices"):
        count = sum(len(p) for p in contour.periods)
        return f"{contour.part}: {count} SPLINE / LINE / ARC entities, largest deviation {contour.deviation * 1e3:.4f} um"
    shortest = min(float(np.linalg.norm(b - a)) for a, b, _ in contour.spans())
    return (f"{contour.part}: {len(contour.vertices)} vertices, largest chord deviation {contour.deviation * 1e3:.4f} um"
            + ("" if contour.chords else " (lines and elliptic arcs: the normal section's arcs stretched)"
               if contour.stretch != 1.0 else " (lines and arcs)") + f", shortest span {shortest * 1e3:.2f} um")


def write_part(ev, path: Path, part: str, format: str, **options) -> str:
    """Export one part of an evaluation to ``path`` (the Python API's route): ``options`` by their
    Python names, checked and defaulted as the command's (:func:`strainwave.outputs.export_rules.export_options`)."""
    values = export_options(ev.design, part, format, options)
    outlines = part_outlines(ev, (part,), values["pitches"], values["lead_angle_deg"], values["cutter_teeth"],
                             report=lambda line: None)
    return write_outlines(path, format, outlines, (part,), ev, values["chord_tolerance"], values["pitches"],
                          values["spacing"], values["teeth"], values["splines"])


def parts_of(design, part: str) -> tuple:
    """The parts ``--part`` names for ``design``: "all" leaves out the rack and hob of a tooth given
    directly, naming one of them then is a usage error."""
    from strainwave.outputs.exports import PARTS
    if part in RACK_PARTS:
        require_rack(design, "part", part)
    if part != "all":
        return (part,)
    return tuple(p for p in PARTS if design.rack is not None or p not in RACK_PARTS)


def _cmd_export(args) -> int:
    from strainwave.design.pipeline import evaluate
    check_splines(args.splines, args.format)
    design = load_from_args(args)
    parts = parts_of(design, args.part)
    check_export_options(design, parts, args.format, args.chord_tolerance, args.spacing, args.teeth, args.pitches,
                         args.lead_angle_deg, args.cutter_teeth)
    targets = _targets(args, parts, design.drive.mating_spline)
    for path, _ in targets:
        check_writable(path, args.force, create_folder=True)
    ev = evaluate(design, sensitivity=False)
    outlines = part_outlines(ev, parts, args.pitches, args.lead_angle_deg, args.cutter_teeth)
    for path, names in targets:
        path.parent.mkdir(parents=True, exist_ok=True)
        detail = write_outlines(path, args.format, outlines, names, ev, args.chord_tolerance, args.pitches,
                                args.spacing, args.teeth, args.splines)
        print(f"wrote {path} ({path.stat().st_size / 1024:.0f} KiB): {detail}")
    return 0
