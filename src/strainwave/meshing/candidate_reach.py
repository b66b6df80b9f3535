"""The reach of groups of CS candidate curves, and the nearest-point distance to it (numerics on the
candidates' R(theta) interpolants of meshing/circular_spline.py: no equation of the paper).

A group's reach at a polar angle is its candidates' largest R there
(:func:`~strainwave.meshing.circular_spline.reach`); the double-envelope comparison
(meshing/double_envelope.py) needs it for many groups and angles at once, and the exact distance of
points to it. Every function here gives, element by element, the same values as ``reach`` on each
group alone.
"""

from __future__ import annotations

import numpy as np

from strainwave.meshing.hermite import HermiteSet

#: The zooming search of :func:`nearest_distance`: rounds and samples per round.
NEAREST_ROUNDS, NEAREST_POINTS = 6, 17

#: Largest half-width (rad) of the first window of :func:`nearest_distance` for which the chord is
#: taken from its series (:func:`squared_chord`); the examples' reach 0.018 (the S-tooth's E_D).
SERIES_SPREAD = 0.035


def squared_chord(angle, series: bool) -> np.ndarray:
    """(2 sin(angle / 2))^2, the squared chord of a unit circle over ``angle`` (rad): with ``series``
    by its Taylor series to the angle^8 term (for |angle| <= 0.045 the next term, angle^10 / 1814400,
    is below 1e-17 relative), else by the sine."""
    if not series:
        half = np.sin(0.5 * angle)
        return 4.0 * half * half
    q = angle * angle
    return q * (1.0 - q / 12.0 * (1.0 - q / 30.0 * (1.0 - q / 56.0)))


class CandidateGroups:
    """Groups (lists) of candidates, each group's reach evaluated for many polar angles in one call.

    ``reach(theta, group)`` is :func:`~strainwave.meshing.circular_spline.reach` of
    ``groups[group[i]]`` at ``theta[i]`` for every i: the same largest R (the same Hermite arithmetic,
    through one :class:`HermiteSet`) and the same winner (the first of the group's largest), as an
    index into ``members``.
    """

    def __init__(self, groups):
        index, self.members = {}, []
        for g in groups:
            for c in g:
                if id(c) not in index:
                    index[id(c)] = len(self.members)
                    self.members.append(c)
        self.curves = HermiteSet([c.radius for c in self.members])
        # A sentinel member (defined nowhere) pads the shorter groups.
        self._t_min = np.array([c.theta_min for c in self.members] + [np.inf])
        self._t_max = np.array([c.theta_max for c in self.members] + [-np.inf])
        slots = np.full((max(1, max(len(g) for g in groups)), len(groups)), len(self.members))
        for k, g in enumerate(groups):
            slots[:len(g), k] = [index[id(c)] for c in g]
        self._slots = slots
        self._index = index

    def index_of(self, cand) -> int:
        return self._index[id(cand)]

    def pairs(self, group, lo=None, hi=None) -> tuple[np.ndarray, np.ndarray]:
        """(row, member) pairs, row by row in group order: each row's group members, or with ``lo``,
        ``hi`` only those defined somewhere in [lo, hi] (then at least the first, so that every row
        has a pair)."""
        ids = self._slots.take(group, axis=1).T
        keep = ids < len(self.members)
        if lo is not None:
            keep &= (self._t_max.take(ids) >= lo[:, None]) & (self._t_min.take(ids) <= hi[:, None])
            keep[:, 0] |= ~keep.any(axis=1)
        row, slot = np.nonzero(keep)
        return row, ids[row, slot]

    def values(self, rows, pair_row, member) -> np.ndarray:
        """R of each pair's member at its row of angles ``rows`` (n, m; rows increasing): (pairs, m),
        -inf outside the member's angles. A pair whose row lies within one interval of its member's
        cubic (the common case for the narrow rows of :func:`nearest_distance`) is evaluated on that
        interval's coefficients, gathered once."""
        t = rows.take(pair_row, axis=0)
        first, last = t[:, 0], t[:, -1]
        t_min, t_max = self._t_min.take(member), self._t_max.take(member)
        k = self.curves.interval(first, member)
        whole = (first >= t_min) & (last <= t_max)
        if rows.shape[1] > 1:
            whole &= k == self.curves.interval(last, member)
        if whole.all():
            return self.curves.evaluate(k[:, None], t)
        value = np.full(t.shape, -np.inf)
        value[whole] = self.curves.evaluate(k[whole, None], t[whole])
        part = ~whole & (last >= t_min) & (first <= t_max)
        if part.any():
            tp = t[part]
            m = np.broadcast_to(member[part, None], tp.shape)
            inside = (tp >= self._t_min.take(m)) & (tp <= self._t_max.take(m))
            v = np.full(tp.shape, -np.inf)
            v[inside] = self.curves(tp[inside], m[inside])
            value[part] = v
        return value

    def reach(self, theta, group) -> tuple[np.ndarray, np.ndarray]:
        """(largest R, index of the member giving it: the first of the largest, as reach's argmax picks)
        at each theta over its group (``group`` one per theta); -inf where none."""
        row, member = self.pairs(group)
        value = self.values(theta[:, None], row, member)[:, 0]
        starts = np.flatnonzero(np.diff(row, prepend=-1))
        best = np.maximum.reduceat(value, starts)
        first = np.minimum.reduceat(np.where(value == best.take(row), np.arange(row.size), row.size), starts)
        return best, member.take(first)


def nearest_distance(radius, theta, groups: CandidateGroups, group, first_order, enough=None) -> np.ndarray:
    """Distance (mm) from each polar point (``radius``, ``theta``) to the outer curve of its group of
    candidates (their largest R at each polar angle, :meth:`CandidateGroups.reach`).

    The nearest point lies no further than the point on the same ray, so within an angle of about
    ``first_order`` (an estimate of the distance, mm) over R either side: that window is searched by
    NEAREST_ROUNDS rounds of NEAREST_POINTS samples, each zooming 8-fold on the best (to 4e-6 of the
    window: a micrometre gap is then exact to ~1e-17 mm where the curve is smooth and to its slope
    times 4e-12 mm on a kink). With ``enough``, a point whose distance is found at or below enough[i]
    stops there: its result is then only a bound, at or below enough[i] (the zoom's value never rises).

    The distance from (rho, theta) to (R, t) is sqrt((rho - R)^2 + rho R c^2), c the unit chord over
    t - theta (:func:`squared_chord`): no cancellation of the two points' ~50 mm coordinates, and no
    sine or cosine where every window is narrow (the search's windows stay within 8/7 of the first).
    """
    radius, theta = np.asarray(radius, float), np.asarray(theta, float)
    spread = 2.0 * np.maximum(np.asarray(first_order, float), 1e-9) / radius + 1e-12
    lo, hi = theta - spread, theta + spread
    series = float(spread.max(initial=0.0)) <= SERIES_SPREAD
    steps = np.linspace(0.0, 1.0, NEAREST_POINTS)
    best = np.full(theta.shape, np.inf)
    rows = going = np.arange(theta.size)
    # Every window of the zoom lies within the first widened by 1/14 of its width either side: the
    # members defined nowhere there never reach a sample.
    pair_row, member = groups.pairs(group, lo - (hi - lo) / 8, hi + (hi - lo) / 8)
    starts = np.flatnonzero(np.diff(pair_row, prepend=-1)) if pair_row.size > theta.size else None
    for _ in range(NEAREST_ROUNDS):
        width = hi - lo
        t = lo[:, None] + width[:, None] * steps
        r = groups.values(t, pair_row, member)
        if starts is not None:
            r = np.maximum.reduceat(r, starts, axis=0)
        radial = radius[:, None] - r
        with np.errstate(invalid="ignore"):             # R = -inf where no candidate reaches: inf below
            d = np.sqrt(radial * radial + radius[:, None] * r * squared_chord(t - theta[:, None], series))
        d[~np.isfinite(r)] = np.inf
        i = np.argmin(d, axis=1)
        best[going] = np.minimum(best[going], d[rows, i])
        h, at = width / (NEAREST_POINTS - 1), t[rows, i]
        lo, hi = at - h, at + h
        if enough is not None:
            go = best[going] > enough[going]
            if not go.all():
                going, lo, hi, radius, theta = going[go], lo[go], hi[go], radius[go], theta[go]
                if not going.size:
                    break
                pairs = go[pair_row]
                pair_row, member = (np.cumsum(go) - 1)[pair_row[pairs]], member[pairs]
                rows = np.arange(going.size)
                starts = np.flatnonzero(np.diff(pair_row, prepend=-1)) if pair_row.size > going.size else None
    return best


def sorted_reach(cands, theta) -> np.ndarray:
    """The largest R of ``cands`` at increasing angles ``theta`` (-inf where none), as
    :func:`~strainwave.meshing.circular_spline.reach` gives it: each candidate on its stretch of theta."""
    best = np.full(theta.shape, -np.inf)
    for c in cands:
        i, j = theta.searchsorted(c.theta_min, "left"), theta.searchsorted(c.theta_max, "right")
        if j > i:
            np.maximum(best[i:j], c.radius(theta[i:j]), out=best[i:j])
    return best
