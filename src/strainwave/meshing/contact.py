"""Contact and clearance between the moving FS tooth and a CS profile, over the motion.

For a motion parameter phi (rad) every sampled point of the FS right flank and tip land is placed in
the CS frame (Eq. 5). The CS solid is R > B(theta) with B = max(R_wall(|theta|), r_aG): the wall of the
space and, beyond it, the CS tip circle. A point's *clearance* is its distance to that boundary,
taken as the radial gap times the radial component of the boundary's unit normal (exact to first
order in the gap, which is what matters near contact). Only points at R >= r_aG can meet CS
material; at a phi where none is, the clearance is the radial gap below the CS tip circle.

The clearance at phi is the smallest over the points, sharpened by a parabola through the smallest
sample and its neighbours. Near contact (up to a few micrometres) it is the normal distance to first
order; far from contact it is an estimate that can step where the CS wall has a kink (the wall's
normal changes there), which no contact figure depends on. Readings (docs/readings.md, "What the results mean"):

* near contact at phi: clearance <= the near-contact tolerance (the backlash view; contact itself,
  the meshing start and the meshing area are conjugate contact, :mod:`strainwave.meshing.conjugate`);
* interference: some point inside the CS material by more than a tolerance, at any phi;
* the largest clearance while meshing: over phi up to the meshing start.

The clearance extremes are solved over the FS outline (:func:`outline_clearance`: the best samples'
neighbourhoods searched on the FS curves), so they do not move with the outline's sample spacing; over
phi, in :mod:`strainwave.meshing.quarter_wave`.

A quarter of the wave meshes both flanks: the FS right flank at phi and, by symmetry, the left flank
at -phi. The tooth's clearance at phi in [0, 90 deg] is the smaller of the right flank's at +phi and -phi.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.meshing.circular_spline import CSWall
from strainwave.geometry.curves import length, sample_count
from strainwave.drive.kinematics import MotionState, to_cs


@dataclass(frozen=True)
class FlankSamples:
    """Points of the FS right flank (root to tip corner) and tip land, with their part names, the
    curves they were sampled on (``segments[part]``) and their parameters there (``u``)."""

    points: np.ndarray      # (n, 2) tooth frame
    part: np.ndarray        # (n,) index into names
    names: tuple
    corner_index: int
    u: np.ndarray | None = None     # (n,) each point's parameter on its segment (fs.flank + (fs.tip_land,))
    segments: tuple = ()            # those segments: fs.flank + (fs.tip_land,)


def flank_samples(fs, spacing: float) -> FlankSamples:
    """Sample the FS outline at about ``spacing`` mm; the tip corner is one sample of its own."""
    pts, part, names, params = [], [], [], []
    for k, seg in enumerate(fs.flank):
        n = sample_count(seg, spacing)
        u = np.linspace(seg.u_start, seg.u_end, n)
        keep = slice(None) if k == len(fs.flank) - 1 else slice(0, -1)
        pts.append(seg.point(u)[keep])
        part.append(np.full(len(u[keep]), k))
        params.append(u[keep])
        names.append(seg.name)
    corner_index = sum(len(p) for p in pts) - 1
    land = fs.tip_land
    n = max(3, int(math.ceil(land.radius * (land.u_end - land.u_start) / 2 / spacing)) + 1)
    u = np.linspace(land.u_start, 0.5 * (land.u_start + land.u_end), n)[1:]
    pts.append(land.point(u))
    part.append(np.full(len(u), len(names)))
    params.append(u)
    names.append(land.name)
    return FlankSamples(np.concatenate(pts), np.concatenate(part), tuple(names), corner_index, np.concatenate(params),
                        tuple(fs.flank) + (land,))


@dataclass(frozen=True)
class Clearance:
    """Clearance of the FS right flank against the CS boundary at each phi of ``phi`` (rad)."""

    phi: np.ndarray
    clearance: np.ndarray   # mm, negative = penetration
    part: np.ndarray        # name of the FS part with the smallest clearance
    radius: np.ndarray      # R (mm) of that point in the CS frame
    at_corner: np.ndarray   # bool: the smallest clearance is at the FS tip corner
    reaches: np.ndarray     # bool: some FS point is at R >= r_aG (inside the CS tooth's radial zone)


#: The nearest-point search on the CS wall (:func:`_wall_distance`): samples in each round, the first
#: spanning the window, each later one zooming 4-fold on the best; and a coarse search (one round) that
#: :func:`nearest_clearance` ranks the FS samples by.
WALL_SEARCH = (65,) + (9,) * 8
WALL_COARSE = (33,)


def _wall_distance(wall: CSWall, tip_theta: float, theta, radius, counts=WALL_SEARCH) -> np.ndarray:
    """Exact distance (mm; negative inside the CS material) from folded polar points (``theta`` >= 0,
    ``radius``) to the wall curve W(t) = R_wall(|t|) (sin t, cos t), t in [-tip_theta, tip_theta].

    The nearest point is no further than the wall point on the same ray (the radial gap g), so it lies
    within an angle of about g / R either side: that window is sampled at ``counts[0]`` points (deep
    in the space it spans both flanks, whose distance has a narrow valley each), then each further round
    of ``counts[k]`` samples zooms on the best (WALL_SEARCH: to 1/2**22 of the window; the distance,
    quadratic about its minimum, is then exact to ~1e-12 mm at a 0.3 mm gap, and a kink's corner is
    found to that angle).
    """
    Rw = wall.radius(theta)
    gap = Rw - radius
    spread = 1.5 * np.abs(gap) / radius + 1e-12
    lo, hi = np.maximum(theta - spread, -tip_theta), np.minimum(theta + spread, tip_theta)
    px, py = radius * np.sin(theta), radius * np.cos(theta)
    best = np.abs(gap)
    rows = np.arange(theta.size)
    for count in counts:
        t = lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, count)
        r = wall.radius(np.abs(t))
        d = length(px[:, None] - r * np.sin(t), py[:, None] - r * np.cos(t))
        i = np.argmin(d, axis=1)
        best = np.minimum(best, d[rows, i])
        h = (hi - lo) / (count - 1)
        lo, hi = np.maximum(t[rows, i] - h, -tip_theta), np.minimum(t[rows, i] + h, tip_theta)
    return np.where(gap < 0.0, -best, best)


def solid_clearance(wall: CSWall, tip_theta: float, half_pitch_angle: float, points, theta=None, radius=None,
                    exact: tuple | None = None):
    """Clearance (mm) of CS-frame ``points`` (..., 2) to the CS solid; negative inside it.

    The CS is periodic with pitch angle 2 * ``half_pitch_angle`` and symmetric about each space axis,
    so every point is folded into the sector [0, half_pitch_angle] of space 0's right half. Above the
    tip circle r_aG the clearance is the radial gap to the wall (or to the tip circle beyond the CS tip
    corner at ``tip_theta``) times the radial component of the wall's normal, or the distance to the CS
    tip corner, whichever is smaller; below it, the distance to the CS tip corner for points over the
    space, and the radial gap to the tip circle for points under a CS tooth. ``theta`` and ``radius``
    (the points' polar angle and radius) may be passed when the caller has them. ``exact``: over the
    space, the nearest-point distance to the wall searched with these sample counts
    (:func:`_wall_distance`, e.g. WALL_SEARCH) or to the corner, above and below r_aG, instead of the
    first-order one.
    """
    x, y = points[..., 0], points[..., 1]
    th = np.arctan2(x, y) if theta is None else np.asarray(theta, dtype=float)
    R = length(x, y) if radius is None else np.asarray(radius, dtype=float)
    pitch = 2 * half_pitch_angle
    far = np.abs(th) > half_pitch_angle
    turned = np.any(far)
    if turned:
        # The few points beyond half a CS pitch are turned back by whole pitches into space 0: polar
        # angle theta - k pitch here, and (x c - y s, x s + y c) with c, s of k pitch below, for the
        # points over the space only (the others need only their radius).
        polar = th
        th = th.copy()
        th[far] -= np.round(th[far] / pitch) * pitch
    # Mirror into the space's right half.
    th = np.abs(th)
    r_tip = wall.tip_radius
    over = th < tip_theta
    if not over.any():
        # Under a CS tooth: the radial gap to its tip land (negative inside the tooth).
        return r_tip - R
    # Over the space: the exact distance to the CS tip corner, and above the tip circle the smaller of
    # that and the radial gap to the wall times its normal's radial component (the normal distance to
    # first order), so the clearance is continuous across r_aG and the corner. The corner distance is
    # taken at every point and kept over the space: elementwise arithmetic over all the points costs
    # less than gathering the ones over the space.
    corner_x, corner_y = r_tip * math.sin(tip_theta), r_tip * math.cos(tip_theta)
    corner = length(np.abs(x) - corner_x, y - corner_y)
    if turned:
        back = np.flatnonzero(far & over)
        k = np.round(np.take(polar, back) / pitch)
        c, s = np.cos(k * pitch), np.sin(k * pitch)
        xb, yb = np.take(x, back), np.take(y, back)
        np.put(corner, back, length(np.abs(xb * c - yb * s) - corner_x, xb * s + yb * c - corner_y))
    if exact:
        # The nearest wall point may lie above a point under the tip circle too (beside the corner).
        corner[over] = np.minimum(corner[over], _wall_distance(wall, tip_theta, th[over], R[over], exact))
    else:
        high = np.flatnonzero(over & (R >= r_tip))
        if high.size:
            # theta >= 0 here: the wall's own interpolant, without radius()'s mirroring for theta < 0;
            # its value and slope from one search (Hermite.value_slope).
            Rw, dR = wall.curve.value_slope(th.take(high))
            np.put(corner, high, np.minimum(corner.take(high), (Rw - R.take(high)) * Rw / np.sqrt(Rw**2 + dR**2)))
    # Under a CS tooth: the radial gap to its tip land (negative inside the tooth).
    return np.where(over, corner, r_tip - R)


def clearance(fs_samples: FlankSamples, motion, wall: CSWall, phi, tip_theta: float,
              half_pitch_angle: float) -> Clearance:
    """Clearance of the FS right flank at every phi (rad) against the CS (wall, tip circle, corners)."""
    phi = np.asarray(phi, dtype=float)
    state = motion.state(phi)
    st = state.per_point()
    P = to_cs(fs_samples.points[None, :, :], st, planar=True)       # (nphi, npts, 2)
    R = length(P[..., 0], P[..., 1])
    theta = np.arctan2(P[..., 0], P[..., 1])
    gap = solid_clearance(wall, tip_theta, half_pitch_angle, P, theta, R)
    k = np.argmin(gap, axis=1)
    rows = np.arange(len(phi))
    best = gap[rows, k]
    # Parabolic sharpening through the smallest sample and its neighbours, only where all three lie
    # on one FS part and face one smooth stretch of the CS (no wall kink between them).
    n = gap.shape[1]
    km, kp = np.maximum(k - 1, 0), np.minimum(k + 1, n - 1)
    part = fs_samples.part
    th = np.abs(theta[rows[:, None], np.stack([km, k, kp], axis=1)])
    piece = wall.piece_index(np.minimum(th, wall.theta_end))
    smooth = (piece[:, 0] == piece[:, 1]) & (piece[:, 1] == piece[:, 2]) & \
        np.all(th < tip_theta, axis=1) & np.all(R[rows[:, None], np.stack([km, k, kp], axis=1)] >= wall.tip_radius, axis=1)
    same = (part[km] == part[k]) & (part[kp] == part[k]) & (km != k) & (kp != k) & smooth
    g0, g1, g2 = gap[rows, km], best, gap[rows, kp]
    curv = g0 - 2 * g1 + g2
    ok = same & (curv > 0)
    sharpened = g1 - (g2 - g0) ** 2 / (8 * np.where(ok, curv, 1.0))
    best = np.where(ok, np.minimum(best, sharpened), best)
    reaches = R.max(axis=1) >= wall.tip_radius
    names = np.array(fs_samples.names)
    return Clearance(phi, best, names[part[k]], R[rows, k], k == fs_samples.corner_index, reaches)


def tooth_clearance(fs_samples, motion, wall, tip_theta: float, half_pitch_angle: float, phi) -> np.ndarray:
    """The tooth's clearance at each phi (rad): the smaller of the right flank's at +phi and at -phi.

    By symmetry the right flank at -phi is the left flank at +phi, so this is both flanks at once.
    """
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    c = clearance(fs_samples, motion, wall, np.concatenate([phi, -phi]), tip_theta, half_pitch_angle).clearance
    return np.minimum(c[: phi.size], c[phi.size:])


#: :func:`nearest_clearance`: how many of the FS samples with the smallest first-order clearance it
#: measures at each phi, and the rounds and samples of its zoom along the FS outline beside each.
NEAREST_KEEP, NEAREST_ROUNDS, NEAREST_POINTS = 4, 4, 9


def nearest_clearance(fs_samples: FlankSamples, motion, wall: CSWall, phi, tip_theta: float,
                      half_pitch_angle: float) -> np.ndarray:
    """Clearance (mm) of the FS right flank at each phi (rad): the nearest-point distance between the
    FS outline and the CS.

    :func:`clearance` takes each sample's distance to first order (the radial gap times the wall
    normal's radial component), exact near contact but stepping where the CS wall has a kink (its
    normal jumps there) once the gap grows, and deep in the space ranks the FS points wrongly. Here, at
    each phi, the NEAREST_KEEP samples nearest the CS by a coarse search (WALL_COARSE) are taken, the FS outline between each and its neighbours on the same part is
    searched by NEAREST_ROUNDS rounds of NEAREST_POINTS samples (each zooming 4-fold), and every point
    is measured by its exact distance to the CS (:func:`_wall_distance`). This is what the clearance
    figures draw; the contact figures use the first-order value, which agrees near contact.
    """
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    P = to_cs(fs_samples.points[None, :, :], motion.state(phi).per_point())
    coarse = solid_clearance(wall, tip_theta, half_pitch_angle, P, exact=WALL_COARSE)
    keep = min(NEAREST_KEEP, coarse.shape[1])
    k = np.argpartition(coarse, keep - 1, axis=1)[:, :keep]
    rows = np.repeat(np.arange(len(phi)), keep)
    k = k.ravel()
    best = solid_clearance(wall, tip_theta, half_pitch_angle, P[rows, k], exact=WALL_SEARCH)
    u, part, segments = fs_samples.u, fs_samples.part, fs_samples.segments
    if u is not None and segments:
        n = len(u)
        before, after = np.maximum(k - 1, 0), np.minimum(k + 1, n - 1)
        lo = np.where(part[before] == part[k], u[before], u[k])
        hi = np.where(part[after] == part[k], u[after], u[k])
        lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)       # some FS curves run with decreasing u
        sub = motion.state(phi[rows]).per_point()
        idx = np.arange(k.size)
        for count in (NEAREST_POINTS,) * NEAREST_ROUNDS:
            x = lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, count)
            pts = np.empty(x.shape + (2,))
            for j in np.unique(part[k]):
                sel = part[k] == j
                pts[sel] = segments[j].point(x[sel].ravel()).reshape(-1, count, 2)
            c = solid_clearance(wall, tip_theta, half_pitch_angle, to_cs(pts, sub), exact=WALL_SEARCH)
            i = np.argmin(c, axis=1)
            best = np.minimum(best, c[idx, i])
            h = (hi - lo) / (count - 1)
            lo, hi = np.maximum(x[idx, i] - h, lo), np.minimum(x[idx, i] + h, hi)
    out = np.full(len(phi), np.inf)
    np.minimum.at(out, rows, best)
    return out


#: The zooming search over the FS outline (:func:`outline_clearance`): rounds and samples per round; and
#: how many sample spacings above the other flank's best sample a flank's may lie and still be searched
#: when only the smaller of the two counts (``paired``).
ZOOM_ROUNDS, ZOOM_POINTS = 5, 17
PAIR_MARGIN_SPACINGS = 4


def outline_clearance(fs_samples: FlankSamples, motion, wall: CSWall, phi, tip_theta: float,
                      half_pitch_angle: float, paired: bool = False) -> np.ndarray:
    """The smallest clearance (mm) over the FS outline (right flank and tip land) at each phi (rad),
    solved over the outline: for every FS part whose best sample lies within one sample spacing of the
    best overall (between samples the clearance cannot dip by more than half a spacing), the stretch
    between that sample and each neighbour, on the part's own curve up to its ends (so a stretch next
    to a junction is searched too), is searched by ZOOM_ROUNDS rounds of ZOOM_POINTS samples, each
    round zooming on the best (its bracket shrinks 8-fold a round: to 1/8**ZOOM_ROUNDS of the sample
    spacing, 0.1 nm at 4 um; a smooth minimum is then exact to ~1e-14 mm and one on a kink to its
    slope times 0.1 nm). A contact point between two samples is found, not read high by the sampling; the result
    never exceeds the sampled value.

    ``paired``: ``phi`` holds two halves (the right flank at +phi and at -phi) of which the caller takes
    the smaller at each phi (:func:`tooth_outline_clearance`). A half whose best sample lies more than
    PAIR_MARGIN_SPACINGS spacings above the other's cannot be that smaller one (it dips by at most half
    a spacing between samples), so it is not searched and keeps its sampled value.
    """
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    state = motion.state(phi)
    gap = solid_clearance(wall, tip_theta, half_pitch_angle,
                          to_cs(fs_samples.points[None, :, :], state.per_point(), planar=True))
    best = gap.min(axis=1)
    u, part, segments = fs_samples.u, fs_samples.part, fs_samples.segments
    if u is None or not segments or len(u) < 2:
        return best
    n = len(u)
    window = float(np.max(np.hypot(*np.diff(fs_samples.points, axis=0).T)))
    searched = best <= np.roll(best, best.size // 2) + PAIR_MARGIN_SPACINGS * window if paired else True
    rows, parts, lo, mid, hi = [], [], [], [], []
    for j, seg in enumerate(segments):
        idx = np.nonzero(part == j)[0]
        if not idx.size:
            continue
        k = idx[np.argmin(gap[:, idx], axis=1)]
        near = np.nonzero((gap[np.arange(len(phi)), k] <= best + window) & searched)[0]
        k = k[near]
        # The tip land is sampled to its middle (the other half is the left flank's, at -phi).
        u_end = seg.u_end if j < len(segments) - 1 else u[idx[-1]]
        before, after = np.maximum(k - 1, 0), np.minimum(k + 1, n - 1)
        rows.append(near)
        parts.append(np.full(near.size, j))
        lo.append(np.where((k > 0) & (part[before] == j), u[before], seg.u_start))
        mid.append(u[k])
        hi.append(np.where((k < n - 1) & (part[after] == j), u[after], u_end))
    rows, parts = np.concatenate(rows * 2), np.concatenate(parts * 2)
    a, b = np.concatenate(lo + mid), np.concatenate(mid + hi)
    a, b = np.minimum(a, b), np.maximum(a, b)           # some FS curves run with decreasing u
    # Each search row's motion state is its phi's (the same values as evaluated again).
    sub = MotionState(state.turn[rows, None], state.turn_rate[rows, None], state.origin[rows, None, :],
                      state.origin_rate[rows, None, :])
    steps = np.linspace(0.0, 1.0, ZOOM_POINTS)
    lowest = np.full(a.shape, np.inf)
    # The same rows every round: each part's search rows and the row index, found once.
    groups = [(segments[j], parts == j) for j in np.unique(parts)]
    at = np.arange(a.size)
    for _ in range(ZOOM_ROUNDS):
        x = a[:, None] + (b - a)[:, None] * steps
        pts = np.empty(x.shape + (2,))
        for seg, sel in groups:
            pts[sel] = seg.point(x[sel].ravel()).reshape(-1, ZOOM_POINTS, 2)
        c = solid_clearance(wall, tip_theta, half_pitch_angle, to_cs(pts, sub, planar=True))
        i = np.argmin(c, axis=1)
        lowest = np.minimum(lowest, c[at, i])
        h = (b - a) / (ZOOM_POINTS - 1)
        x_best = x[at, i]
        a, b = np.maximum(x_best - h, a), np.minimum(x_best + h, b)
    np.minimum.at(best, rows, lowest)
    return best


def tooth_outline_clearance(fs_samples, motion, wall, tip_theta: float, half_pitch_angle: float, phi) -> np.ndarray:
    """:func:`tooth_clearance` solved over the FS outline (:func:`outline_clearance`), both flanks."""
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    c = outline_clearance(fs_samples, motion, wall, np.concatenate([phi, -phi]), tip_theta, half_pitch_angle, paired=True)
    return np.minimum(c[: phi.size], c[phi.size:])
