"""``strainwave export``: DXF / SVG drawings and CMM point lists of the FS, CS, rack, hob and cutter.

``--out`` ending in ``.dxf`` / ``.svg`` / ``.csv`` is one file (with ``--part all`` only a DXF can hold
every part: a layer and a block each, laid out side by side); otherwise it is a folder that gets one
``<part>.<format>`` per part. Frames, tolerances and normals: :mod:`strainwave.outputs.exports`.
"""

from __future__ import annotations

import math
from pathlib import Path

from strainwave.cli.common import UsageError, check_writable, design_argument, load_from_args

FORMATS = ("dxf", "svg", "csv")


def register(subparsers) -> None:
    """Add ``export`` to the ``strainwave`` parser."""
    from strainwave.outputs.exports import PARTS, CutterOptions, DrawingOptions
    p = subparsers.add_parser("export", help="write DXF / SVG drawings or CMM point lists (CSV)")
    design_argument(p)
    p.add_argument("--format", choices=FORMATS, default="dxf")
    p.add_argument("--part", choices=PARTS + ("all",), default="all")
    p.add_argument("--out", type=Path, required=True, help="output file, or folder for one file per part")
    p.add_argument("--chord-tolerance", type=float, default=DrawingOptions.chord_tolerance, metavar="MM",
                   help="largest distance of the computed profile from the drawn chords (default 0.0005 mm)")
    p.add_argument("--spacing", type=float, default=0.01, metavar="MM",
                   help="largest step between CMM points along the profile (default 0.01 mm)")
    p.add_argument("--cutter-teeth", type=int, default=CutterOptions.teeth, metavar="N",
                   help=f"teeth of the CS shaper cutter (default {CutterOptions.teeth})")
    p.add_argument("--lead-angle-deg", type=float, default=3.0, metavar="X",
                   help="hob lead angle for the axial section (default 3 deg)")
    p.add_argument("--teeth", choices=("one", "all"), default="one", help="CMM points of tooth 0 or of all teeth")
    p.add_argument("--pitches", type=int, default=DrawingOptions.rack_pitches, metavar="N",
                   help="rack / hob teeth drawn")
    p.add_argument("--splines", action="store_true",
                   help="DXF: draw the FS, CS and cutter as cubic SPLINE entities within the chord tolerance "
                        "(default: LWPOLYLINE chords)")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(func=_cmd_export)


def _targets(args, parts) -> list[tuple[Path, tuple]]:
    """(path, parts in it) for every file to write."""
    if args.out.suffix.lower() in {f".{f}" for f in FORMATS}:
        if args.out.suffix.lower() != f".{args.format}":
            raise UsageError(f"--out {args.out} does not end in .{args.format}")
        if len(parts) > 1 and args.format != "dxf":
            raise UsageError(f"--part all needs a folder for --format {args.format} (one file per part)")
        return [(args.out, parts)]
    return [(args.out / f"{part}.{args.format}", (part,)) for part in parts]


def _cmd_export(args) -> int:
    import datetime
    from strainwave import __version__
    from strainwave.outputs import exports as X
    from strainwave.outputs.drawings.dxf import TitleInfo
    from strainwave.outputs.drawings.splines import spline_contour
    from strainwave.design.pipeline import evaluate
    if not args.chord_tolerance > 0:
        raise UsageError("--chord-tolerance must be a positive length in mm")
    if args.pitches < 1:
        raise UsageError("--pitches must be at least 1")
    if args.splines and args.format != "dxf":
        raise UsageError("--splines applies to --format dxf only")
    parts = X.PARTS if args.part == "all" else (args.part,)
    targets = _targets(args, parts)
    for path, _ in targets:
        check_writable(path, args.force)
    design = load_from_args(args)
    ev = evaluate(design, sensitivity=False)
    d = design.drive
    drawing = X.DrawingOptions(chord_tolerance=args.chord_tolerance, rack_pitches=args.pitches)
    outlines = {}
    for part in parts:
        if part == "fs":
            outlines[part] = X.fs_outline(ev.fs, d.flexspline_teeth)
        elif part == "cs":
            outlines[part] = X.cs_outline(ev)
        elif part == "rack":
            outlines[part] = X.rack_outline(ev.rack, args.pitches)
        elif part == "hob-axial":
            outlines[part] = X.hob_axial_outline(ev.rack, math.radians(args.lead_angle_deg), args.pitches)
        else:
            options = X.CutterOptions(teeth=args.cutter_teeth)
            cutter = X.shaper_cutter(ev.wall, ev.cs_tip_theta, d.circular_spline_teeth, d.module, options)
            trip = X.regenerate(cutter, ev.wall, ev.cs_tip_theta, options)
            outlines[part] = X.cutter_outline(cutter)
            print(f"cutter: {cutter.teeth} teeth, pitch radius {cutter.pitch_radius:.4f} mm, tip radius "
                  f"{cutter.tip_radius:.4f} mm, root radius {cutter.root_radius:.4f} mm, centre distance "
                  f"{cutter.center_distance:.4f} mm")
            print(f"cutter round trip: CS regenerated from the cutter deviates by {trip.deviation * 1e3:+.4f} um "
                  f"at most on the working flank (R {trip.flank_range[0]:.4f}-{trip.flank_range[1]:.4f} mm, "
                  f"largest at R {trip.radius_at:.4f}); {trip.wall_deviation * 1e3:+.4f} um over the whole "
                  f"wall with the root zone (at R {trip.wall_radius_at:.4f})")
    today = datetime.datetime.now(datetime.timezone.utc).date().isoformat()
    title = TitleInfo(design.name, __version__, today)
    for path, names in targets:
        path.parent.mkdir(parents=True, exist_ok=True)
        if args.format == "csv":
            outline = outlines[names[0]]
            pts = X.cmm_points(outline, args.spacing, args.teeth)
            header = {"design": design.name, "part": f"{outline.part} ({outline.title})", "frame": outline.frame,
                      "units": "mm; normals are unit vectors out of the material; z = 0 is the measuring plane",
                      "spacing": f"<= {args.spacing:g} mm along the profile, equal steps per segment",
                      "teeth": "tooth 0" if args.teeth == "one" else "all", "points": len(pts.points),
                      "written by": f"strainwave {__version__}, {today}"}
            X.write_cmm_csv(path, pts, header)
            detail = f"{len(pts.points)} points at <= {args.spacing} mm, {outline.frame}; normals out of the material"
        else:
            contours = [spline_contour(outlines[n], drawing) if args.splines and outlines[n].closed
                        else X.trace(outlines[n], drawing) for n in names]
            if args.format == "dxf":
                X.write_dxf(path, contours, ev.rack, drawing, title)
            else:
                X.write_svg(path, contours)
            detail = "; ".join(_describe(c) for c in contours)
        print(f"wrote {path} ({path.stat().st_size / 1024:.0f} KiB): {detail}")
    return 0


def _describe(contour) -> str:
    """One line per drawn part: entities, the largest deviation and the shortest span."""
    import numpy as np
    if not hasattr(contour, "vertices"):
        count = sum(len(p) for p in contour.periods)
        return f"{contour.part}: {count} SPLINE / LINE / ARC entities, largest deviation {contour.deviation * 1e3:.4f} um"
    shortest = min(float(np.linalg.norm(b - a)) for a, b, _ in contour.spans())
    return (f"{contour.part}: {len(contour.vertices)} vertices, largest chord deviation {contour.deviation * 1e3:.4f} um"
            + ("" if contour.chords else " (lines and arcs)") + f", shortest span {shortest * 1e3:.2f} um")
