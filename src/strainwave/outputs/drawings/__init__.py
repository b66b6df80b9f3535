"""Drawings and point lists of the FS, CS, rack, hob and shaper cutter (DXF, SVG, CMM CSV)."""
