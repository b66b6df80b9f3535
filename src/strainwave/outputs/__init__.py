"""Outputs: figures, the animation, the HTML report, CAD drawings (DXF, SVG), CMM point lists and the
shaper cutter."""
