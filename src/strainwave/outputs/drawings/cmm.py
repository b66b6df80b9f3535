"""CMM point lists: the exact segments sampled at equal arc-length steps, with unit normals out of the
part's material (out of the FS tooth, out of the CS into its spaces, out of the rack and cutter teeth),
in the plane z = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from strainwave.errors import DesignError
from strainwave.outputs.drawings.outlines import PartOutline

def _arc_length_parameters(segment, spacing: float, stretch: float = 1.0) -> np.ndarray:
    """Parameters of points at equal arc-length steps no longer than ``spacing``, ends included, the
    length measured where the points are written: with x stretched by ``stretch`` (the hob's axial
    section)."""
    u = np.linspace(segment.u_start, segment.u_end, 2001)
    p = segment.point(u) * [stretch, 1.0]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=-1))])
    n = max(1, int(math.ceil(s[-1] / spacing - 1e-9)))
    return np.interp(np.linspace(0.0, s[-1], n + 1), s, u)


@dataclass(frozen=True)
class CMMPoints:
    """Nominal points with unit outward normals: ``index`` (tooth / space / rack tooth), ``flank``
    ("left", "right", "tip"), ``segment`` (profile part), ``points`` and ``normals`` (n, 2), mm."""

    part: str
    index: np.ndarray
    flank: np.ndarray
    segment: np.ndarray
    points: np.ndarray
    normals: np.ndarray


def cmm_points(outline: PartOutline, spacing: float = 0.01, teeth: str = "one") -> CMMPoints:
    """Points on every piece of the outline of tooth 0 (``teeth="one"``) or of all teeth, in contour
    order, at equal arc-length steps no longer than ``spacing`` mm per segment (each joint once)."""
    if not spacing > 0:
        raise DesignError("spacing", f"must be a positive length in mm, got {spacing}")
    rows = []
    for piece in outline.pieces:
        seg = piece.segment
        u = _arc_length_parameters(seg, spacing, outline.stretch)
        p, n = seg.point_normal(u)
        if piece.mirror:
            p, n = p * [-1.0, 1.0], n * [-1.0, 1.0]
        if piece.reverse:
            p, n = p[::-1], n[::-1]
        if rows:
            p, n = p[1:], n[1:]            # the joint belongs to the previous piece
        rows.append((p, n, piece.flank, seg.name))
    period_p = np.concatenate([r[0] for r in rows])
    period_n = np.concatenate([r[1] for r in rows])
    flank = np.concatenate([[r[2]] * len(r[0]) for r in rows])
    name = np.concatenate([[r[3]] * len(r[0]) for r in rows])
    ks = [0] if teeth == "one" else list(range(outline.first, outline.first + outline.count))
    if teeth not in ("one", "all"):
        raise DesignError("teeth", f"must be 'one' or 'all', got {teeth!r}")
    placed = [outline.place(period_p, period_n, k) for k in ks]
    count = len(period_p)
    return CMMPoints(outline.part, np.repeat(ks, count), np.tile(flank, len(ks)), np.tile(name, len(ks)),
                     np.concatenate([p for p, _ in placed]), np.concatenate([n for _, n in placed]))


def write_cmm_csv(path: Path, pts: CMMPoints, header: dict | None = None) -> None:
    """CSV: a header block of ``# key: value`` lines (``header``: design, part, frame, units, spacing
    ...), then the columns point, index, flank, segment, x_mm, y_mm, z_mm, nx, ny, nz (z = 0, the
    measuring plane; the normals are unit vectors out of the material)."""
    import csv
    with path.open("w", newline="", encoding="utf-8") as fh:
        for key, value in (header or {}).items():
            fh.write(f"# {key}: {value}\n")
        w = csv.writer(fh)
        w.writerow(["point", "index", "flank", "segment", "x_mm", "y_mm", "z_mm", "nx", "ny", "nz"])
        for i, (k, fl, sg, (x, y), (nx, ny)) in enumerate(zip(pts.index, pts.flank, pts.segment,
                                                               pts.points, pts.normals)):
            w.writerow([i, int(k), fl, sg, f"{x:.9f}", f"{y:.9f}", "0.000000000", f"{nx:.12f}", f"{ny:.12f}",
                        "0.000000000000"])
