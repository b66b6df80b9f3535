"""The FS, CS and cutter outlines as cubic B-splines within the chord tolerance (DXF SPLINE entities).

Each generated piece of an outline period is interpolated by a cubic B-spline through points of the
computed profile at equal arc-length steps (chord-length parameters, not-a-knot ends); the number of
points doubles until the spline lies within the tolerance of the computed profile, measured both ways
on dense samples. Exact lines and arcs stay lines and arcs. B-splines are affine invariant, so period
k is period 0's control points turned (or moved) like the profile.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.errors import GeometryError
from strainwave.geometry.curves import Arc, Line
from strainwave.outputs.drawings.options import DrawingOptions
from strainwave.outputs.drawings.outlines import PartOutline


@dataclass(frozen=True)
class SplineItem:
    """One drawn piece: ``kind`` "spline" (``control`` (n, 2), ``knots``, degree 3), "line" or "arc"
    (``control`` = its two end points; ``bulge`` the arc's), in the part frame, period 0."""

    kind: str
    control: np.ndarray
    knots: np.ndarray | None = None
    bulge: float = 0.0


@dataclass(frozen=True)
class SplineContour:
    """Every period of an outline as :class:`SplineItem` lists; ``deviation`` (mm) as measured."""

    part: str
    title: str
    periods: tuple
    deviation: float
    pitch_radius: float | None
    closed: bool = True
    stretch: float = 1.0
    frame: str = ""


def _piece_points(piece, u):
    p = piece.segment.point(u)
    return p * [-1.0, 1.0] if piece.mirror else p


def _fit(piece, tolerance: float):
    """(control points, knots, deviation) of a cubic B-spline along the piece within ``tolerance``."""
    from scipy.interpolate import make_interp_spline
    from scipy.spatial import cKDTree
    seg = piece.segment
    dense_u = np.linspace(seg.u_start, seg.u_end, 4001)
    dense = _piece_points(piece, dense_u)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    exact_tree = cKDTree(dense)
    step = s[-1] / 4000
    for n in (8, 16, 32, 64, 128, 256, 512):
        u = np.interp(np.linspace(0.0, s[-1], n), s, dense_u)
        pts = _piece_points(piece, u)
        t = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        spline = make_interp_spline(t, pts, k=3)
        drawn = spline(np.linspace(0.0, t[-1], 8001))
        # Point-cloud distances both ways, less the half-step a dense cloud can add.
        there = exact_tree.query(drawn)[0].max()
        back = cKDTree(drawn).query(dense)[0].max()
        dev = max(there, back)
        if dev + step <= tolerance:
            control, knots = spline.c, spline.t
            if piece.reverse:
                control, knots = control[::-1], (knots[-1] - knots[::-1])
            return control, knots, dev + step
    raise GeometryError(f"{seg.name}: no cubic spline within {tolerance} mm")


def spline_contour(outline: PartOutline, options: DrawingOptions = DrawingOptions()) -> SplineContour:
    """The outline's periods as splines (generated pieces), lines and arcs (exact pieces)."""
    items, deviation = [], 0.0
    for piece in outline.pieces:
        seg = piece.segment
        if isinstance(seg, (Arc, Line)):
            ends = _piece_points(piece, np.array([seg.u_start, seg.u_end]))
            bulge = math.tan((seg.u_end - seg.u_start) / 4.0) if isinstance(seg, Arc) else 0.0
            bulge = -bulge if piece.mirror else bulge
            if piece.reverse:
                ends, bulge = ends[::-1], -bulge
            items.append(SplineItem("arc" if bulge else "line", ends, bulge=bulge))
            continue
        control, knots, dev = _fit(piece, options.chord_tolerance)
        items.append(SplineItem("spline", control, knots))
        deviation = max(deviation, dev)
    periods = []
    for k in range(outline.first, outline.first + outline.count):
        periods.append(tuple(SplineItem(i.kind, outline.place(i.control, None, k)[0], i.knots, i.bulge)
                             for i in items))
    return SplineContour(outline.part, outline.title, tuple(periods), deviation, outline.pitch_radius,
                         outline.closed, outline.stretch, outline.frame)
