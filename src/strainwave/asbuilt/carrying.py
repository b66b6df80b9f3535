"""Which FS samples carry torque: the radial-contact rule of the closing solve.

A contact whose normal has a lever arm L = -d clearance / d delta (mm/rad) about the CS axis below a
bound (``min_lever``, RADIAL_LEVER_FRACTION r_G in :mod:`strainwave.asbuilt.turn`) is radial: the FS
tip on the CS root or on the CS tip land neither stops the output's turn nor carries torque, and such
samples are left out of the flank's clearance (:func:`strainwave.asbuilt.solver.flank_clearance`'s
``carrying``). The rule, for a sample of clearance g at the output turn delta:

* g >= 0 (open): it carries when L(delta) >= min_lever (it would close ahead with that lever; one
  that gains its lever on the way joins in :func:`strainwave.asbuilt.turn.torque_closing_angles`);
* g < 0 (inside the CS): it carries when L(delta) >= min_lever, or when it *entered* the CS with a
  lever, L(delta_e) >= min_lever at its own closing delta_e < delta, where its clearance, followed
  back as the output turns back, opens (:func:`entry_levers`). The output turned forward from open
  stops at the first sample to close with a lever; what that sample does past its closing (lying
  radially under the CS tip land) does not undo it. One that entered radially rides the CS surface
  (the FS gives radially) and carries where its lever grows (the FS tip corner climbing the CS root
  round: the pancake's dynamic spline, next to the major axis, keeps its flanks open so). Taken by
  the lever at delta alone, an FS tip corner 2 um radially beyond the CS tip circle carried while it
  lay beside the CS tip corner at delta (pressing the CS flank, closed at -7.90 arcsec) and not once it
  lay under the CS tip land (the flank then open): tooth 38 of the as-built example jumped by 17
  arcsec within 3.5e-7 rad of phi = 62.5225 deg, where the corner passes delta = 0. That branch still
  ends in a jump, at phi 62.71 deg, where the FS tip passes under the CS tip circle (it clears the CS
  tip: a radial touch at most), a jump of the rigid model. A sample that never opens within
  SEARCH_LIMIT behind delta (the FS tip land deep in the CS root: its clearance hardly moves) has no
  closing, and does not carry.
"""

from __future__ import annotations

import numpy as np

from strainwave.asbuilt.pose import Gear
from strainwave.asbuilt.solver import SEARCH_LIMIT, pair_chunks, sample_clearances

#: Bisection rounds locating a sample's own closing behind delta (the bracket, at most SEARCH_LIMIT,
#: narrowed to below 1e-11 rad: far inside the lever's central difference of 1e-7 rad).
ENTRY_ROUNDS = 30


def carrying_points(gear: Gear, body, psi, offset, mirror: bool, delta, min_lever: float, h: float = 1e-7):
    """(n, m) bool: the FS samples of each flank that carry torque at the output turn ``delta`` (module
    doc): open ones whose lever -d clearance / d delta (central differences over ``h``) is at least
    ``min_lever`` (mm/rad) there, and those inside the CS whose lever is so there or was so at their own
    closing behind ``delta`` (:func:`entry_levers`)."""
    out = np.zeros((len(body), len(gear.pair.samples.points)), dtype=bool)
    for sl in pair_chunks(len(body), len(gear.pair.samples.points)):
        b, p, o, d = body[sl], psi[sl], offset[sl], delta[sl]
        up = sample_clearances(gear, b, p, o, mirror, d + h)[0]
        down = sample_clearances(gear, b, p, o, mirror, d - h)[0]
        here = down - up >= 2 * h * min_lever
        # Only the overlapping samples radial at delta can carry by their entry lever instead.
        rows, cols = np.nonzero(~here & (sample_clearances(gear, b, p, o, mirror, d)[0] < 0))
        here[rows, cols] = entry_levers(gear, b[rows], p[rows], o[rows], mirror, d[rows], cols, h) >= min_lever
        out[sl] = here
    return out


def entry_levers(gear: Gear, body, psi, offset, mirror: bool, delta, sample, h: float = 1e-7):
    """Lever arm (mm/rad) of each FS ``sample`` (n,), inside the CS at ``delta``, at its own closing
    behind ``delta``: the nearest output turn back where its clearance opens, bracketed by steps
    doubling from ``h`` up to SEARCH_LIMIT and bisected (ENTRY_ROUNDS); 0 where it stays inside
    within SEARCH_LIMIT (no closing: not carrying)."""
    def gap(x, sel):
        return sample_clearances(gear, body[sel], psi[sel], offset[sel], mirror, x, sample[sel, None])[0][:, 0]

    inside, opened = delta.copy(), np.full(delta.size, np.nan)
    todo = np.arange(delta.size)
    step = h
    while todo.size and step <= 2 * SEARCH_LIMIT:
        x = delta[todo] - step
        now_open = gap(x, todo) >= 0
        opened[todo[now_open]] = x[now_open]
        inside[todo[~now_open]] = x[~now_open]
        todo = todo[~now_open]
        step *= 2
    found = np.nonzero(np.isfinite(opened))[0]
    lo, hi = opened[found], inside[found]       # gap(lo) >= 0 > gap(hi)
    for _ in range(ENTRY_ROUNDS):
        mid = 0.5 * (lo + hi)
        now_open = gap(mid, found) >= 0
        lo, hi = np.where(now_open, mid, lo), np.where(now_open, hi, mid)
    at = 0.5 * (lo + hi)
    lever = np.zeros(delta.size)
    lever[found] = (gap(at - h, found) - gap(at + h, found)) / (2 * h)
    return lever
