"""The polish: the closing search's angles solved again on the exact FS outline.

The search (:mod:`strainwave.asbuilt.solver`) sharpens the clearance between samples by a parabola
through the closest three; near a contact of strongly curved flanks, or on a crease of the CS wall,
the gap is far from a parabola over one sample spacing and the closing angle was off by up to about
7e-9 rad. The polish takes the clearance as the smallest over points of the exact outline about the
contact (:func:`strainwave.asbuilt.solver.contact_neighbourhood`: 33 points 0.5 nm apart) and solves
its closing to 1e-14 rad. Where the CS tip corner meets the FS flank the clearance along the flank is
V-shaped, its tip between samples, and the tip slides along the flank as the output turns: points
taken about the search's closing miss it at the true one. There the points are taken again, finer,
at every turn the clearance is evaluated at (:func:`polish_closing`). No equations of the drive here:
the clearance is :func:`strainwave.meshing.contact.solid_clearance` in the pose of
:mod:`strainwave.asbuilt.pose`.
"""

from __future__ import annotations

import numpy as np

from strainwave.asbuilt.pose import Gear
from strainwave.asbuilt.solver import contact_neighbourhood, local_clearance, sample_clearances
from strainwave.meshing.roots import solve_bracketed

#: Samples each side of the search's closest sample that the polish (:func:`polish`) looks at.
POLISH_WINDOW = 3
#: A flank's other local minimum of the sampled clearance within this (mm) is polished as a second contact.
SECOND_CONTACT_MM = 0.005
#: Doublings of the polish's bracket (:func:`polish_closing`) before a closing is left unpolished.
POLISH_WIDENINGS = 40
#: rad: a closing stands where the clearance of the finer points taken again about it is within this
#: times the lever of nil (the move a further solve would make; tests/test_asbuilt_closing_exact.py
#: allows 1e-12 rad): a smooth contact that does not slide keeps the first solve's closing.
POLISH_SETTLED = 1e-12
#: mm: how far from nil the exact clearance at the first solve's closing (or at the search's, where
#: that found none) may be for the polish to follow the sliding contact (:func:`polish_closing`): the
#: samples miss the V of the CS tip corner on the FS flank by up to 1.8 um (S-tooth, rear section,
#: phi -23.9 deg: samples 1.0 and 1.2 um open, the outline between them 1.8 um inside at the search's
#: closing), and a V whose sides lie at most 45 deg to the outline dips below its two samples by at
#: most half their spacing (4 um).
POLISH_GAP_MM = 2e-3
#: Zoom rounds and points of the finer points the polish takes again (:func:`polish_closing`; 5 rounds
#: of 9 elsewhere: 33 points 0.5 nm apart, which read the V's tip up to 0.25 nm high, 6e-9 rad on a
#: lever of 40 mm/rad): 33 points a round narrow them 16-fold, 6 rounds to 0.03 pm apart.
FOLLOW_ROUNDS, FOLLOW_ZOOM = 6, 33


def polish_closing(gear: Gear, body, psi, offset, mirror: bool, delta, lever, window, reach: float = 1e-6,
                   carrying=None, first=None):
    """Closing angles ``delta`` (finite, rad) solved again on the exact outline to 1e-14 rad.

    First the clearance is the smallest over :func:`contact_neighbourhood`'s points taken at ``delta``;
    the bracket [delta - h, delta + h], h from the clearance at ``delta`` over the lever arm, is widened
    until it changes sign, up to ``reach`` rad, and the closing solved in it. That closing stands where
    finer points taken again about it (FOLLOW_ROUNDS of FOLLOW_ZOOM) find the clearance there nil
    (POLISH_SETTLED). Elsewhere (and where the first points found no sign change) it is solved again,
    likewise, on those finer points (a crease of the CS wall between two of the first points, a
    contact that hardly slides), and where finer points taken again about that closing still do not
    find it nil, on a clearance whose finer points are taken again at every turn it is evaluated at
    (the V of the CS tip corner on the FS flank followed as it slides), within POLISH_GAP_MM of nil at
    the turn it starts from and out to POLISH_GAP_MM over the lever. A closing angle with no sign
    change at all is NaN (not polished: the caller keeps the search's, and counts it; a second
    contact of the same flank that does not close near ``delta``). ``carrying``: as in
    :func:`flank_clearance`. ``first``: closings the flank has already (another contact's), where
    given: a contact whose clearance cannot bring its closing before them is not solved again.
    Returns (closings, unsettled): unsettled where a closing stands whose finer points do not find
    the clearance nil (too far from nil to follow, or the followed clearance has no sign change).
    """
    slope = np.maximum(lever, 1.0)
    reach = np.broadcast_to(reach, delta.shape)        # per row: a row's solve does not depend on the others
    pick = (lambda rows: None) if carrying is None else (lambda rows: carrying[rows])

    def about(t, rows, fine=False):
        """The points about each row's contact at its turn ``t`` (``fine``: FOLLOW_ROUNDS of FOLLOW_ZOOM)."""
        zoom = dict(rounds=FOLLOW_ROUNDS, zoom=FOLLOW_ZOOM) if fine else {}
        return contact_neighbourhood(gear, body[rows], psi[rows], offset[rows], mirror, t, window[rows],
                                     carrying=pick(rows), **zoom)[0]

    def clearance(t, rows, points):
        return local_clearance(gear, body[rows], psi[rows], offset[rows], mirror, t, points)

    everyone = np.arange(delta.size)
    points = about(delta, everyone)
    out = _root_near(lambda t, sel=everyone: clearance(t, everyone[sel], points[sel]), delta,
                     clearance(delta, everyone, points), slope, reach)
    at = np.where(np.isfinite(out), out, delta)
    # The points taken again, finer, about the closing: first solved on as they are (a contact that
    # hardly slides, a crease of the CS wall between two of the first points), then followed.
    rows = everyone
    unsettled = np.zeros(delta.size, dtype=bool)
    for follow in (False, True):
        fine = about(at[rows], rows, True)
        gap = clearance(at[rows], rows, fine)
        settled = np.isfinite(out[rows]) & (np.abs(gap) <= slope[rows] * POLISH_SETTLED)
        unsettled[rows[~settled & (np.abs(gap) > POLISH_GAP_MM)]] = True
        todo = ~settled & (np.abs(gap) <= POLISH_GAP_MM)
        if first is not None:
            # Following moves the closing by about the clearance over the lever: one that stays after the
            # flank's first closing (a second contact closing later) does not move the flank's.
            todo &= at[rows] - 2 * np.abs(gap) / slope[rows] < first[rows]
        rows, fine, gap = rows[todo], fine[todo], gap[todo]
        if not rows.size:
            break
        if follow:
            def f(t, sel=slice(None), rows=rows):
                return clearance(t, rows[sel], about(t, rows[sel], True))
        else:
            def f(t, sel=slice(None), rows=rows, fine=fine):
                return clearance(t, rows[sel], fine[sel])
        far = np.maximum(reach[rows], POLISH_GAP_MM / slope[rows]) if follow else reach[rows]
        found = _root_near(f, at[rows], gap, slope[rows], far)
        if follow:
            unsettled[rows[~np.isfinite(found)]] = True
        # Where no sign change is found, the closing found before (if any) stands.
        out[rows] = np.where(np.isfinite(found), found, out[rows])
        at[rows] = np.where(np.isfinite(found), found, at[rows])
    return out, unsettled & np.isfinite(out)


def _root_near(f, x, f0, slope, reach):
    """The sign change of ``f`` (falling) nearest ``x``: the bracket [x - h, x + h], h from ``f0`` = f(x)
    over ``slope``, widened until the clearance changes sign or h passes ``reach``, then solved; NaN
    where none was found."""
    h = 2 * np.abs(f0) / slope + 1e-12
    lo, hi = x - h, x + h
    flo, fhi = f(lo), f(hi)
    for _ in range(POLISH_WIDENINGS - 1):        # the first bracket is evaluated above
        bad = ~((flo >= 0) & (fhi <= 0))
        # Only a pair still within reach widens (and is evaluated again): one that went on doubling
        # while others were still widening found a "closing" tens of radians away (an FS thickness
        # error of 0.5 um on the involute read 2.4 m of overlap).
        widen = np.nonzero(bad & (h <= reach))[0]
        if not widen.size:
            break
        h[widen] *= 2
        lo[widen], hi[widen] = x[widen] - h[widen], x[widen] + h[widen]
        flo[widen], fhi[widen] = f(lo[widen], widen), f(hi[widen], widen)
    good = np.nonzero((flo >= 0) & (fhi <= 0))[0]
    out = np.full(x.size, np.nan)
    out[good] = solve_bracketed(lambda at, i: f(at, good[i]), lo[good], hi[good], flo[good], fhi[good], xtol=1e-14,
                                indexed=True)
    return out


def polish(gear: Gear, body, psi, offset, mirror: bool, delta, closest, lever, carrying=None):
    """The closing angles ``delta`` solved again on the exact FS outline (:func:`polish_closing`).

    The polish minimises over the exact outline within a window of samples around the search's
    closest one, and around the flank's best other local minimum of the sampled clearance within
    SECOND_CONTACT_MM (a flank that touches at two points, where E_A and E_D cross; where the samples
    miss the V of the CS tip corner on the FS flank, the search closes late on another contact, and
    the corner is this one): the first of them to close. Radial samples (not ``carrying``, (n,
    samples) bool; all count when None) are left out, as in the search. Returns (closings, how many
    of them were not polished: the search's standing, or a polished one not settled, of the contact
    that closes first).
    """
    ok = np.nonzero(np.isfinite(delta))[0]
    out = delta.copy()
    if not ok.size:
        return out, 0
    s = gear.pair.samples
    last = len(s.points) - 1
    span = np.arange(-POLISH_WINDOW, POLISH_WINDOW + 1)[None, :]
    carrying = np.ones((ok.size, len(s.points)), dtype=bool) if carrying is None else carrying[ok]
    args = (gear, body[ok], psi[ok], offset[ok], mirror, delta[ok], lever[ok])
    # Where the clearance jumps at the closure (the contact leaving over the CS tip corner: the search
    # bisected to the jump itself), the exact clearance near it has no sign change: the search's
    # closing angle stands, and is counted (Table.unpolished).
    first, rough = polish_closing(*args, np.clip(closest[ok, None] + span, 0, last), carrying=carrying)
    out[ok] = np.where(np.isfinite(first), first, delta[ok])
    rough |= ~np.isfinite(first)
    # The other contacts: local minima of the sampled clearance outside the first window.
    g = np.where(carrying, sample_clearances(gear, body[ok], psi[ok], offset[ok], mirror, delta[ok])[0], np.inf)
    local = (g <= np.roll(g, 1, axis=1)) & (g <= np.roll(g, -1, axis=1)) & (g < SECOND_CONTACT_MM)
    local &= np.abs(np.arange(len(s.points))[None, :] - closest[ok, None]) > 2 * POLISH_WINDOW
    g = np.where(local, g, np.inf)
    other = np.argmin(g, axis=1)
    has = np.nonzero(np.isfinite(g[np.arange(ok.size), other]))[0]
    if has.size:
        sub = tuple(a[has] if isinstance(a, np.ndarray) else a for a in args)
        second, rough_second = polish_closing(*sub, np.clip(other[has, None] + span, 0, last),
                                              reach=SECOND_CONTACT_MM / lever[ok][has], carrying=carrying[has],
                                              first=out[ok[has]])
        earlier = second < out[ok[has]]
        rough[has[earlier]] = rough_second[earlier]
        out[ok[has]] = np.fmin(out[ok[has]], second)
    return out, int(np.count_nonzero(rough))
