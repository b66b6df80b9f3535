"""The as-built closing table against a brute-force solve on the exact FS outline, section by section.

The table (asbuilt.turn.solve_table: secant steps and the bracketed search of asbuilt.solver on the
sampled, parabola-sharpened clearance, then the polish on the exact outline) is checked position by
position against a route that shares none of that search. A flank's clearance is the smallest of
meshing.contact.solid_clearance over the exact FS outline: its segments, points 1 um apart between
every two adjacent torque-carrying samples (Table.carrying_plus, the solver's radial rule, taken as
given), the two best local minima refined by golden-section search to ~4e-12 mm. Its closing is the
sign change nearest the ideal position on the side the flank closes (ahead where it is open there,
behind where it overlaps), stepped by |clearance| / LIP (no outline point reaches the CS, nor the
deepest leaves it, before the output turns that far: LIP bounds how fast the clearance falls, below)
and bisected to XTOL. The closings do not move with the outline's spacing, the minima kept or LIP:
0.25 um, five minima and 4 LIP gave the same within 9.4e-14 rad on every section, the same closings
open, radial and at the CS tip corner.

On the S-tooth as a cup with a 2 um short cam (tests/s_tooth.py) every screened position of the rear
section (z = 40 mm, w_0 8/9 of the main's: 162) and of the main section (171) closes with a
torque-carrying lever (40-45.6 mm/rad), 141 and 56 of them where the CS tip corner meets the FS flank;
on the front section (z = 50 mm, the teeth deeper) 104 of 180, some behind the ideal position. The
right flank is solved; the left, by the drive's symmetry, is checked as its mirror image.
"""

import math

import numpy as np
import pytest

from strainwave.asbuilt.analysis import SCREEN_MM, _gear, solved_turn
from strainwave.asbuilt.coning import section_positions
from strainwave.asbuilt.modify import modified_pair
from strainwave.asbuilt.pose import tooth_state
from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION, _screened, table_index
from strainwave.design.pipeline import evaluate
from strainwave.drive.kinematics import to_cs
from strainwave.meshing.contact import solid_clearance

from s_tooth import s_tooth_as_built

#: rad: the search limit (docs/asbuilt.md: a flank that closes within it is never read open), the brute
#: force's own: a solver searching less far reads closings open that this finds.
LIMIT = 0.01
#: mm: spacing of the exact outline's points between adjacent samples (the samples are 4 um apart).
DENSE_MM = 1e-3
#: mm/rad: the clearance's fall per radian of output turn that the scan's steps assume at most: an FS
#: point moves at about r_aG per radian (the wave's own terms add ~1 %) and the first-order clearance
#: falls about as fast as the point approaches the CS; twice r_G. It is no strict bound: the first-order
#: clearance (meshing.contact.solid_clearance) jumps where a point crosses the CS tip circle beside the
#: tip corner (the corner's distance below, the wall's normal gap above), and the scans at 4 LIP saw
#: falls of up to 200 mm/rad over their shorter steps; hence the check by 4 LIP (module doc). The
#: fastest fall between two steps of these scans is 60.9 mm/rad, the largest lever at a closing 45.6.
LIP = 94.0
#: rad: the scan's smallest step (a flank that closes and opens again within it, by under 5 pm, is not
#: seen), and the bisection's bracket (the closing found to it).
SMALLEST, XTOL = 1e-10, 1e-13
#: Local minima of the points' clearance refined (each on the outline either side of it), and the
#: golden-section steps refining them: 1 um * GOLD**40, 4e-12 mm (a V-shaped minimum's error).
MINIMA, GOLDEN_STEPS = 2, 40
GOLD = (math.sqrt(5.0) - 1.0) / 2.0


class ExactFlank:
    """The right flank's clearance over the exact FS outline at table positions ``rows``.

    The outline between samples k and k+1 (on one segment, or the end of k's segment where k+1 starts
    the next) is split into points about DENSE_MM apart; a point counts where both samples carry
    (a sample on its own where it carries), as the polish zooms only between carrying neighbours."""

    def __init__(self, gear, table, rows):
        s = gear.pair.samples
        self.gear, self.body = gear, table.body[rows]
        self.psi = self.body - table.phi[rows]
        seg, u, u_next, interval = [], [], [], []
        for k in range(len(s.points) - 1):
            part, a, b = s.part[k], s.u[k], s.u[k + 1]
            if s.part[k + 1] != part:
                curve = s.segments[part]
                if np.hypot(*(curve.point(curve.u_end) - s.points[k + 1])) < 1e-12:
                    b = curve.u_end                         # k+1 starts the next flank segment
                else:                                       # k is the tip corner, k+1 on the tip land
                    part, a = s.part[k + 1], s.segments[s.part[k + 1]].u_start
            fine = s.segments[part].point(np.linspace(a, b, 65))
            count = max(2, math.ceil(np.sum(np.hypot(*np.diff(fine, axis=0).T)) / DENSE_MM))
            t = np.linspace(a, b, count + 1)
            seg += [part] * count
            u += list(t[:-1])
            u_next += list(t[1:])
            interval += [k] * count
        last = len(s.points) - 1
        self.seg = np.array(seg + [s.part[last]])
        self.u, self.u_next = np.array(u + [s.u[last]]), np.array(u_next + [np.nan])
        interval = np.array(interval + [last])
        self.points = self._points(self.seg, self.u)
        carry = table.carrying_plus[rows]
        both = carry[:, interval] & carry[:, np.minimum(interval + 1, last)]
        at_sample = np.r_[True, interval[1:] != interval[:-1]]
        self.counts = np.where(at_sample, carry[:, interval], both)
        self.bracket = both[:, :-1]                 # the outline between point i and i+1 counts

    def _points(self, seg, u):
        out = np.empty((u.size, 2))
        for part in np.unique(seg):
            out[seg == part] = self.gear.pair.samples.segments[part].point(u[seg == part])
        return out

    def _state(self, rows, delta):
        return tooth_state(self.gear, self.body[rows] + delta, self.psi[rows], np.zeros((rows.size, 2)), False)

    def _clearance(self, points, state):
        p = self.gear.pair
        return solid_clearance(p.wall, p.tip_theta, p.half_pitch, to_cs(points, state))

    def __call__(self, rows, delta, contact=False):
        """Smallest clearance (mm) of each of ``rows`` at output turns ``delta``; with ``contact`` also the
        CS-frame point that has it."""
        g = np.where(self.counts[rows], self._clearance(self.points[None], self._state(rows, delta).per_point()),
                     np.inf)
        pad = np.pad(g, ((0, 0), (1, 1)), constant_values=np.inf)
        local = np.where((g <= pad[:, :-2]) & (g <= pad[:, 2:]), g, np.inf)
        pick, lo = [], []
        for i in np.argsort(local, axis=1)[:, :MINIMA].T:
            for j in (i - 1, i):            # the outline either side of each best minimum
                ok = np.isfinite(local[np.arange(rows.size), i]) & (j >= 0) & (j < g.shape[1] - 1)
                ok[ok] &= self.bracket[rows[ok], j[ok]]
                pick.append(np.nonzero(ok)[0])
                lo.append(j[ok])
        pick, lo = np.concatenate(pick), np.concatenate(lo)
        seg, a, b = self.seg[lo], self.u[lo], self.u_next[lo]
        state = self._state(rows[pick], delta[pick])

        def f(u):
            return self._clearance(self._points(seg, u), state)

        c, d = b - GOLD * (b - a), a + GOLD * (b - a)
        fc, fd = f(c), f(d)
        for _ in range(GOLDEN_STEPS):
            left = fc < fd
            a, b = np.where(left, a, c), np.where(left, d, b)
            x = np.where(left, b - GOLD * (b - a), a + GOLD * (b - a))
            fx = f(x)
            c, fc, d, fd = (np.where(left, x, d), np.where(left, fx, fd), np.where(left, c, x),
                            np.where(left, fc, fx))
        best = np.min(g, axis=1)
        found = np.minimum(fc, fd)
        np.minimum.at(best, pick, found)
        if not contact:
            return best
        # The contact: the refined point of the smallest clearance (written last where a row has several).
        order = np.argsort(-found)
        where = np.full((rows.size, 2), np.nan)
        where[pick[order]] = to_cs(self._points(seg, np.where(fc < fd, c, d)), state)[order]
        return best, where


def first_closings(flank, n):
    """(closing (rad, NaN: none within LIMIT), scan steps, fastest fall of the clearance (mm/rad) between
    two steps on one side of it) of ``n`` positions: from delta = 0, where a flank open there closes
    ahead and one inside the CS opens behind (asbuilt.solver: the closing is the sign change nearest the
    start on that side), stepped by |clearance| / LIP (the deepest point of an overlap needs as long to
    come out) and bisected to XTOL. The closed end of the bracket is returned."""
    rows = np.arange(n)
    x = np.zeros(n)
    f = flank(rows, x)
    ahead = np.where(f > 0, 1.0, -1.0)
    was_open = f > 0
    shut_end, open_end = np.full(n, np.nan), np.full(n, np.nan)
    live, steps, fall = rows, 0, 0.0
    while live.size:
        steps += 1
        xn = np.clip(x[live] + ahead[live] * np.maximum(np.abs(f[live]) / LIP, SMALLEST), -LIMIT, LIMIT)
        fn = flank(live, xn)
        crossed = (fn > 0) != was_open[live]
        if not np.all(crossed):
            # The fall over [min, max] of the two turns, whichever way the scan went.
            fall = max(fall, float(np.max((f[live] - fn)[~crossed] / (xn - x[live])[~crossed])))
        done = live[crossed]
        shut_end[done] = np.where(was_open[done], xn[crossed], x[done])
        open_end[done] = np.where(was_open[done], x[done], xn[crossed])
        x[live], f[live] = xn, fn
        live = live[~crossed & (np.abs(xn) < LIMIT)]
    out = np.full(n, np.nan)
    todo = np.nonzero(np.isfinite(shut_end))[0]
    a, b = open_end[todo], shut_end[todo]
    while np.any(np.abs(b - a) > XTOL):
        mid = 0.5 * (a + b)
        shut = flank(todo, mid) <= 0
        a, b = np.where(shut, a, mid), np.where(shut, mid, b)
    out[todo] = b
    return out, steps, fall


def corner_distance(pair, points):
    """Distance (mm) of CS-frame ``points`` from the nearest CS tip corner."""
    theta = np.arctan2(points[:, 0], points[:, 1])
    pitch = 2 * pair.half_pitch
    theta = np.abs(theta - np.round(theta / pitch) * pitch)
    radius, r = np.hypot(points[:, 0], points[:, 1]), pair.wall.tip_radius
    return np.hypot(radius * np.sin(theta) - r * np.sin(pair.tip_theta),
                    radius * np.cos(theta) - r * np.cos(pair.tip_theta))


@pytest.fixture(scope="module")
def sections(tmp_path_factory):
    """{z: (turn, positions solved, brute-force closings, their levers, contact at the CS tip corner,
    scan steps, fastest fall)} of the rear, main and front sections (the right flank), and the design."""
    design = s_tooth_as_built(tmp_path_factory.mktemp("s"), -2.0)
    pair = modified_pair(evaluate(design, sensitivity=False))
    z_all, z_main = section_positions(design.face, 3)
    w0 = design.drive.max_radial_deformation + design.errors.cam_amplitude
    out = {"design": design}
    for z in z_all:
        wz = w0 * z / z_main            # asbuilt.analysis._sections: the section's turn as analyse solves it
        turn = solved_turn(design, pair, wz, 4, "first-order")[0]
        t = turn.table
        near = _screened(t.clearance_plus, SCREEN_MM)
        flank = ExactFlank(_gear(design, pair, wz), t, near)
        closing, steps, fall = first_closings(flank, near.size)
        shut = np.isfinite(closing)
        rows, at = np.arange(near.size)[shut], closing[shut]
        lever, corner = np.full(near.size, np.nan), np.zeros(near.size, dtype=bool)
        # The lever of each closing: the clearance's fall over the last 1e-8 rad before it (the open side).
        lever[shut] = (flank(rows, at - 1e-8) - flank(rows, at)) / 1e-8
        corner[shut] = corner_distance(pair, flank(rows, at - 1e-12, contact=True)[1]) < 1e-6
        out[float(z)] = turn, near, closing, lever, corner, steps, fall
    return out


@pytest.mark.parametrize("z", [40.0, 45.0, 50.0])
def test_the_brute_force_scan_steps_within_its_bound(sections, z):
    """The scan's premise, over the steps it took: between any two the clearance fell by less than LIP
    per radian (60.9 mm/rad at most), and every closing's lever is below it with the margin LIP was given
    (twice)."""
    _, _, _, lever, _, _, fall = sections[z]
    assert fall < LIP
    assert np.nanmax(lever) < LIP / 2


def _carrying(sections, z):
    """The brute force's closings that carry torque (a lever of at least RADIAL_LEVER_FRACTION r_G, the
    table's rule; NaN elsewhere)."""
    design, (_, _, closing, lever, *_) = sections["design"], sections[z]
    return np.where(lever >= RADIAL_LEVER_FRACTION * design.drive.cs_pitch_radius, closing, np.nan)


@pytest.mark.parametrize("z, closes", [(40.0, 162), (45.0, 171), (50.0, 104)])
def test_every_position_the_exact_outline_closes_the_table_closes(sections, z, closes):
    """A table position closes on its right flank (within the search limit, with a torque-carrying
    lever) where the brute force closes it, and only there. Before the search sized its steps by the
    lever measured at its start (asbuilt.levers.search_slope), bracketed from the sign changes its
    secant steps had seen and solved a pair again from its own start, it took r_G cos(alpha) at the FS
    pitch circle, 0.47 mm/rad on the S-tooth (alpha 89.4 deg), for levers of 40-45, and missed 79, 60
    and 43 (rear, main, front): a pair its window misread was solved again from 2 g / slope past its
    closing, past SEARCH_LIMIT (rear phi 0: 0.056 rad, closing at 2.384e-4); the first step behind a
    front flank overlapping at the ideal position passed over its opening (phi 12.8-15.2 deg); a
    bracket was sought from an overlapping secant step (phi -13.85 deg). Before the torque-carrying
    test took the lever at the contact on the exact outline (asbuilt.levers.contact_lever), the front
    missed one more (phi -30.12 deg: the CS tip corner on the FS flank, the sampled clearance's slope
    7.66 mm/rad for 40.09). Before c2598d1 (the search's last end not SEARCH_LIMIT itself) 146, 104
    and 84 were missed. The front's two left (DISAGREE) are not the search's."""
    turn, near, *_ = sections[z]
    carries = np.isfinite(_carrying(sections, z))
    table = np.isfinite(turn.table.plus[near])
    assert np.count_nonzero(carries) == closes
    assert np.count_nonzero(table & ~carries) == DISAGREE[z]
    assert np.count_nonzero(carries & ~table) == DISAGREE[z]


#: Positions the table and the brute force close differently, one each way, both on the front section
#: at an end of the run of carrying samples (the sample beside it radial, inside the CS: the flank
#: overlaps at the ideal position and opens behind it), where the FS point meets the CS wall at an
#: angle: there the table's lever, n . dP/d delta with n the FS outline's normal (asbuilt.levers), and
#: the brute force's, the clearance's own fall, lie either side of 0.2 r_G = 9.43 mm/rad: phi 12.81 deg
#: 7.41 against 10.01 (the brute force closes it, at -2.911e-4 rad: the front's TE+ reads up to 24.5
#: arcsec high), phi -13.5 deg 10.74 against 8.42 (the table closes it, at the brute
#: force's angle within 1e-13 rad). Taking the clearance's fall at such an end for the table's lever
#: makes them agree, but takes the as-built example's front section further from its exact offset
#: solves (--offsets exact: TE p-p 0.24 -> 1.09 arcsec off, backlash_min 0.24 -> 2.32): not done.
DISAGREE = {40.0: 0, 45.0: 0, 50.0: 1}


#: rad: how far a polished closing may lie from the exact outline's. The polish solves to 1e-14 rad on
#: points of the outline about the contact; where the contact slides (the CS tip corner on the FS flank)
#: it takes them again at every turn, 0.03 pm apart (asbuilt.polish.FOLLOW_ROUNDS), and a V's tip between
#: two of them reads at most 0.015 pm high, 4e-13 rad on a lever of 40 mm/rad; elsewhere a closing stands
#: where those points find the clearance nil within 1e-12 rad of lever (POLISH_SETTLED). A smooth contact
#: reads ~1e-16 mm high: those agree within 1e-13 rad (the bisection's bracket).
POLISHED = 1e-12


@pytest.mark.parametrize("z", [40.0, 45.0, 50.0])
@pytest.mark.parametrize("at_corner", [False, True])
def test_a_closing_is_the_exact_outlines(sections, z, at_corner):
    """The table's closing is the brute force's within POLISHED, where the contact is the CS tip corner
    on the FS flank (its clearance along the flank V-shaped, the tip between samples and sliding along
    the flank as the output turns) and elsewhere (the FS outline on the CS wall or tip land). Measured:
    1.9e-13 rad at the corner, 9.8e-14 elsewhere. Before the polish followed the sliding contact, the
    corner's closings were off by up to 1.55e-5 rad: late where the samples miss the V's dip (rear phi
    -23.9 deg: samples 1.0 and 1.2 um open, the outline between them 1.8 um inside at the search's
    closing) and the polish took its points about the search's contact, early where the parabola
    through three samples read below the V's tip and the polish found no sign change near its points
    (the closures not polished, both flanks: 20, 2 and 14; 68, 46 and 36 once the search found every
    closing). Without the polish, 5.8e-10 away from the
    corner on the main section, 3.9e-7 on the front."""
    turn, near, closing, _, corner, *_ = sections[z]
    table = turn.table.plus[near]
    both = np.isfinite(table) & np.isfinite(closing) & (corner == at_corner)
    assert np.count_nonzero(both) > 20
    assert np.max(np.abs(table - closing)[both]) < POLISHED
    assert turn.table.unpolished == 0


def _over_the_turn(sections, z, closings):
    """(TE+ (K,), engaged teeth (K, Z_R) bool) of the turn with right-flank table ``closings`` at the
    section's screened positions (the others open): (delta+_j - TE+) L+_j <= engaged clearance (the
    definition of asbuilt.turn), L the brute force's levers (the turn's are asbuilt.levers')."""
    design = sections["design"]
    turn, near, _, lever, *_ = sections[z]
    full, arm = np.full(turn.table.phi.size, np.nan), np.full(turn.table.phi.size, np.nan)
    full[near], arm[near] = closings, lever
    index = table_index(design.drive, 4)
    plus = full[index]
    te = np.nanmin(plus, axis=1)
    return te, (plus - te[:, None]) * arm[index] <= design.load.engaged_clearance


@pytest.mark.parametrize("z", [40.0, 45.0, pytest.param(50.0, marks=pytest.mark.xfail(
    strict=True, reason="the front's flank at phi 12.81 deg closes in the brute force only (DISAGREE)"))])
def test_the_first_pair_and_the_engaged_teeth_are_the_exact_outlines(sections, z):
    """At each generator step the first closing (TE+) from the table and from the brute force's
    torque-carrying closings agree within 1e-12 rad (as their closings do), and the teeth engaged within
    [load] engaged_clearance, with the brute force's levers both, are the same teeth, as many as the
    turn reports. Measured: 8.2e-14 rad at most, the same teeth (rear, main). Before the search and the polish were
    fixed (test_every_position..., test_a_closing_...): rear TE+ 0.53 arcsec off (its sampled p-p 0.995
    arcsec for 0.076), other teeth engaged at 524 of the 1048 steps; front TE+ 59.6 arcsec off (p-p
    3.96 for 51.48), 4-6 teeth engaged for 2-4."""
    turn, near, *_ = sections[z]
    te_table, table = _over_the_turn(sections, z, turn.table.plus[near])
    te_brute, brute = _over_the_turn(sections, z, _carrying(sections, z))
    assert np.array_equal(te_table, turn.drive) and np.array_equal(table.sum(axis=1), turn.engaged_plus)
    assert np.max(np.abs(te_table - te_brute)) < 1e-12
    assert np.array_equal(table, brute)


def test_the_left_flank_is_the_mirror_image_of_the_right(sections):
    """The drive is symmetric (no ring offsets, a cam error of the amplitude): the left flank at phi
    closes as the right at -phi, so the brute force of the right flank covers the left's closings too."""
    for z in (40.0, 45.0, 50.0):
        t = sections[z][0].table
        mirrored = np.mod(-np.arange(t.phi.size), t.phi.size)       # table_phi: phi_m = m pi / N mod pi
        assert np.allclose(np.mod(t.phi[mirrored] + t.phi + math.pi / 2, math.pi), math.pi / 2, rtol=0, atol=1e-12)
        assert np.array_equal(np.isfinite(t.minus), np.isfinite(t.plus[mirrored]))
        assert np.nanmax(np.abs(t.minus + t.plus[mirrored])) < 1e-12
