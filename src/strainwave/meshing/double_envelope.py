"""The double envelopes compared: E_A (the CS addendum enveloped by the FS addendum, optionally with its
tip corner's path) against E_D (enveloped by the FS dedendum) on the CS addendum zone.

The paper's criterion (c): E_A contains E_D, and the largest gap between them is within a limit
(docs/readings.md, "E_A and E_D", misprint 5). Both envelopes are those of the half of the motion in
which the flank meshes (:func:`meshing_half`: phi > 0 on a CS, phi < 0 on a dynamic spline). Each gap
figure is the largest signed nearest-point distance from the points of one envelope to the other
(docs/figures.md, "The double envelopes"); the envelopes are the candidates' R(theta) interpolants of
meshing/circular_spline.py (no equation of their own here: distances, extremes and zone crossings
only).

:func:`envelope_gaps` compares several candidate sets at once (the base design's smooth and tip-corner
comparisons; the sensitivity runs' eight): every stage evaluates all of them in one vectorised call,
with the same arithmetic, element by element, as one comparison alone (the grouped reach and the
nearest-point search are in meshing/candidate_reach.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from strainwave.meshing.candidate_reach import CandidateGroups, nearest_distance, sorted_reach
from strainwave.meshing.roots import solve_bracketed

SMOOTH_ADDENDUM_SOURCES = ("FS addendum",)
ADDENDUM_SOURCES = SMOOTH_ADDENDUM_SOURCES + ("FS tip corner",)
DEDENDUM_SOURCES = ("FS dedendum",)

#: The two extremes a comparison can measure: E_A outside E_D (+1) and E_D outside E_A (-1).
BOTH_SIDES = (1, -1)


@dataclass(frozen=True)
class EnvelopeGap:
    """Signed normal distances between E_A and E_D on the CS addendum zone (mm, R in mm).

    An extreme that was not asked for (``sides`` of :func:`envelope_gaps`) is NaN.
    """

    addendum_outside: float        # largest distance of E_A outside E_D (>= 0)
    addendum_outside_radius: float
    dedendum_outside: float        # largest distance of E_D outside E_A (>= 0): 0 when E_A contains E_D
    dedendum_outside_radius: float
    radius_range: tuple            # R range (mm) over which both envelopes exist in the zone
    theta: np.ndarray              # sample polar angles (rad)
    radius_a: np.ndarray
    radius_d: np.ndarray
    distance: np.ndarray           # signed normal distance E_A - E_D at each theta (mm)


def _no_gap() -> EnvelopeGap:
    nan, e = float("nan"), np.empty(0)
    return EnvelopeGap(nan, nan, nan, nan, (nan, nan), e, e, e, e)


#: Rounding slack (mm) of the gap zone's edges: the samples placed on an edge (the envelopes' solved
#: crossings of r_aG and r_G) lie on it only to rounding, and must count as inside whichever side it
#: rounds to, or the extreme that sits on the edge moves to the next sample.
ZONE_SLACK = 1e-9

def _crossings(groups: CandidateGroups, jobs, radii) -> list[np.ndarray]:
    """Polar angles (rad) at which candidates' R(theta) cross each of ``radii`` (mm): for each job
    (member indices, t_lo, t_hi) one array, the crossings in [t_lo, t_hi] of its members.

    Each knot interval where R - r changes sign is one bracket; the brackets of every job are solved
    at once by the safeguarded bracketed solver (converged or ConvergenceError), each on its
    interval's cubic (the solver's points lie inside the bracket).
    """
    used = sorted({m for ids, _, _ in jobs for m in ids})
    knots, values = [], []
    for m in used:
        h = groups.members[m].radius
        knots.append(h.x)
        values.append(np.append(h.c[0], h(h.x[-1])))                 # values at the knots
    member = np.repeat(used, [t.size - 1 for t in knots])
    interval = groups.curves.interval(np.concatenate([t[:-1] for t in knots]), member)
    t0, t1 = np.concatenate([t[:-1] for t in knots]), np.concatenate([t[1:] for t in knots])
    R0, R1 = np.concatenate([v[:-1] for v in values]), np.concatenate([v[1:] for v in values])
    in_job = np.zeros((len(jobs), len(groups.members) + 1), dtype=bool)
    for p, (ids, _, _) in enumerate(jobs):
        in_job[p, ids] = True
    t_lo = np.array([lo for _, lo, _ in jobs])[:, None]
    t_hi = np.array([hi for _, _, hi in jobs])[:, None]
    near = in_job[:, member] & (t1 >= t_lo) & (t0 <= t_hi)                 # (job, interval)
    cross = np.stack([near & (np.sign(R1 - r) != np.sign(R0 - r)) for r in radii], axis=1)  # (job, radius, interval)
    level, k = np.nonzero(cross.any(axis=0))
    r = np.asarray(radii, float)[level]
    x = solve_bracketed(lambda th, i: groups.curves.evaluate(interval[k[i]], th) - r[i],
                        t0[k], t1[k], R0[k] - r, R1[k] - r, indexed=True)
    return [x[cross[p, level, k]] for p in range(len(jobs))]


def _split(values, sizes):
    return np.split(values, np.cumsum(sizes)[:-1])


@dataclass(frozen=True)
class ZoneSamples:
    """One comparison's first-order samples on its zone (:func:`zone_samples`): E_A's candidates,
    E_D's, the extremes to measure, and the sample angles with both envelopes' R and the signed
    distance there (:class:`EnvelopeGap`'s arrays)."""

    cand_a: list
    cand_d: list
    sides: tuple
    theta: np.ndarray
    radius_a: np.ndarray
    radius_d: np.ndarray
    distance: np.ndarray


class _Envelopes:
    """E_A and E_D of several comparisons (job k: ``pairs[k]`` = (E_A's candidates, E_D's)) on the
    zone [r_low, r_high]."""

    def __init__(self, pairs, r_low: float, r_high: float):
        self.groups = CandidateGroups([a for a, _ in pairs] + [d for _, d in pairs])
        self.group_a, self.group_d = np.arange(len(pairs)), len(pairs) + np.arange(len(pairs))
        self.r_low, self.r_high = r_low, r_high

    def signed(self, theta, job):
        """(R of E_A, R of E_D, signed normal distance E_A - E_D: NaN where the outer of the two is
        outside the zone) at polar angles ``theta``, each in its job's envelopes. The distance is the
        radial difference times the radial component of E_D's unit normal (first order)."""
        r, w = self.groups.reach(np.concatenate([theta, theta]),
                                 np.concatenate([self.group_a[job], self.group_d[job]]))
        r_a, r_d, w_d = r[:theta.size], r[theta.size:], w[theta.size:]
        slope = self.groups.curves(theta, w_d, 1)
        both = np.isfinite(r_a) & np.isfinite(r_d)          # -inf where an envelope does not reach
        outer = np.maximum(r_a, r_d)
        both[both] &= (outer[both] >= self.r_low - ZONE_SLACK) & (outer[both] <= self.r_high + ZONE_SLACK)
        dist = np.full(theta.shape, np.nan)
        dist[both] = (r_a[both] - r_d[both]) * r_d[both] / np.sqrt(r_d[both] ** 2 + slope[both] ** 2)
        return r_a, r_d, dist


def meshing_half(cands) -> list:
    """``cands`` without the smooth FS addendum's and dedendum's branches generated wholly in the half
    of the motion in which the flank does not mesh.

    The right flank forms its wall in one half of the motion: phi > 0 on the examples' CS, phi < 0 on a
    pancake drive's dynamic spline (design.pancake), and on a CS whose flank meshes next to the major
    axis phi < 0 too (about one random design in ten: phi -7.1..-3.3 deg on the one in
    tests/test_pancake_naming.py), so the mating spline does not say which. In the other half it is
    withdrawn from that wall and its envelopes lie deep inside the swept space (on the example's DS the
    FS addendum's reach 46.77 mm and the dedendum's 46.52 mm, both below its tip circle r_aG = 46.872
    mm): as E_A or E_D they would measure the distance between the two halves of the motion (it read
    0.66 mm), not a double envelope. The meshing half is the one whose branches reach the larger R, each
    half judged on the branches wholly in it: branches through phi = 0 (near the major axis, where both
    halves form the space's root) are kept, and so is the tip corner's path (the FS tip's one path,
    whose points in the other half lie about the space's axis, not on the compared rays). A flank with
    smooth branches in one half only (the CS of every example) keeps them all.
    """
    smooth = SMOOTH_ADDENDUM_SOURCES + DEDENDUM_SOURCES
    positive = [c for c in cands if c.source in smooth and c.phi.min() > 0]
    negative = [c for c in cands if c.source in smooth and c.phi.max() < 0]
    if not (positive and negative):
        return list(cands)

    def deepest(half):
        return max(float(c.radius(c.theta).max()) for c in half)

    withdrawn = {id(c) for c in (negative if deepest(positive) > deepest(negative) else positive)}
    return [c for c in cands if id(c) not in withdrawn]


def zone_samples(jobs, r_low: float, r_high: float, count: int = 801) -> list:
    """The first stage of :func:`envelope_gaps`: for each job (cands, addendum_sources, sides), its
    :class:`ZoneSamples`, or None where E_A or E_D is missing or never in the zone. E_A and E_D are
    taken from the half of the motion in which the flank meshes (:func:`meshing_half`)."""
    out = [None] * len(jobs)
    live = []
    for i, (cands, sources, sides) in enumerate(jobs):
        compared = meshing_half([c for c in cands if c.source in (*sources, *DEDENDUM_SOURCES)])
        cand_a = [c for c in compared if c.source in sources]
        cand_d = [c for c in compared if c.source in DEDENDUM_SOURCES]
        if cand_a and cand_d:
            live.append((i, cand_a, cand_d, tuple(sides)))
    if not live:
        return out
    envelopes = _Envelopes([(a, d) for _, a, d, _ in live], r_low, r_high)
    groups = envelopes.groups
    # Where the outer envelope lies in the zone, on a coarse grid over all the candidates' angles.
    coarse = np.stack([np.linspace(max(0.0, min(c.theta_min for c in a + d)), max(c.theta_max for c in a + d),
                                   count * 4) for _, a, d, _ in live])
    ra = np.stack([sorted_reach(a, grid) for (_, a, _, _), grid in zip(live, coarse)])
    rd = np.stack([sorted_reach(d, grid) for (_, _, d, _), grid in zip(live, coarse)])
    outer = np.maximum(ra, rd)
    zone = np.isfinite(ra) & np.isfinite(rd) & (outer >= r_low) & (outer <= r_high)
    # Resample each zone, with every candidate's ends in it (an extreme often sits at a branch end) and
    # the candidates' exact crossings of the zone's edges. The coarse zone is widened by one step and
    # clipped again on the fine samples.
    kept, windows = [], []
    for k, (_, a, d, _) in enumerate(live):
        if zone[k].any():
            step = coarse[k, 1] - coarse[k, 0]
            kept.append(k)
            windows.append(([groups.index_of(c) for c in a + d], coarse[k][zone[k]].min() - step,
                            coarse[k][zone[k]].max() + step))
    if not kept:
        return out
    crossings = _crossings(groups, windows, (r_low, r_high))
    fine = []
    for k, (_, t_lo, t_hi), cross in zip(kept, windows, crossings):
        _, a, d, _ = live[k]
        ends = np.concatenate([[e for c in a + d for e in (c.theta_min, c.theta_max)], cross])
        fine.append(np.unique(np.concatenate([np.linspace(t_lo, t_hi, count), ends[(ends >= t_lo) & (ends <= t_hi)]])))
    theta = np.concatenate(fine)
    job = np.repeat(kept, [f.size for f in fine])
    ra, rd, dist = envelopes.signed(theta, job)
    ok = np.isfinite(dist)
    theta, job, ra, rd, dist = theta[ok], job[ok], ra[ok], rd[ok], dist[ok]
    sizes = np.diff(np.searchsorted(job, np.append(kept, len(live))))
    for k, arrays in zip(kept, zip(*(_split(v, sizes) for v in (theta, ra, rd, dist)))):
        i, a, d, sides = live[k]
        out[i] = ZoneSamples(a, d, sides, *arrays)
    return out


def gap_extremes(samples, r_low: float, r_high: float) -> list[EnvelopeGap]:
    """The second stage of :func:`envelope_gaps`, for any number of :func:`zone_samples` results put
    together (one call measures all their extremes): one :class:`EnvelopeGap` each (NaN for None)."""
    out = [_no_gap() for _ in samples]
    live = [(i, z) for i, z in enumerate(samples) if z is not None]
    if not live:
        return out
    envelopes = _Envelopes([(z.cand_a, z.cand_d) for _, z in live], r_low, r_high)

    def measured(items, beat=None):
        """For each (job, sign, angles): (angles where both envelopes are in the zone, signed exact
        distances there, outer R): each point of the envelope measured (E_A for sign +1, E_D for -1)
        gets its exact nearest-point distance to the other (:func:`nearest_distance`), signed by which
        lies further out along its ray. With ``beat`` (one value per item), a point's distance is exact
        only where it exceeds the item's value; elsewhere it is some value at or below it."""
        if not items:
            return []
        th = np.concatenate([x for _, _, x in items])
        jb = np.repeat([k for k, _, _ in items], [x.size for _, _, x in items])
        sg = np.repeat([s for _, s, _ in items], [x.size for _, _, x in items])
        r_a, r_d, d = envelopes.signed(th, jb)
        ok = np.isfinite(d)
        th, jb, sg, r_a, r_d, d = th[ok], jb[ok], sg[ok], r_a[ok], r_d[ok], d[ok]
        outside = sg * d >= 0
        enough = None
        if beat is not None:
            # A point inside the other envelope has a value <= 0: it cannot beat a value >= 0.
            floor = np.repeat(beat, [x.size for _, _, x in items])[ok]
            enough = np.where(outside, floor, np.where(floor >= 0, np.inf, -np.inf))
        exact = nearest_distance(np.where(sg > 0, r_a, r_d), th, envelopes.groups,
                                 np.where(sg > 0, envelopes.group_d[jb], envelopes.group_a[jb]), np.abs(d), enough)
        value = np.where(outside, exact, -exact)
        kept_before = np.concatenate([[0], np.cumsum(ok)])[np.cumsum([0] + [x.size for _, _, x in items])]
        counts = np.diff(kept_before)
        return list(zip(*(_split(v, counts) for v in (th, value, np.maximum(r_a, r_d)))))

    # Each extreme: the best first-order sample, then a 32-fold resample between its neighbours and a
    # 16-fold one between the best resample's neighbours (the 256-fold resample of the grid step, in two
    # stages: the exact distance is the costly part). The extreme may sit on a kink of E_A or E_D (where
    # their winning branch changes), so no smoothness is assumed.
    extremes = []
    for k, (_, z) in enumerate(live):
        t = z.theta
        for sign in z.sides:
            i = int(np.argmax(sign * z.distance))
            lo, hi = t[max(i - 1, 0)], t[min(i + 1, len(t) - 1)]
            extremes.append((k, sign, np.unique(np.concatenate([np.linspace(lo, hi, 33), t[max(i - 1, 0):i + 2]]))))
    first = measured(extremes)
    found, finer, beat = {}, [], []
    for (k, sign, _), (local, value, _) in zip(extremes, first):
        if local.size:
            j = int(np.argmax(value))
            finer.append((k, sign, np.linspace(local[max(j - 1, 0)], local[min(j + 1, local.size - 1)], 33)))
            beat.append(value[j])
        else:
            found[k, sign] = (0.0, float("nan"))
    # Only a resample point beyond the first stage's best can change the extreme.
    second = iter(measured(finer, np.array(beat)))
    for (k, sign, _), (local, value, r_loc) in zip(extremes, first):
        if not local.size:
            continue
        j = int(np.argmax(value))
        fine_t, fine_value, fine_r = next(second)
        if fine_t.size and fine_value.max() > value[j]:
            i = int(np.argmax(fine_value))
            found[k, sign] = (max(0.0, float(fine_value[i])), float(fine_r[i]))
        else:
            found[k, sign] = (max(0.0, float(value[j])), float(r_loc[j]))
    nan = (float("nan"), float("nan"))
    for k, (i, z) in enumerate(live):
        rr = np.concatenate([z.radius_a, z.radius_d])
        out[i] = EnvelopeGap(*found.get((k, 1), nan), *found.get((k, -1), nan),
                             (float(rr.min()), float(rr.max())), z.theta, z.radius_a, z.radius_d, z.distance)
    return out


def envelope_gaps(jobs, r_low: float, r_high: float, count: int = 801) -> list[EnvelopeGap]:
    """:func:`envelope_gap` of several comparisons at once, one :class:`EnvelopeGap` each: ``jobs`` are
    (cands, addendum_sources, sides), ``sides`` the extremes to measure (BOTH_SIDES, or (1,) for E_A
    outside E_D alone). Every stage runs on all of them in one vectorised call: :func:`zone_samples`,
    then :func:`gap_extremes`.
    """
    return gap_extremes(zone_samples(jobs, r_low, r_high, count), r_low, r_high)


def envelope_gap(cands, r_low: float, r_high: float, count: int = 801,
                 addendum_sources=ADDENDUM_SOURCES) -> EnvelopeGap:
    """Compare E_A (the FS addendum's envelope; with ``addendum_sources`` = ADDENDUM_SOURCES also its
    tip corner's path) with E_D (FS dedendum) for R in [r_low, r_high].

    Rays are compared where the outer of the two envelopes (the CS profile there) lies in the zone
    [r_low, r_high], the CS addendum from r_aG to r_G; the inner one may lie below r_aG, and how far
    is then the gap. The radius reported with each extreme is the outer envelope's
    (docs/readings.md, "E_A and E_D"). "Outside" means further into the CS material (larger R along
    the ray). The samples' distance (``distance``) is the radial difference times the radial component
    of E_D's unit normal (first order); each extreme is then the exact nearest-point distance from the
    envelope measured to the other, on a fine local resample of the interpolants.
    """
    return envelope_gaps([(cands, addendum_sources, BOTH_SIDES)], r_low, r_high, count)[0]
