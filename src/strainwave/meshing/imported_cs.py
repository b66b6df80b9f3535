"""A circular spline given as points (``[circular_spline] type = "imported"``), in place of the envelope.

The points are one CS space in the CS frame g (origin at the CS centre, y along the space axis), as
``strainwave design --out`` writes ``cs.csv``. The right half (x >= 0) is the wall R(theta) from the
space axis up to the CS tip circle r_aG; what lies beyond (the tip land) is the tip circle anyway.
Each run of points with one ``segment`` name becomes one wall piece (so the wall's kinks, where the
FS part forming it changes, stay knots): a cubic Hermite R(theta) through the points with the slopes
dR/dtheta their normals give, or, without normals, the interpolating cubic spline (not-a-knot) through
them; a piece whose first point lies a step past the last of the piece before (a CMM list samples each
segment apart) starts at that joint (:func:`_fit_from_joint`). Clearance, contact and interference are then computed against this wall exactly as against a
generated one (:mod:`strainwave.meshing.contact`); there is no envelope, so no double-envelope check.

The fit error reported is an estimate of the interpolation error: each piece is refitted through
every other point and the largest radial distance of the left-out points from it is taken (for a
cubic Hermite that overstates the error of the full fit about sixteen-fold).
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.errors import DesignError
from strainwave.meshing.circular_spline import CSWall, WallPiece
from strainwave.meshing.hermite import Hermite

KEY = "circular_spline.file"
#: How far (mm) the wall's last point may sit from r_aG and still end on the tip circle.
TIP_TOLERANCE = 1e-6
#: The segment names of the tip land, which is not the wall: a cs.csv names it after its spline (a
#: pancake's dynamic spline's "DS tip land"; a DS's files written before said "CS tip land" too).
TIP_LAND_SEGMENTS = ("CS tip land", "DS tip land")


def _slopes(theta, radius, normals, points):
    """dR/dtheta at the points from their normals (DesignError where the wall runs radially)."""
    x, y = points[:, 0], points[:, 1]
    tx, ty = -normals[:, 1], normals[:, 0]
    dth = (y * tx - x * ty) / radius**2
    dR = (x * tx + y * ty) / radius
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = dR / dth
    if not np.all(np.isfinite(slope)):
        raise DesignError(KEY, "the imported CS wall has a radial stretch: it is not a graph R(theta)")
    return slope


def _fit(theta, radius, slope):
    """Hermite R(theta) through the points with the slopes ``slope`` (from the normals), or, where that
    is None, those of the interpolating cubic spline (not-a-knot; np.gradient's below four points)."""
    if slope is not None:
        return Hermite(theta, radius, slope)
    if theta.size < 4:
        return Hermite(theta, radius, np.gradient(radius, theta))
    from scipy.interpolate import CubicSpline    # only for an imported CS: not on every command's start-up
    spline = CubicSpline(theta, radius)
    return Hermite(theta, radius, spline(theta, 1))


def _fit_from_joint(joint, theta, radius, slope, own):
    """The piece's fit when it starts at ``joint`` (theta, R), the last point of the piece before, its own
    first point lying a step further on (a CMM list samples each segment apart and gives the joint to the
    piece before; design --out repeats it). The joint becomes the piece's first knot, with the slope of
    ``own``, the fit of the piece's own points (:func:`_fit`; None for one point: its own ``slope``),
    carried to it (without normals, ``slope`` None, one more point of the interpolating spline), so that
    the wall is not carried past the points over the step (that read the example's CMM list at 0.01 mm
    1.1 um too deep beside the CS root); a segment shorter than the step, one point of its own, is then a
    piece too (there the FS tip corner's)."""
    theta_j, radius_j = joint
    theta, radius = np.concatenate([[theta_j], theta]), np.concatenate([[radius_j], radius])
    if slope is None:
        return _fit(theta, radius, None)
    carried = own(np.array([theta_j]), 1) if own is not None else slope[:1]
    return Hermite(theta, radius, np.concatenate([carried, slope]))


def imported_wall(profile, tip_radius: float, teeth: int) -> tuple[CSWall, float, float]:
    """(wall, CS tip corner's polar angle theta (rad), fit-error estimate in mm) of an imported CS."""
    points, normals = profile.arrays()
    names = np.array(profile.segments if profile.segments is not None else [""] * len(points))
    theta = np.arctan2(points[:, 0], points[:, 1])
    R = np.hypot(points[:, 0], points[:, 1])
    right = (points[:, 0] >= 0) & (theta <= math.pi / teeth + 1e-12) & ~np.isin(names, TIP_LAND_SEGMENTS)
    if not np.any(right):
        raise DesignError(KEY, "no point of the imported CS lies right of its space axis (x >= 0)")
    idx = np.nonzero(right)[0]
    idx = idx[np.argsort(theta[idx], kind="stable")]
    # Up to where the wall first comes down to the tip circle.
    down = np.nonzero(R[idx] <= tip_radius + TIP_TOLERANCE)[0]
    if not down.size:
        raise DesignError(KEY, f"the imported CS never comes down to its tip circle r_aG = r_G - h_n/2 = "
                               f"{tip_radius:.6f} mm (lowest point at {R[idx].min():.6f} mm)")
    idx = idx[: down[0] + 1]
    if theta[idx[0]] > 1e-9:
        raise DesignError(KEY, f"the imported CS starts at theta = {math.degrees(theta[idx[0]]):.4g} deg, "
                               "not on the space axis")
    pieces, errors, jump = [], [0.0], 0.0
    bounds = [0] + [k for k in range(1, len(idx)) if names[idx[k]] != names[idx[k - 1]]] + [len(idx)]
    prev_end = None
    for a, b in zip(bounds[:-1], bounds[1:]):
        sel = idx[a:b]
        keep = np.concatenate([[True], np.diff(theta[sel]) > 1e-13])
        sel = sel[keep]
        joint = None
        if prev_end is not None and theta[sel[0]] > prev_end + 1e-13:
            joint = (prev_end, float(pieces[-1].radius(prev_end)))
        if sel.size + (joint is not None) < 2:
            continue
        slope = None if normals is None else _slopes(theta[sel], R[sel], normals[sel], points[sel])
        own = _fit(theta[sel], R[sel], slope) if sel.size >= 2 else None
        fit = own if joint is None else _fit_from_joint(joint, theta[sel], R[sel], slope, own)
        t = fit.x
        if sel.size >= 5:
            coarse = _fit(theta[sel[::2]], R[sel[::2]], None if slope is None else slope[::2])
            errors.append(float(np.max(np.abs(coarse(theta[sel[1::2]]) - R[sel[1::2]]))))
        start = 0.0 if prev_end is None else prev_end
        if joint is not None:
            # How well the points resolve the wall between the joint and this piece's first point: the
            # fit through the joint against the piece's own points carried over the step (their fit,
            # or one point's tangent), the wall's uncertainty there.
            g = np.linspace(t[0], t[1], 9)
            first = np.array([t[1]])
            carried = own(g) if own is not None else fit(first) + fit(first, 1) * (g - t[1])
            jump = max(jump, float(np.max(np.abs(fit(g) - carried))))
        elif prev_end is not None:
            jump = max(jump, abs(float(fit(start)) - float(pieces[-1].radius(start))))
        pieces.append(WallPiece(str(names[sel[0]]) or "imported CS", start, float(t[-1]), fit, t,
                                np.full(t.shape, np.nan)))
        prev_end = float(t[-1])
    wall = CSWall(tuple(pieces), tip_radius, False, jump)
    try:
        tip_theta = wall.theta_at_radius(tip_radius)
    except ValueError:
        tip_theta = wall.theta_end         # the last point lies on r_aG to within TIP_TOLERANCE
    return wall, tip_theta, max(errors)
