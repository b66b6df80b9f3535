"""DXF drawings (ezdxf, R2010, $INSUNITS = mm, model space 1:1).

A layer per part (``FS``, ``CS``, ``RACK``, ``HOB_AXIAL``, ``CUTTER``), ``<PART>_PITCH`` for its
reference circle or line (CENTER linetype, scaled to the drawing), ``<PART>_DIMENSIONS`` for the rack
and hob dimensions and ``TITLE`` for the title block. One part stays in its own frame in model space;
several parts in one file are BLOCKs (each in its own frame) inserted side by side, apart, so that
nothing overlaps. Every drawing has a title block (design, part, frame, scale, units, chord tolerance
and the achieved deviation, strainwave version, date) and its extents ($EXTMIN / $EXTMAX) set.
Text, arrows and dash lengths are sized for a print on A4 at the scale the title block states.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from strainwave.geometry.curves import Arc
from strainwave.outputs.drawings.chords import Contour, circle_of_span
from strainwave.outputs.drawings.options import DrawingOptions

#: DXF layer colours (AutoCAD colour index) per part.
_COLOURS = {"fs": 5, "cs": 1, "rack": 3, "hob-axial": 6, "cutter": 4}

#: Print scales offered (drawing : part), largest first; the title block names the one that fits A4.
PRINT_SCALES = (100, 50, 20, 10, 5, 2, 1, 0.5, 0.2, 0.1)
_PAPER_WIDTH, _PAPER_HEIGHT = 250.0, 150.0      # mm of an A4 landscape sheet for the part itself
_TITLE_WIDTH = 200.0                            # mm on the print
_CENTER_PATTERN = 5.08                          # mm: the length of ezdxf's CENTER linetype pattern


@dataclass(frozen=True)
class TitleInfo:
    """What the title block says beside the part: the design's name, strainwave's version, the date."""

    design: str
    version: str
    date: str


def layer_name(part: str) -> str:
    return part.upper().replace("-", "_")


def print_scale(width: float, height: float) -> float:
    """The largest of :data:`PRINT_SCALES` at which a part of this size fits an A4 landscape sheet."""
    for s in PRINT_SCALES:
        if width * s <= _PAPER_WIDTH and height * s <= _PAPER_HEIGHT:
            return s
    return PRINT_SCALES[-1]


def scale_text(s: float) -> str:
    return f"{s:g}:1" if s >= 1 else f"1:{1 / s:g}"


def _rack_dimensions(layout, rack, stretch: float, layer: str, text: float) -> list:
    """Dimensions of the central rack tooth (normal section) or its axial section (``stretch`` > 1);
    returns the DIMENSION entities."""
    t, ha, hf = rack.pitch * stretch, rack.params.addendum, rack.params.dedendum
    s_half = rack.pitch / 4.0 * stretch
    style = {"dimlfac": 1.0, "dimzin": 8, "dimtxt": text, "dimasz": text * 0.7, "dimexo": text * 0.3,
             "dimexe": text * 0.5, "dimgap": text * 0.25, "dimdec": 4, "dimadec": 3, "dimtad": 1}
    attribs = {"layer": layer}
    dims = []
    top = ha + 8 * text               # above the tip round's radius label
    dims.append(layout.add_linear_dim(base=(0.0, top + 2.5 * text), p1=(s_half, 0.0), p2=(s_half + t, 0.0),
                          override=style, dxfattribs=attribs).render().dimension)
    dims.append(layout.add_linear_dim(base=(0.0, top), p1=(-s_half, 0.0), p2=(s_half, 0.0),
                          override=style, dxfattribs=attribs).render().dimension)
    x_tip = -t / 2.0
    dims.append(layout.add_linear_dim(base=(x_tip - 2 * text, 0.0), p1=(x_tip, 0.0), p2=(0.0, ha), angle=90,
                          override=style, dxfattribs=attribs).render().dimension)
    dims.append(layout.add_linear_dim(base=(x_tip - 2 * text, 0.0), p1=(x_tip, 0.0), p2=(t / 2.0, -hf), angle=90,
                          override=style, dxfattribs=attribs).render().dimension)
    flank = next((s for s in rack.segments if s.name == "flank line"), None)
    if flank is not None:
        # The pressure angle (stretched: the axial pressure angle) as an arc about the flank's lower
        # end from the vertical up to the flank: its definition is the angle itself, so a CAD tool
        # that regenerates the dimension reads the same value, not its supplement.
        a = np.array(flank.point(flank.u_start)) * [stretch, 1.0]
        b = np.array(flank.point(flank.u_end)) * [stretch, 1.0]
        low, high = (a, b) if a[1] < b[1] else (b, a)
        up = math.degrees(math.atan2(high[1] - low[1], high[0] - low[0]))
        start, end = (up, 90.0) if up < 90.0 else (90.0, up)
        dims.append(layout.add_angular_dim_cra(center=tuple(low), radius=0.75 * float(np.linalg.norm(high - low)),
                                   start_angle=start, end_angle=end, distance=0.0,
                                   override=style, dxfattribs=attribs).render().dimension)
    if stretch == 1.0:
        for seg in rack.segments:
            if isinstance(seg, Arc):
                mid = 0.5 * (seg.u_start + seg.u_end)
                dims.append(layout.add_radius_dim(center=seg.center, radius=seg.radius, angle=math.degrees(mid),
                                      override=style, dxfattribs=attribs).render().dimension)
    return dims


def _draw_contour(layout, c: Contour, attribs: dict) -> None:
    """A closed unstretched contour as one LWPOLYLINE (arcs as bulges); otherwise LINE / ARC / ELLIPSE."""
    if c.closed and c.stretch == 1.0:
        layout.add_lwpolyline(np.column_stack([c.vertices, c.bulges]).tolist(), format="xyb", close=True,
                              dxfattribs=attribs)
        return
    for p0, p1, bulge in c.spans():
        if bulge == 0.0:
            layout.add_line(tuple(p0), tuple(p1), dxfattribs=attribs)
            continue
        centre, radius, start, end = circle_of_span(p0, p1, bulge, c.stretch)
        if c.stretch == 1.0:
            layout.add_arc(tuple(centre), radius, math.degrees(start), math.degrees(end), dxfattribs=attribs)
        else:
            layout.add_ellipse((centre[0] * c.stretch, centre[1]), major_axis=(radius * c.stretch, 0.0),
                               ratio=1.0 / c.stretch, start_param=start, end_param=end, dxfattribs=attribs)


def _draw_splines(layout, c, attribs: dict) -> None:
    """A :class:`~strainwave.outputs.drawings.splines.SplineContour`: SPLINE, LINE and ARC entities."""
    for period in c.periods:
        for item in period:
            if item.kind == "spline":
                layout.add_open_spline([(float(x), float(y)) for x, y in item.control], degree=3,
                                       knots=[float(k) for k in item.knots], dxfattribs=attribs)
            elif item.kind == "line":
                layout.add_line(tuple(item.control[0]), tuple(item.control[1]), dxfattribs=attribs)
            else:
                centre, radius, start, end = circle_of_span(item.control[0], item.control[1], item.bulge, 1.0)
                layout.add_arc(tuple(centre), radius, math.degrees(start), math.degrees(end), dxfattribs=attribs)


def _outline_points(c) -> np.ndarray:
    if isinstance(c, Contour):
        return c.vertices
    return np.concatenate([item.control for period in c.periods for item in period])


def _title_block(msp, left: float, top: float, scale: float, rows: list[str]) -> tuple:
    """A framed block of text rows, its top left corner at (left, top), sized for a print at ``scale``;
    returns its lower left and upper right corners."""
    unit = 1.0 / scale
    height, width = 6.0 * unit, _TITLE_WIDTH * unit
    attribs = {"layer": "TITLE"}
    bottom = top - height * len(rows)
    msp.add_lwpolyline([(left, top), (left + width, top), (left + width, bottom), (left, bottom)], close=True,
                       dxfattribs=attribs)
    for i, text in enumerate(rows):
        y = top - height * (i + 1)
        if i:
            msp.add_line((left, y + height), (left + width, y + height), dxfattribs=attribs)
        size = (3.5 if i == 0 else 2.5) * unit
        msp.add_text(text, height=size, dxfattribs=attribs).set_placement((left + 2.0 * unit, y + 0.3 * height))
    return np.array([left, bottom]), np.array([left + width, top])


def write_dxf(path: Path, contours: list, rack=None, options: DrawingOptions = DrawingOptions(),
              title: TitleInfo | None = None) -> None:
    """One DXF of ``contours`` (:class:`Contour` or spline contours), laid out as the module says;
    ``rack`` adds the rack / hob dimensions, ``title`` the design's name, version and date."""
    import ezdxf
    from ezdxf import bbox, units, zoom
    doc = ezdxf.new("R2010", setup=True)
    doc.units = units.MM
    doc.header["$MEASUREMENT"] = 1
    doc.header["$LUNITS"] = 2
    doc.header["$LUPREC"] = 6
    doc.header["$LTSCALE"] = 1.0
    doc.layers.add("TITLE", color=7)
    msp = doc.modelspace()
    cursor, previous = 0.0, 0.0
    extents = []
    for c in contours:
        layer = layer_name(c.part)
        doc.layers.add(layer, color=_COLOURS.get(c.part, 7))
        doc.layers.add(layer + "_PITCH", color=8, linetype="CENTER")
        pts = _outline_points(c)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        scale = print_scale(*(hi - lo))
        layout = msp if len(contours) == 1 else doc.blocks.new(name=layer)
        (_draw_contour if isinstance(c, Contour) else _draw_splines)(layout, c, {"layer": layer})
        # About 12 mm of dash and gap on the print.
        pitch = {"layer": layer + "_PITCH", "ltscale": 12.0 / scale / _CENTER_PATTERN}
        if c.pitch_radius is not None:
            layout.add_circle((0.0, 0.0), c.pitch_radius, dxfattribs=pitch)
            lo, hi = np.minimum(lo, -c.pitch_radius), np.maximum(hi, c.pitch_radius)
        else:
            layout.add_line((float(lo[0]), 0.0), (float(hi[0]), 0.0), dxfattribs=pitch)
        if rack is not None and c.part in ("rack", "hob-axial") and options.dimensions:
            doc.layers.add(layer + "_DIMENSIONS", color=7)
            dims = _rack_dimensions(layout, rack, c.stretch, layer + "_DIMENSIONS", 2.5 / scale)
            box = bbox.extents(dims)
            lo, hi = np.minimum(lo, np.array(box.extmin)[:2]), np.maximum(hi, np.array(box.extmax)[:2])
        width = max(float(hi[0] - lo[0]), _TITLE_WIDTH / scale)
        if layout is not msp:
            # Apart from the part before by a sixth of the wider of the two.
            cursor += max(width, previous) / 6.0 if previous else 0.0
            shift = np.array([cursor - lo[0], 0.0])
            msp.add_blockref(layer, tuple(shift), dxfattribs={"layer": layer})
            cursor, previous = cursor + width, width
        else:
            shift = np.zeros(2)
        rows = [f"{title.design if title else ''} - {c.title}".strip(" -"),
                f"part {c.part}, layer {layer}; units mm; model space 1:1, print at {scale_text(scale)} on A4",
                f"frame: {c.frame}",
                f"chord tolerance {options.chord_tolerance:g} mm, largest deviation {c.deviation * 1e3:.3f} um",
                f"strainwave {title.version}, {title.date}" if title else "strainwave"]
        extents += [lo + shift, hi + shift]
        extents += _title_block(msp, float(lo[0] + shift[0]), float(lo[1] - 8.0 / scale), scale, rows)
    # The extents as drawn (the arcs' bulges stay inside the bounding box of the pitch circle or of the
    # vertices plus the dimension margin, which both contain them here).
    ext_lo, ext_hi = np.min(extents, axis=0), np.max(extents, axis=0)
    zoom.window(msp, tuple(ext_lo), tuple(ext_hi))
    # ezdxf writes the header's extents from the model space layout's on saving.
    msp.dxf.extmin = (float(ext_lo[0]), float(ext_lo[1]), 0.0)
    msp.dxf.extmax = (float(ext_hi[0]), float(ext_hi[1]), 0.0)
    doc.saveas(path)
