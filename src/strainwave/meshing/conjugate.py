"""Conjugate contact, decided on the envelope solutions themselves (no clearance threshold).

At wave-generator angle phi the FS tooth is in conjugate contact with the CS when a point the FS
generates at phi lies on the CS boundary (docs/figures.md, "Conjugate contact"). The points generated
are the envelope points of each smooth FS segment (solutions of Eq. 5's condition f(u, phi) = 0,
:mod:`strainwave.meshing.envelope`) and the FS tip corner's path. Every such curve is held as
candidates R_c(theta) (:mod:`strainwave.meshing.circular_spline`): piecewise cubics through exact
points. A candidate point is *on the boundary* where

    R_c(theta) >= R_wall(|theta|) - tolerance       (the wall is the largest R of all candidates),

``tolerance`` a numerical one (default 1e-6 mm, the setting ``[analysis] conjugate_tolerance``).
Contact in the CS working zone R in [r_aG, R_root - 0.01 m] is meshing contact; contact deeper (the
FS tip land and corner on the CS root near the major axis) is root contact, reported apart.

Everything is exact on the interpolants, whatever the grids:

* the theta-sets are bounded by the roots of three piecewise cubics (R_c - R_wall + tolerance,
  R_c - r_aG, R_root - 0.01 m - R_c), found on every cubic piece between the critical points of the
  cubic, so no stretch is missed however short;
* each stretch is mapped to phi through exact envelope points (:mod:`strainwave.meshing.ray_points`):
  at its ends the point of the envelope on the ray theta is solved for (u, phi) by Newton's method on
  f(u, phi) = 0 and the ray condition;
  an extreme of phi inside the stretch (an envelope fold: the FS leaves the CS there) is refined by
  golden-section search on the same exact points;
* the phi-sets of all stretches are joined over the quarter wave: the right flank at +phi and, by
  symmetry, the left flank at -phi, so a stretch at phi < 0 counts at |phi|.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.meshing.hermite import Hermite, HermiteSet
from strainwave.meshing.ray_points import CORNER, PointSolver, phi_ranges
from strainwave.meshing.roots import maximise_bracketed, solve_bracketed

#: Depth (in modules) of the CS root zone: the working zone ends this far below the CS root.
ROOT_ZONE_MODULES = 0.01


@dataclass(frozen=True)
class Stretch:
    """One stretch of a candidate on the CS boundary: its FS part, theta (rad), phi range (rad), kind."""

    source: str
    theta: tuple
    phi: tuple                  # (min, max) of the generating phi over the stretch, exact
    radius: tuple               # (min, max) R (mm) over the stretch
    kind: str                   # "meshing" or "root"


@dataclass(frozen=True)
class Conjugate:
    """Conjugate contact over the quarter wave phi in [0, 90 deg] (rad)."""

    stretches: list
    intervals: list             # [(a, b, sources)] meshing contact, tip corner included
    smooth_intervals: list      # the same from smooth FS segments only
    root_intervals: list        # [(a, b, sources)] root contact
    meshing_start: float        # largest phi with meshing contact, nan if none
    meshing_start_smooth: float
    share: float                # measure of the meshing contact over pi / 2
    tolerance: float


def _mirrored(h: Hermite) -> Hermite:
    """R(-theta) as a Hermite: the same cubics, reflected."""
    y, dy = h(h.x), h(h.x, 1)
    return Hermite(-h.x[::-1], y[::-1], -dy[::-1])


def _keys(values, groups):
    key = np.empty(values.shape, dtype=complex)
    key.real, key.imag = groups, values
    return key


def _with_cuts(cuts, side, extra, extra_side):
    """``cuts`` (sorted by (side, value) and distinct within each side) with ``extra`` merged in: the
    distinct values of each side, sorted, as ``np.unique`` of each side's values would give them."""
    if not extra.size:
        return cuts, side
    order = np.lexsort((extra, extra_side))
    extra, extra_side = extra[order], extra_side[order]
    key, extra_key = _keys(cuts, side), _keys(extra, extra_side)
    at = key.searchsorted(extra_key)
    new = key.take(np.minimum(at, key.size - 1)) != extra_key
    new[1:] &= extra_key[1:] != extra_key[:-1]
    return np.insert(cuts, at[new], extra[new]), np.insert(side, at[new], extra_side[new])


def _cubic_roots(*problems):
    """Every root in (p, q) of the cubics coeff (about p) on each piece, for many curves and several
    conditions at once: each problem is (func, coeff, p, q, group), one bracketed solve serves all.

    Piece i belongs to curve ``group[i]``; ``func(t, groups)`` evaluates the curves exactly, ``coeff[0]``
    is its value at p (the cubic's own coefficient there) and consecutive pieces of a curve share their
    ends (q[i] = p[i + 1]). So the piece ends are known and only the critical points (and an end that
    p + (q - p) does not round back onto) are evaluated. The solver treats each bracket on its own, so
    each root is the one a solve of its problem alone finds. Returns (roots, their groups) per problem.
    """
    brackets = [_brackets(*problem) for problem in problems]
    bounds = np.cumsum([0] + [b[0].size for b in brackets])
    if not bounds[-1]:
        return [(np.empty(0), np.empty(0, dtype=int)) for _ in problems]

    def func(t, k):
        # The open brackets stay in order: each problem's are one run of k.
        out = np.empty(t.shape)
        at = k.searchsorted(bounds)
        for (f, *_), (*_b, group), a, b, first in zip(problems, brackets, at[:-1], at[1:], bounds):
            if b > a:
                out[a:b] = f(t[a:b], group[k[a:b] - first])
        return out

    roots = solve_bracketed(func, *(np.concatenate(parts) for parts in list(zip(*brackets))[:4]),
                            xtol=1e-13, indexed=True)
    return [(roots[a:b], br[4]) for br, a, b in zip(brackets, bounds[:-1], bounds[1:])]


def _brackets(func, coeff, p, q, group):
    """The sign-change brackets of :func:`_cubic_roots`' problem: (lo, hi, f(lo), f(hi), group)."""
    c0, c1, c2, c3 = coeff
    # Critical points: c1 + 2 c2 s + 3 c3 s^2 = 0, split each piece into monotone runs.
    A, B, C = 3 * c3, 2 * c2, c1
    disc = B * B - 4 * A * C
    sq = np.sqrt(np.maximum(disc, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        big = np.abs(A) > 1e-300
        s1 = np.where(big, (-B - sq) / (2 * A), np.where(B != 0, -C / np.where(B != 0, B, 1.0), np.nan))
        s2 = np.where(big, (-B + sq) / (2 * A), np.nan)
    w = q - p
    crit = np.stack([np.where(disc >= 0, s1, np.nan), np.where(disc >= 0, s2, np.nan)])
    # Critical points outside the piece (or none) collapse onto its start: an empty run.
    crit = np.where(np.isfinite(crit) & (crit > 0) & (crit < w), crit, 0.0)
    # Sorted: 0 <= both critical points < w, so only the two need ordering.
    rel = np.stack([np.zeros(p.size), np.minimum(crit[0], crit[1]), np.maximum(crit[0], crit[1]), w])
    pts = rel + p
    groups = np.broadcast_to(group, pts.shape)
    vals = np.broadcast_to(c0, pts.shape).copy()        # f(p) at every point p + 0
    need = rel > 0
    same_end = (group[1:] == group[:-1]) & (pts[-1, :-1] == p[1:])
    vals[-1, :-1][same_end] = c0[1:][same_end]          # f(q) is the next piece's f(p)
    need[-1, :-1] &= ~same_end
    vals[need] = func(pts[need], groups[need])
    lo, hi, flo, fhi = pts[:-1].ravel(), pts[1:].ravel(), vals[:-1].ravel(), vals[1:].ravel()
    sel = (hi > lo) & (np.sign(flo) * np.sign(fhi) < 0)
    return lo[sel], hi[sel], flo[sel], fhi[sel], groups[:-1].ravel()[sel]


#: Kinds of boundary stretch, by code (0: not on the boundary in either zone).
_KINDS = ("", "meshing", "root")


def boundary_stretches(cands, wall, r_low: float, r_high: float, tolerance: float):
    """The theta-stretches of every candidate on the CS boundary in the working zone and in the root zone.

    Returns one list per candidate of [(theta_a, theta_b, kind)] in the candidate's own theta (negative
    thetas compared with the mirrored wall), kind "meshing" (r_low <= R <= r_high) or "root"
    (R > r_high). Every candidate side (theta > 0 and mirrored theta < 0) is handled in the same arrays:
    one solve per condition, one evaluation of all curves per step.
    """
    end = wall.theta_end
    W = wall.curve
    sides = []                  # (candidate index, sign, h, knots)
    for ci, cand in enumerate(cands):
        for sign in (1.0, -1.0):
            lo, hi = (cand.theta_min, cand.theta_max) if sign > 0 else (-cand.theta_max, -cand.theta_min)
            lo, hi = max(lo, 0.0), min(hi, end)
            if hi <= lo:
                continue
            h = cand.radius if sign > 0 else _mirrored(cand.radius)
            knots = np.unique(np.concatenate([[lo, hi], h.x[(h.x > lo) & (h.x < hi)],
                                              W.x[(W.x > lo) & (W.x < hi)]]))
            sides.append((ci, sign, h, knots))
    out = [[] for _ in cands]
    if not sides:
        return out
    curves = HermiteSet([h for _, _, h, _ in sides])
    knots = [kn for *_, kn in sides]
    knot_side = np.concatenate([np.full(kn.size, n) for n, kn in enumerate(knots)])
    piece_side = np.concatenate([np.full(kn.size - 1, n) for n, kn in enumerate(knots)])
    p, q = np.concatenate([kn[:-1] for kn in knots]), np.concatenate([kn[1:] for kn in knots])
    ch = curves.taylor(p, piece_side)
    tol = np.array([tolerance, 0, 0, 0])[:, None]
    # On the wall (R - R_wall + tolerance = 0), and the crossings of the zone's radii r_low and r_high
    # (item i: side i % n against r_low for i < n, else r_high), all in one solve; the crossings count
    # only on the sides found touching the wall.
    n = len(sides)
    member = np.tile(np.arange(n), 2)
    radius = np.repeat([r_low, r_high], n)
    (found, found_side), (zone, zone_item) = _cubic_roots(
        (lambda t, g: curves(t, g) - W(t) + tolerance, ch - W.taylor(p) + tol, p, q, piece_side),
        (lambda t, g: curves(t, member[g]) - radius[g],
         np.concatenate([ch - np.array([r, 0, 0, 0])[:, None] for r in (r_low, r_high)], axis=1),
         np.tile(p, 2), np.tile(q, 2), np.concatenate([piece_side, piece_side + n])))

    def stretches(*cuts):
        """The sides' cuts (sorted, distinct) and the midpoints between neighbouring cuts of one side."""
        cuts, cut_side = _with_cuts(*cuts)
        inner = cut_side[1:] == cut_side[:-1]
        return cuts, cut_side, inner, (0.5 * (cuts[:-1] + cuts[1:]))[inner], cut_side[:-1][inner]

    on_cuts, on_cut_side, _, on_mid, on_mid_side = stretches(np.concatenate(knots), knot_side, found, found_side)
    touching = np.unique(on_mid_side[curves(on_mid, on_mid_side) - W(on_mid) + tolerance >= 0])
    if not touching.size:
        return out
    is_touching = np.zeros(n, dtype=bool)
    is_touching[touching] = True
    keep, zone_keep = is_touching[on_cut_side], is_touching[member[zone_item]]
    cuts, cut_side, inner, mid, mid_side = stretches(on_cuts[keep], on_cut_side[keep], zone[zone_keep],
                                                     member[zone_item[zone_keep]])
    R = curves(mid, mid_side)
    on = R - W(mid) + tolerance >= 0
    kind = np.where(~on | (R < r_low), 0, np.where(R <= r_high, 1, 2))
    left, right = cuts[:-1][inner], cuts[1:][inner]
    # Runs of one kind on one side: each is a stretch.
    new = np.ones(kind.size, dtype=bool)
    new[1:] = (kind[1:] != kind[:-1]) | (mid_side[1:] != mid_side[:-1])
    starts = np.flatnonzero(new)
    stops = np.append(starts[1:], kind.size) - 1
    for j, k in zip(starts.tolist(), stops.tolist()):
        if not kind[j]:
            continue
        ci, sign = sides[mid_side[j]][:2]
        a, b, name = float(left[j]), float(right[k]), _KINDS[kind[j]]
        out[ci].append((a, b, name) if sign > 0 else (-b, -a, name))
    return out


def fold_quarter(lo: float, hi: float) -> tuple[float, float]:
    """A phi range over [-pi/2, pi/2] as seen in the quarter [0, pi/2] (left flank at -phi)."""
    if lo >= 0:
        a, b = lo, hi
    elif hi <= 0:
        a, b = -hi, -lo
    else:
        a, b = 0.0, max(-lo, hi)
    return max(0.0, a), min(math.pi / 2, b)


#: Ranges closer than this (rad) are one: adjacent FS segments meet at a common point, whose phi the
#: two exact solves agree on to ~1e-15 rad (ends are solved to 1e-13 rad, far below 1e-6 deg).
JOIN_GAP = 1e-10


def _union(items):
    """Join (a, b, source) ranges into [(a, b, sorted sources)]."""
    out = []
    for a, b, s in sorted(items):
        if out and a <= out[-1][1] + JOIN_GAP:
            out[-1] = (out[-1][0], max(out[-1][1], b), out[-1][2] | {s})
        else:
            out.append((a, b, {s}))
    return [(a, b, tuple(sorted(s))) for a, b, s in out]


def conjugate_contact(cands, wall, solver: PointSolver, r_low: float, r_high: float,
                      tolerance: float) -> Conjugate:
    """Conjugate contact of every candidate with the CS boundary (see the module doc)."""
    found = [(c, a, b, kind) for c, on in zip(cands, boundary_stretches(cands, wall, r_low, r_high, tolerance))
             for a, b, kind in on]
    stretches = []
    for (c, a, b, kind), phi in zip(found, phi_ranges(solver, [(c, a, b, k == "meshing") for c, a, b, k in found])):
        R = c.radius(np.linspace(a, b, 9))
        stretches.append(Stretch(c.source, (a, b), phi, (float(R.min()), float(R.max())), kind))
    quarter = [(*fold_quarter(*s.phi), s.source, s.kind) for s in stretches]
    mesh = _union([(a, b, s) for a, b, s, k in quarter if k == "meshing" and b >= a])
    smooth = _union([(a, b, s) for a, b, s, k in quarter if k == "meshing" and b >= a and s != CORNER])
    root = _union([(a, b, s) for a, b, s, k in quarter if k == "root" and b >= a])
    start = mesh[-1][1] if mesh else float("nan")
    start_smooth = smooth[-1][1] if smooth else float("nan")
    share = sum(b - a for a, b, _ in mesh) / (math.pi / 2)
    return Conjugate(stretches, mesh, smooth, root, start, start_smooth, share, tolerance)


def corner_wall_distance(cands, wall, r_low: float, r_high: float) -> tuple[float, float]:
    """Smallest radial distance (mm) of the FS tip corner's path below the CS wall in the working zone.

    The distance is R_wall(|theta|) - R_corner(theta) over the corner path's points with R in
    [r_low, r_high]: zero where the corner forms the flank (edge contact), and otherwise how far the
    corner stays from forming it (the edge-contact check's margin). Best sample on every cubic piece,
    then golden-section refinement. Returns (distance, R there); (inf, nan) if the path never enters
    the zone.
    """
    best, best_r = math.inf, math.nan
    for c in cands:
        if c.source != CORNER:
            continue
        for sign in (1.0, -1.0):
            lo, hi = (c.theta_min, c.theta_max) if sign > 0 else (-c.theta_max, -c.theta_min)
            lo, hi = max(lo, 0.0), min(hi, wall.theta_end)
            if hi <= lo:
                continue
            h = c.radius if sign > 0 else _mirrored(c.radius)
            knots = np.unique(np.concatenate([[lo, hi], h.x[(h.x > lo) & (h.x < hi)],
                                              wall.curve.x[(wall.curve.x > lo) & (wall.curve.x < hi)]]))
            t = np.unique(np.concatenate([knots, *(knots[:-1] + f * np.diff(knots) for f in (0.25, 0.5, 0.75))]))

            def gap(x, h=h):
                r = h(x)
                inside = (r >= r_low) & (r <= r_high)
                return np.where(inside, wall.curve(x) - r, np.inf)

            def minus_gap(x, h=h):
                # -gap at one point (the golden-section search's, on floats): the same arithmetic.
                r = h(x)
                return -(wall.curve(x) - r) if r_low <= r <= r_high else -math.inf

            g = gap(t)
            if not np.any(np.isfinite(g)):
                continue
            k = int(np.argmin(g))
            x, v = maximise_bracketed(minus_gap, float(t[max(k - 1, 0)]), float(t[min(k + 1, t.size - 1)]),
                                      xtol=1e-13)
            d, at = (-v, x) if -v < g[k] else (float(g[k]), float(t[k]))
            if d < best:
                best, best_r = max(d, 0.0), float(h(at))
    return best, best_r
