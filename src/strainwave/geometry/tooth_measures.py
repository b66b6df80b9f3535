"""Measures of any FS tooth, whatever family made it: the flank's pressure angle at the pitch circle
and the root round as cut.

Both are read off the FS outline itself (frame r of :mod:`strainwave.geometry.generation`: origin on
the neutral curve, FS centre at (0, -r)), so a rack tooth, a tooth given directly (Liu 2025) and an
imported one are measured alike.

* Pressure angle at the pitch circle r2: the angle between the flank's tangent and the radius
  through the point where the flank crosses r2. For a rack-generated tooth it equals the rack's
  profile angle at its pitch point (the rack touches the FS there with the pitch line tangent to the
  pitch circle, the paper's Eq. 1), which is the closed-form check in tests/test_tooth_measures.py.
* Root round: the smallest radius of curvature where the flank curves into the space (concave), below
  the pitch circle, from the circle through three neighbouring points. For a hobbed tooth this is
  the generated fillet, not the hob's tip radius, which is what the Dolan-Broghamer root factor asks
  for (AGMA 908-B89, r_f). A sharp corner between two pieces of outline is no round: it is reported
  by :func:`root_corner_angle` and the radius read is the one beside it.
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.errors import GeometryError

#: Point spacing (mm) of the curvature reading: the three-point circle is exact on an arc, and round-off
#: in coordinates near 50 mm (1e-14 mm) costs about 1e-14 / spacing^2 = 1e-6 /mm of curvature.
CURVATURE_SPACING = 1e-4


def _radius(points: np.ndarray, neutral_radius: float) -> np.ndarray:
    return np.hypot(points[:, 0], points[:, 1] + neutral_radius)


def pitch_pressure_angle(points, pitch_radius: float, neutral_radius: float) -> float:
    """Pressure angle (rad) of the flank ``points`` (root to tip, frame r) at the circle ``pitch_radius``.

    The crossing is interpolated between the two samples that bracket it and the tangent is their chord;
    raises :class:`GeometryError` where the flank does not cross the circle.
    """
    pts = np.asarray(points, float)
    rho = _radius(pts, neutral_radius) - pitch_radius
    cross = np.nonzero((rho[:-1] <= 0) & (rho[1:] > 0))[0]
    if cross.size == 0:
        raise GeometryError(f"the FS flank does not cross the pitch circle r2 = {pitch_radius:.6f} mm")
    k = int(cross[0])
    t = pts[k + 1] - pts[k]
    s = rho[k] / (rho[k] - rho[k + 1])
    p = pts[k] + s * t
    radial = np.array([p[0], p[1] + neutral_radius])
    cos_angle = abs(float(np.dot(t, radial))) / (math.hypot(*t) * math.hypot(*radial))
    return math.acos(min(1.0, cos_angle))


def _piece_points(seg) -> np.ndarray:
    coarse = seg.point(np.linspace(seg.u_start, seg.u_end, 65))
    length = float(np.hypot(*np.diff(coarse, axis=0).T).sum())
    return seg.point(np.linspace(seg.u_start, seg.u_end, max(5, int(length / CURVATURE_SPACING) + 1)))


def _signed_curvature(pts: np.ndarray) -> np.ndarray:
    """Signed curvature (1/mm) of the circle through each point and its neighbours; > 0 turning left."""
    a, b, c = pts[:-2], pts[1:-1], pts[2:]
    ab, bc, ac = b - a, c - b, c - a
    cross = ab[:, 0] * bc[:, 1] - ab[:, 1] * bc[:, 0]
    return 2 * cross / (np.hypot(*ab.T) * np.hypot(*bc.T) * np.hypot(*ac.T))


def root_round_radius(fs) -> float:
    """Smallest concave radius of curvature (mm) of the FS flank below the pitch circle (module doc).

    The right flank runs root to tip with the tooth on its left, so it turns right (clockwise) where
    it curves into the space. Returns inf where the root has no concave curvature at all (straight
    pieces meeting in corners).
    """
    best = math.inf
    for seg in fs.flank:
        pts = _piece_points(seg)
        kappa = _signed_curvature(pts)
        below = _radius(pts[1:-1], fs.neutral_radius) < fs.pitch_radius
        concave = -kappa[below & (kappa < 0)]
        if concave.size:
            best = min(best, 1.0 / float(concave.max()))
    return best


def root_corner_angle(fs) -> float:
    """Largest turn (deg) between two neighbouring pieces of the flank below the pitch circle; 0 when
    the root is tangent-continuous (every rack-generated tooth)."""
    worst = 0.0
    for a, b in zip(fs.flank[:-1], fs.flank[1:]):
        end = a.point(np.array([a.u_end]))[0]
        if _radius(end[None, :], fs.neutral_radius)[0] >= fs.pitch_radius:
            continue
        ta = a.tangent(np.array([a.u_end]))[0]
        tb = b.tangent(np.array([b.u_start]))[0]
        cos_turn = float(np.dot(ta, tb)) / (math.hypot(*ta) * math.hypot(*tb))
        worst = max(worst, math.degrees(math.acos(max(-1.0, min(1.0, cos_turn)))))
    return worst
