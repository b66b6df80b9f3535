"""``strainwave export``: DXF / SVG drawings and CMM point lists of the FS, CS, rack, hob and cutter.

``--out`` ending in ``.dxf`` / ``.svg`` / ``.csv`` is one file (with ``--part all`` only a DXF can hold
every part: a layer and a block each, laid out side by side); otherwise it is a folder that gets one
``<part>.<format>`` per part. Frames, tolerances and normals: :mod:`strainwave.outputs.exports`; the
writing, which the Python API shares: :mod:`strainwave.outputs.export_parts`, under the option rules
of :mod:`strainwave.outputs.export_rules`.
"""

from __future__ import annotations

from pathlib import Path

from strainwave.cli.common import UsageError, check_writable, design_argument, load_from_args
from strainwave.outputs.export_parts import part_outlines, write_outlines
from strainwave.outputs.export_rules import (DEFAULT_LEAD_ANGLE_DEG, DEFAULT_SPACING, FORMATS, MAX_COARSE_MODULES,
                                             MAX_LEAD_ANGLE_DEG, MAX_PITCHES, MIN_CHORD_TOLERANCE, MIN_SPACING,
                                             RACK_PARTS, TEETH, check_export_options, check_splines, check_suffix,
                                             require_rack)
from strainwave.outputs.spline_names import DYNAMIC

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


def _one_file(out: Path) -> bool:
    """Whether ``--out`` names one file (by its suffix), not a folder for one file per part."""
    return out.suffix.lower() in {f".{f}" for f in FORMATS}


def _targets(args, parts, spline: str = "CS") -> list[tuple[Path, tuple]]:
    """(path, parts in it) for every file to write."""
    if _one_file(args.out):
        check_suffix("out", args.out, args.format)
        if len(parts) > 1 and args.format != "dxf":
            raise UsageError(f"--part all needs a folder for --format {args.format} (one file per part)")
        return [(args.out, parts)]
    return [(args.out / f"{file_stem(part, spline)}.{args.format}", (part,)) for part in parts]


def file_stem(part: str, spline: str) -> str:
    """The file name (without suffix) of ``part`` in an export folder, ``spline`` the design's mating
    spline (Drive.mating_spline): a pancake's DS and its cutter (``--spline dynamic``) are ``ds`` and
    ``ds-cutter``, so that they sit beside the CS's files instead of taking their names."""
    if spline == DYNAMIC.abbreviation and part in ("cs", "cutter"):
        return "ds" if part == "cs" else "ds-cutter"
    return part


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
    # An --out folder is made as design's and analyse's are; a file's folder must exist, as for every
    # other file a command writes.
    for path, _ in targets:
        check_writable(path, args.force, create_folder=not _one_file(args.out))
    ev = evaluate(design, sensitivity=False)
    outlines = part_outlines(ev, parts, args.pitches, args.lead_angle_deg, args.cutter_teeth)
    for path, names in targets:
        path.parent.mkdir(parents=True, exist_ok=True)
        detail = write_outlines(path, args.format, outlines, names, ev, args.chord_tolerance, args.pitches,
                                args.spacing, args.teeth, args.splines)
        print(f"wrote {path} ({path.stat().st_size / 1024:.0f} KiB): {detail}")
    return 0
