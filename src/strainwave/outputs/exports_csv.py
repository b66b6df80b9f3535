"""CSV point lists of the rack, FS and CS profiles (x_mm, y_mm, nx, ny, segment).

Frames (README, "Frames"): the rack in frame K (pitch line Y = 0, tooth axis X = 0, one full tooth
from space axis to space axis); the FS tooth in its tooth frame r but with the origin at the FS centre
(frame 2: y along the tooth axis), root to root; the CS space in frame g (origin at the CS centre,
y along the space axis), from the left CS tooth's axis through the space to the right tooth's axis.
Normals are unit and point out of the part's material. ``segment`` names the part of the profile.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from strainwave.geometry.curves import EVEN_PROBES, even_parameters, even_samples
from strainwave.outputs.paths import check_writable


def _sample(seg, spacing):
    u = even_samples(seg, spacing)
    return seg.point(u), seg.normal(u)


def rack_points(rack, spacing: float = 0.002):
    """One rack tooth, left space axis to right space axis, frame K."""
    rows = []
    right = [(*_sample(s, spacing), s.name) for s in rack.segments]
    for p, n, name in reversed(right):
        rows.append((p[::-1] * [-1, 1], n[::-1] * [-1, 1], name))
    rows += right
    return rows


def fs_points(fs, spacing: float = 0.002):
    """One FS tooth in frame 2 (origin at the FS centre), left root to right root."""
    shift = np.array([0.0, fs.neutral_radius])
    right = [(*_sample(s, spacing), s.name) for s in fs.flank]
    land_p, land_n = _sample(fs.tip_land, spacing)
    # Left flank root -> tip (the mirror of the right flank, which runs root -> tip), the tip land from
    # the left corner to the right one, then the right flank tip -> root.
    rows = [(p * [-1, 1] + shift, n * [-1, 1], name) for p, n, name in right]
    rows.append((land_p[::-1] + shift, land_n[::-1], fs.tip_land.name))
    rows += [(p[::-1] + shift, n[::-1], name) for p, n, name in reversed(right)]
    return rows


def cs_points(ev, spacing: float = 0.002):
    """One CS space (frame g): from the left CS tooth's axis over its tip land, down the left wall,
    across the root and up the right wall to the right tooth's axis.

    The CS material is outside the space (at larger R on the walls, beyond r_aG on the tip lands);
    normals point out of it, into the space, like every other part's. ``segment`` names the FS part
    that formed each stretch of the wall, and the tip land after the spline it is on ("DS tip land" on a
    pancake's dynamic spline, design.pancake; meshing.imported_cs reads both names back).
    """
    wall = ev.wall
    r_tip = wall.tip_radius
    tip_theta = ev.cs_tip_theta
    half = math.pi / ev.design.drive.circular_spline_teeth
    spans = [(p.theta_start, min(p.theta_end, tip_theta), p.source) for p in wall.pieces
             if min(p.theta_end, tip_theta) > p.theta_start]
    # Every piece's length probe in one call on the wall, then every piece's samples in another (the
    # wall's curve is evaluated point by point: the same values as one call per piece).
    thetas = [np.linspace(a, b, EVEN_PROBES) for a, b, _ in spans]
    probe = wall.points(np.concatenate(thetas))[0].reshape(-1, EVEN_PROBES, 2)
    at = [even_parameters(t, pts, spacing) for t, pts in zip(thetas, probe)]
    counts = [t.size for t in at]
    p, into_cs = wall.points(np.concatenate(at))
    ends = np.cumsum(counts)[:-1]
    rows = [(pp, -nn, source) for pp, nn, (_a, _b, source) in zip(np.split(p, ends), np.split(into_cs, ends), spans)]
    n = max(3, int(math.ceil(r_tip * (half - tip_theta) / spacing)) + 1)
    t = np.linspace(tip_theta, half, n)
    radial = np.stack([np.sin(t), np.cos(t)], -1)
    rows.append((r_tip * radial, -radial, f"{ev.design.drive.mating_spline} tip land"))
    left = [(p[::-1] * [-1, 1], nn[::-1] * [-1, 1], name) for p, nn, name in reversed(rows)]
    return left + rows


def write_csv(path: Path, rows) -> None:
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["x_mm", "y_mm", "nx", "ny", "segment"])
        for p, n, name in rows:
            for (x, y), (nx, ny) in zip(p, n):
                w.writerow([f"{x:.9f}", f"{y:.9f}", f"{nx:.9f}", f"{ny:.9f}", name])


def write_profiles(ev, folder: Path, force: bool = False) -> list[Path]:
    """Write rack.csv (where a rack generates the FS), fs.csv and cs.csv into ``folder``; refuse to overwrite without ``force``."""
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    parts = ([("rack.csv", rack_points(ev.rack))] if ev.rack is not None else []) + \
        [("fs.csv", fs_points(ev.fs)), ("cs.csv", cs_points(ev))]
    for name, rows in parts:
        path = folder / name
        check_writable(path, force)
        write_csv(path, rows)
        out.append(path)
    return out
