"""The double-envelope gap figures are nearest-point distances between E_A and E_D (meshing/double_envelope.py),
checked against a brute force: both envelopes as polylines of 150,000 points each, every point's
distance to the other polyline's segments (a KD tree finds the nearest vertex)."""

import numpy as np
import pytest

from strainwave.design.files import paper_example
from strainwave.design.pipeline import evaluate
from strainwave.meshing.double_envelope import DEDENDUM_SOURCES, SMOOTH_ADDENDUM_SOURCES, envelope_gap
from strainwave.meshing.circular_spline import candidates, reach

EV = evaluate(paper_example(), sensitivity=False)
CANDS = candidates(EV.branches)
DRIVE = EV.design.drive


def _polyline(cands, theta):
    r, _ = reach(cands, theta)
    ok = np.isfinite(r)
    return np.stack([r[ok] * np.sin(theta[ok]), r[ok] * np.cos(theta[ok])], 1), theta[ok], r[ok]


def _distance(points, line):
    from scipy.spatial import cKDTree
    _, i = cKDTree(line).query(points)
    best = np.full(len(points), np.inf)
    for j in (i - 1, i):
        j = np.clip(j, 0, len(line) - 2)
        a, b = line[j], line[j + 1]
        t = np.clip(np.einsum("ij,ij->i", points - a, b - a) / np.einsum("ij,ij->i", b - a, b - a), 0, 1)
        best = np.minimum(best, np.linalg.norm(points - (a + t[:, None] * (b - a)), axis=1))
    return best


def brute_force_outside(cand_from, cand_to):
    """Largest signed distance of the points of ``cand_from``'s envelope outside ``cand_to``'s, over the
    polar angles where both exist and the outer one lies in [r_aG, r_G]; and its radius."""
    lo = max(0.0, min(c.theta_min for c in cand_from + cand_to))
    theta = np.linspace(lo, max(c.theta_max for c in cand_from + cand_to), 150_001)
    P, tp, rp = _polyline(cand_from, theta)
    Q, tq, rq = _polyline(cand_to, theta)
    sel = (tp >= tq.min()) & (tp <= tq.max())
    P, tp, rp = P[sel], tp[sel], rp[sel]
    r_other = np.interp(tp, tq, rq)
    outer = np.maximum(rp, r_other)
    zone = (outer >= DRIVE.cs_tip_radius) & (outer <= DRIVE.cs_pitch_radius)
    d = _distance(P[zone], Q)
    signed = np.where(rp[zone] > r_other[zone], d, -d)
    k = int(np.argmax(signed))
    return signed[k], outer[zone][k]


def test_gap_figures_are_nearest_point_distances():
    ea = [c for c in CANDS if c.source in SMOOTH_ADDENDUM_SOURCES]
    ed = [c for c in CANDS if c.source in DEDENDUM_SOURCES]
    g = envelope_gap(CANDS, DRIVE.cs_tip_radius, DRIVE.cs_pitch_radius, 401, SMOOTH_ADDENDUM_SOURCES)
    a_out, a_r = brute_force_outside(ea, ed)
    d_out, d_r = brute_force_outside(ed, ea)
    # The brute force's polyline (9 nm between points) reads within 1 nm of the exact distance.
    assert g.addendum_outside == pytest.approx(a_out, abs=1e-6) and g.addendum_outside_radius == pytest.approx(a_r, abs=1e-4)
    assert g.dedendum_outside == pytest.approx(d_out, abs=1e-6) and g.dedendum_outside_radius == pytest.approx(d_r, abs=1e-4)
    # E_D outside E_A measured from E_D's points: 1.308 um; the former ray-wise estimate with E_D's normal
    # gave 1.082 um there, 0.23 um short.
    assert g.dedendum_outside == pytest.approx(1.3083e-3, abs=2e-7)
    assert EV.figures["gap_dedendum_outside_mm"] == pytest.approx(g.dedendum_outside, abs=1e-12)


@pytest.mark.parametrize("nudge", [-1e-14, 1e-14])
def test_an_extreme_on_the_zone_edge_does_not_depend_on_rounding(monkeypatch, nudge):
    """The example's gap with the tip corner peaks on r_aG itself: the sample placed there (the solved
    crossing of the edge) must count as inside whichever side of r_aG it rounds to."""
    from strainwave.meshing import double_envelope
    gap = envelope_gap(CANDS, DRIVE.cs_tip_radius, DRIVE.cs_pitch_radius)
    assert gap.addendum_outside_radius == pytest.approx(DRIVE.cs_tip_radius, abs=1e-9)
    solved = double_envelope._crossings
    monkeypatch.setattr(double_envelope, "_crossings", lambda *a: [x + nudge for x in solved(*a)])
    nudged = envelope_gap(CANDS, DRIVE.cs_tip_radius, DRIVE.cs_pitch_radius)
    assert nudged.addendum_outside == pytest.approx(gap.addendum_outside, abs=1e-12)
    assert nudged.dedendum_outside == pytest.approx(gap.dedendum_outside, abs=1e-12)


def test_grouped_reach_is_reach_bit_for_bit():
    """The batched comparison evaluates every group's reach in one call, rows of nearby angles on one
    interval's cubic: the values and winners must be reach()'s own, across knots, branch ends and
    candidates' overlaps (rows that straddle them included)."""
    from strainwave.meshing.candidate_reach import CandidateGroups, sorted_reach
    from strainwave.meshing.double_envelope import ADDENDUM_SOURCES
    groups = [[c for c in CANDS if c.source in s] for s in (ADDENDUM_SOURCES, DEDENDUM_SOURCES)]
    groups.append(CANDS)
    grouped = CandidateGroups(groups)
    rng = np.random.default_rng(5)
    lo, hi = min(c.theta_min for c in CANDS), max(c.theta_max for c in CANDS)
    starts = np.concatenate([rng.uniform(lo, hi, 300), [c.theta_max - 1e-7 for c in CANDS],
                             [x - 1e-9 for c in CANDS for x in c.radius.x[::40]]])
    rows = starts[:, None] + np.linspace(0.0, 1.0, 17) * rng.choice([1e-9, 1e-6, 1e-4], starts.size)[:, None]
    for g, cands in enumerate(groups):
        which = np.full(starts.size, g)
        ref, ref_w = reach(cands, rows.ravel())
        r, w = grouped.reach(rows.ravel(), np.repeat(which, 17))
        np.testing.assert_array_equal(r, ref)
        found = np.isfinite(ref)
        assert all(grouped.members[a] is cands[b] for a, b, f in zip(w, ref_w, found) if f)
        # Rows evaluated pair by pair (the nearest-point search), pruned to the members near each row.
        row, member = grouped.pairs(which, rows[:, 0] - 1e-4, rows[:, -1] + 1e-4)
        by_row = np.maximum.reduceat(grouped.values(rows, row, member), np.flatnonzero(np.diff(row, prepend=-1)))
        np.testing.assert_array_equal(by_row.ravel(), ref)
        # Along increasing angles, each candidate on its stretch (the coarse zone grid).
        line = np.sort(rows.ravel())
        np.testing.assert_array_equal(sorted_reach(cands, line), reach(cands, line)[0])


def _ea_over_ed():
    """The example's E_A points on 200 rays near the gap's extreme, the E_A / E_D groups and the
    first-order distances: (radius, theta, groups, first_order), nearest_distance's inputs."""
    from strainwave.meshing.candidate_reach import CandidateGroups
    ea = [c for c in CANDS if c.source in SMOOTH_ADDENDUM_SOURCES]
    ed = [c for c in CANDS if c.source in DEDENDUM_SOURCES]
    theta = np.linspace(0.0066, 0.0080, 200)
    radius = reach(ea, theta)[0]
    return radius, theta, CandidateGroups([ea, ed]), np.abs(radius - reach(ed, theta)[0])


def test_nearest_distance_with_enough_is_exact_above_it():
    """The second zoom stage only needs the points that can beat the first stage's best: a point stops
    zooming once its distance is at or below ``enough``; above it the distance must be the full one."""
    from strainwave.meshing.candidate_reach import nearest_distance
    radius, theta, groups, first_order = _ea_over_ed()
    full = nearest_distance(radius, theta, groups, np.ones(theta.size, int), first_order)
    enough = np.quantile(full, 0.6) + np.zeros(theta.size)
    cut = nearest_distance(radius, theta, groups, np.ones(theta.size, int), first_order, enough)
    above = full > enough
    assert 40 < above.sum() < 160
    np.testing.assert_array_equal(cut[above], full[above])
    assert np.all(cut[~above] <= enough[~above]) and np.all(cut[~above] >= full[~above])


def test_nearest_distance_by_the_chord_series_is_the_sines(monkeypatch):
    """nearest_distance takes the chord over a narrow window from its series: the same distances as
    by the sine (its other branch, for wide windows) to rounding, and the series to 1e-16 relative of
    the sine's over the widest angle it is used for."""
    from strainwave.meshing import candidate_reach
    from strainwave.meshing.candidate_reach import nearest_distance, squared_chord
    angle = np.linspace(-0.045, 0.045, 2001)
    np.testing.assert_allclose(squared_chord(angle, True), squared_chord(angle, False), rtol=1e-15, atol=0)
    radius, theta, groups, first_order = _ea_over_ed()
    # The series branch is the one taken: the first windows are within SERIES_SPREAD.
    assert (2 * np.maximum(first_order, 1e-9) / radius + 1e-12).max() <= candidate_reach.SERIES_SPREAD
    series = nearest_distance(radius, theta, groups, np.ones(theta.size, int), first_order)
    monkeypatch.setattr(candidate_reach, "SERIES_SPREAD", -1.0)
    sine = nearest_distance(radius, theta, groups, np.ones(theta.size, int), first_order)
    assert np.all(series > 0)
    np.testing.assert_allclose(series, sine, rtol=0, atol=1e-15)
