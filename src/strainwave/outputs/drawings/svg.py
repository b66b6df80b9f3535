"""SVG drawings: one ``<path>`` per part in model coordinates (mm) under a ``scale(1,-1)`` group."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from strainwave.outputs.drawings.chords import Contour, circle_of_span

def svg_path_data(c: Contour, digits: int = 6) -> str:
    """SVG path data of a contour in model coordinates (mm): M, L, A (exact arcs; ellipses when
    stretched) and Z for a closed contour."""
    f = f"{{:.{digits}f}}"
    v0 = c.vertices[0]
    parts = [f"M{f.format(v0[0])},{f.format(v0[1])}"]
    for p0, p1, bulge in c.spans():
        end = f"{f.format(p1[0])},{f.format(p1[1])}"
        if bulge == 0.0:
            parts.append(f"L{end}")
            continue
        _, radius, _, _ = circle_of_span(p0, p1, bulge, c.stretch)
        large = int(abs(bulge) > 1.0)         # |sweep| > 180 deg
        sweep = int(bulge > 0)                # counter-clockwise in model coordinates (y up)
        parts.append(f"A{f.format(radius * c.stretch)},{f.format(radius)} 0 {large},{sweep} {end}")
    if c.closed:
        parts.append("Z")
    return " ".join(parts)


def write_svg(path: Path, contours: list[Contour]) -> None:
    """An SVG sized in mm, one ``<path>`` per part (id = part) in a ``scale(1,-1)`` group so that the
    path data are model coordinates; the line width is a thousandth of the drawing's extent."""
    pts = np.concatenate([c.vertices for c in contours])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    margin = 0.02 * float(np.max(hi - lo))
    lo, hi = lo - margin, hi + margin
    width, height = hi - lo
    ET.register_namespace("", "http://www.w3.org/2000/svg")
    svg = ET.Element("{http://www.w3.org/2000/svg}svg", {
        "version": "1.1", "width": f"{width:.6f}mm", "height": f"{height:.6f}mm",
        "viewBox": f"{lo[0]:.6f} {-hi[1]:.6f} {width:.6f} {height:.6f}"})
    ET.SubElement(svg, "{http://www.w3.org/2000/svg}title").text = "; ".join(c.title for c in contours)
    group = ET.SubElement(svg, "{http://www.w3.org/2000/svg}g", {"transform": "scale(1,-1)"})
    colours = {"fs": "#1f4e9c", "cs": "#b22222", "rack": "#2e7d32", "hob-axial": "#8e24aa", "cutter": "#00838f"}
    stroke = f"{max(width, height) / 1000:.6g}"
    for c in contours:
        ET.SubElement(group, "{http://www.w3.org/2000/svg}path", {
            "id": c.part, "d": svg_path_data(c), "fill": "none", "stroke": colours.get(c.part, "black"),
            "stroke-width": stroke, "stroke-linejoin": "round"})
    ET.ElementTree(svg).write(path, encoding="utf-8", xml_declaration=True)
