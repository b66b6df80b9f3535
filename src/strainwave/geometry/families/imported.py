"""An FS tooth given as points (``[flexspline_tooth] type = "imported"``), fitted by a spline.

The CSV (:mod:`strainwave.geometry.profile_csv`) holds the right flank, or the whole tooth, in the
tooth frame r (origin on the neutral curve, y along the tooth axis; ``frame = "tooth"``) or with the
origin at the FS centre as ``strainwave design --out`` writes ``fs.csv`` (``frame = "centre"``).
Points with x >= 0 are used, ordered from the root up (duplicates dropped), and fitted by a
parametric cubic spline over the chord length: interpolating (``smoothing = 0``, the default) or
SciPy's smoothing spline (``splprep``) with that smoothing factor. The fit error reported is, for the
interpolating spline, the largest distance of each left-out point from the spline through every other
point (an estimate that overstates the full fit's error), for the smoothing spline the largest
distance of the points from the fit. The outline is then cut at the drive's tip circle like every
family's; there is no rack, no round and no double-envelope check (references 2.5: twin's
``PointwiseTooth``, materia's ``Sampled`` form).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from strainwave.errors import DesignError
from strainwave.geometry.families.base import Family, ToothShape
from strainwave.geometry.generation import finish_tooth
from strainwave.geometry.profile_csv import ProfilePoints, read_profile

SECTION = "flexspline_tooth"
KEYS = {"type": str, "file": str, "frame": str, "smoothing": float}
OPTIONAL = frozenset({"frame", "smoothing"})


@dataclass(frozen=True)
class ImportedToothParams:
    module: float
    profile: ProfilePoints
    frame: str = "tooth"
    smoothing: float = 0.0

    type = "imported"


@dataclass(frozen=True)
class SplineSegment:
    """A parametric cubic spline segment (SciPy tck), u in [u_start, u_end]; normals out of the tooth."""

    name: str
    tck: tuple = None
    u_start: float = 0.0
    u_end: float = 1.0

    def point(self, u):
        from scipy.interpolate import splev
        u = np.asarray(u, dtype=float)
        x, y = splev(u, self.tck)
        return np.stack([np.asarray(x), np.asarray(y)], axis=-1)

    def tangent(self, u):
        from scipy.interpolate import splev
        dx, dy = splev(np.asarray(u, dtype=float), self.tck, der=1)
        t = np.stack([np.asarray(dx), np.asarray(dy)], axis=-1)
        return t / np.linalg.norm(t, axis=-1, keepdims=True)

    def normal(self, u):
        # Root to tip on the right flank the tooth lies to the left: the outward normal is the tangent
        # turned clockwise.
        t = self.tangent(u)
        return np.stack([t[..., 1], -t[..., 0]], axis=-1)

    def point_normal(self, u):
        return self.point(u), self.normal(u)


#: A point this close (mm) below the tip circle counts as on it: the flank ends there (the tip land
#: beyond is the tip circle anyway); the spline's end is carried on by TIP_REACH mm to cross it.
TIP_TOLERANCE = 1e-6
TIP_REACH = 1e-3


def _flank_points(p: ImportedToothParams, neutral_radius: float, tip_radius: float) -> np.ndarray:
    pts, _ = p.profile.arrays()
    if p.frame == "centre":
        pts = pts - [0.0, neutral_radius]
    pts = pts[pts[:, 0] >= 0]
    radius = np.hypot(pts[:, 0], pts[:, 1] + neutral_radius)
    if pts.shape[0] < 4:
        raise DesignError(f"{SECTION}.file", "fewer than 4 points lie right of the tooth axis (x >= 0)")
    if radius[0] > radius[-1]:
        pts = pts[::-1]
    keep = np.concatenate([[True], np.hypot(*np.diff(pts, axis=0).T) > 1e-9])
    pts = pts[keep]
    top = np.nonzero(np.hypot(pts[:, 0], pts[:, 1] + neutral_radius) >= tip_radius - TIP_TOLERANCE)[0]
    if not top.size:
        raise DesignError(f"{SECTION}.file", f"the imported flank does not reach the FS tip circle r2 + h_n/2 = "
                                             f"{tip_radius:.6f} mm: reduce drive.working_depth or give the whole flank")
    if top[0] < 3:
        raise DesignError(f"{SECTION}.file", f"only {top[0] + 1} points lie below the FS tip circle "
                                             f"{tip_radius:.6f} mm: is flexspline_tooth.frame (\"{p.frame}\") right?")
    return pts[: top[0] + 1]


def fit(points: np.ndarray, smoothing: float):
    """(tck, u end, fit-error estimate in mm) of the module doc."""
    from scipy.interpolate import splev, splprep
    chord = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    tck, _ = splprep(points.T, u=chord, s=smoothing, k=3)
    if smoothing > 0:
        x, y = splev(chord, tck)
        return tck, chord[-1], float(np.max(np.hypot(x - points[:, 0], y - points[:, 1])))
    half = points[::2]
    coarse, _ = splprep(half.T, u=chord[::2], s=0, k=3)
    x, y = splev(chord[1::2], coarse)
    return tck, chord[-1], float(np.max(np.hypot(x - points[1::2, 0], y - points[1::2, 1])))


def parse(t: dict, drive, base_dir=None) -> ImportedToothParams:
    frame = t.get("frame", "tooth")
    if frame not in ("tooth", "centre"):
        raise DesignError(f"{SECTION}.frame", f"must be \"tooth\" (origin on the neutral curve) or \"centre\" "
                                              f"(origin at the FS centre), got {frame!r}")
    if "smoothing" in t and t["smoothing"] < 0:
        raise DesignError(f"{SECTION}.smoothing", f"must be 0 (interpolate) or positive, got {t['smoothing']}")
    p = ImportedToothParams(drive.module, read_profile(t["file"], base_dir, f"{SECTION}.file"), frame,
                            t.get("smoothing", 0.0))
    _flank_points(p, drive.neutral_radius, drive.fs_tip_radius)
    return p


def to_table(p: ImportedToothParams) -> dict:
    return {"type": p.type, "file": p.profile.path, "frame": p.frame, "smoothing": p.smoothing}


def build(p, drive, neutral_radius: float, check_undercut: bool = True) -> ToothShape:
    pts = _flank_points(p, neutral_radius, drive.fs_tip_radius)
    tck, end, error = fit(pts, p.smoothing)
    seg = SplineSegment("FS imported flank", tck, 0.0, float(end) + TIP_REACH)
    fs = finish_tooth([seg], drive.fs_pitch_radius, neutral_radius, drive.fs_tip_radius, False,
                      f"{SECTION}.file", "the imported points")
    return ToothShape(fs, None, {"points": len(pts), "fit_error_estimate_mm": error,
                                 "smoothing": p.smoothing}, (), False)


def free_parameters(p, drive) -> tuple:
    return ()


FAMILY = Family(ImportedToothParams.type, SECTION,
                "FS tooth imported from points, fitted by a cubic spline",
                KEYS, OPTIONAL, parse, to_table, build, free_parameters)
