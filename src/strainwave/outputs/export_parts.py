"""One export of an evaluation: the outlines of the parts asked for, written as a DXF or SVG drawing or
a CMM point list (``strainwave export`` and :meth:`strainwave.Result.export`, through :func:`write_part`).

The options are checked by :mod:`strainwave.outputs.export_rules`; the geometry is
:mod:`strainwave.outputs.exports`' (imported where used, so that ``strainwave export --help`` stays
without NumPy). No equations here.
"""

from __future__ import annotations

import math
from pathlib import Path

from strainwave.outputs.export_rules import export_options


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
                   f"wall with the root zone (at R {trip.wall_radius_at:.4f}); + where the regenerated {spline} "
                   "has less material, - more")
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
