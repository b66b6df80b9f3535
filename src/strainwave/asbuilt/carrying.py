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

#: Zoom rounds and points locating a sample's own closing behind delta: each round narrows the bracket
#: (at most SEARCH_LIMIT / 2) 16-fold, 8 rounds to below 2e-12 rad, far inside the lever's central
#: difference of 1e-7 rad; every sample is zoomed at once, one clearance evaluation a round. The search
#: reaches SEARCH_LIMIT back, as far as the closing solve looks ahead: an entry farther back would mark
#: a sample carrying whose closing the solve cannot find (and, on a drive of many CS teeth, could lie in
#: the next CS space).
ENTRY_ROUNDS = 8
ENTRY_POINTS = 17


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
    behind ``delta``: the first of the turns back by h, 2 h, 4 h, ... and SEARCH_LIMIT at which its
    clearance is open brackets it with the one before, and the bracket is zoomed (ENTRY_ROUNDS of
    ENTRY_POINTS, keeping the opening nearest ``delta`` in it: an opening and closing again between two
    of those turns is not seen); 0 where it stays inside at all of them (no closing: not carrying)."""
    def gap(sel, x):
        """Clearance of the sample of each row ``sel`` at its turns ``x`` (len(sel), k), in one evaluation."""
        rows = np.repeat(sel, x.shape[1])
        return sample_clearances(gear, body[rows], psi[rows], offset[rows], mirror, x.ravel(),
                                 sample[rows, None])[0][:, 0].reshape(x.shape)

    lever = np.zeros(delta.size)
    if not delta.size:
        return lever
    back = np.append(h * 2.0 ** np.arange(int(np.ceil(np.log2(SEARCH_LIMIT / h)))), SEARCH_LIMIT)
    turns = delta[:, None] - back[None, :]
    opens = gap(np.arange(delta.size), turns) >= 0
    found = np.nonzero(opens.any(axis=1))[0]
    if not found.size:
        return lever
    first = np.argmax(opens[found], axis=1)
    # gap(lo) >= 0 > gap(hi): the first turn back that opens, and the one before it (delta itself first).
    lo = turns[found, first]
    hi = np.where(first > 0, turns[found, np.maximum(first - 1, 0)], delta[found])
    t = np.linspace(0.0, 1.0, ENTRY_POINTS)
    for _ in range(ENTRY_ROUNDS):
        x = lo[:, None] + (hi - lo)[:, None] * t[None, :]
        now_open = np.zeros(x.shape, dtype=bool)
        now_open[:, 0] = True
        now_open[:, 1:-1] = gap(found, x[:, 1:-1]) >= 0
        # The last open point before hi: the opening nearest delta within the bracket.
        i = ENTRY_POINTS - 2 - np.argmax(now_open[:, -2::-1], axis=1)
        rows = np.arange(x.shape[0])
        lo, hi = x[rows, i], x[rows, i + 1]
    at = 0.5 * (lo + hi)
    pair = gap(found, np.stack([at - h, at + h], axis=1))
    lever[found] = (pair[:, 0] - pair[:, 1]) / (2 * h)
    return lever
