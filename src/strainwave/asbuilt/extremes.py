"""The transmission error's extremes between the generator's sample angles.

TE+(psi) = min_j delta+_j(psi) and TE-(psi) = max_j delta-_j(psi) are solved at ``steps`` generator
angles per CS pitch (:mod:`strainwave.asbuilt.turn`), and the peak-to-peak of those samples moves with
the step count (the as-built example: 27.33 / 27.74 / 27.90 arcsec at 1 / 4 / 8 steps). Here every
sampled extreme that the curve could pass between samples is refined on the bracket of its two
neighbouring samples, the curve solved there as at the samples: each tooth near to closing first at
its own position phi_j = a_j - psi (:func:`strainwave.asbuilt.turn.solve_positions`), a ring offset to
first order as over the turn (:func:`strainwave.asbuilt.offsets.offset_closings`). The largest (smallest)
value is found by :func:`strainwave.meshing.roots.maximise_zoom`, which brackets a kinked extreme as
well as a smooth one: TE+ is the lower envelope of the teeth's closings, its peaks kinks where one
tooth hands the first contact on to the next.

Where the curve jumps inside a bracket (a tooth's closing jumping between features, e.g. its branch
ending where its FS tip corner passes under the CS tip circle) the extreme may be the limit of one
side at the jump: the curve comes arbitrarily close to it, and the zoom, which keeps the best
sample's two cells, closes on the jump from that side. After the zoom, the best point's neighbours
still differ from it by more than JUMP_RAD: the extreme is that limit, reported with the jump's
generator angle. (Before, the sampled extreme stood there, and the p-p moved with where the samples
fell: 24.9153 / 24.9154 / 25.2282 / 25.2282 arcsec at 1 / 2 / 4 / 8 steps on the as-built example,
now 25.2821 / 25.2822 / 25.2822 / 25.2822.)

Which samples are refined: a sampled local extreme k of f (TE, or -TE for a smallest value) can be
passed in [psi_{k-1}, psi_{k+1}] by at most a quarter of its drop to a neighbour where f is smooth (a
parabola) and by half of it at a kink; so the local extremes within twice that drop of the sampled
extreme are refined (RISE_FACTOR). Without an offset fixed to the CS (CS runout, misalignment) the turn repeats
every CS pitch exactly (WG runout turns with the generator), and one pitch of samples is refined. The teeth solved in a bracket are those that close first at one of its
samples, and their neighbours. The two searches of a side (largest, smallest) run side by side and
their brackets are zoomed together, one solve of the tooth positions a round (:func:`_zoom`); a
bracket's zoom is the one it would have alone, bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.asbuilt.pose import cs_offset, ideal_output
from strainwave.asbuilt.offsets import offset_closings, offset_size
from strainwave.asbuilt.turn import Turn, solve_positions, table_body
from strainwave.meshing.roots import maximise_zoom

#: A refined extreme whose neighbours in the zoom's last bracket still differ from it by more than
#: this (rad, 0.01 arcsec) lies at a jump of the curve: its value is the curve's limit there (module doc).
JUMP_RAD = math.radians(0.01 / 3600)
#: A sampled local extreme is refined where it lies within this many times its drop to a neighbour of
#: the sampled extreme (a safe bound on how far the curve passes it between samples: see module doc).
RISE_FACTOR = 2.0
#: Samples per bracket and zoom rounds of :func:`maximise_zoom`: 2 / 4**6 of a bracket of two steps,
#: about 3e-6 rad of generator angle at 4 steps per pitch on the paper's drive.
ZOOM_POINTS = 9
ZOOM_ROUNDS = 6
#: Brackets refined per extreme at the most, BATCH at a time in order of how far they may reach. A
#: jump makes the drop to a neighbour, and so the reach, large: the as-built example's smallest TE+
#: has 51 / 57 / 61 / 64 / 65 / 65 other candidates within reach at 2 / 4 / 8 / 16 / 32 / 64 steps
#: (each a tooth's branch end as it enters the mesh, the CS runout setting them apart: their number
#: stops growing with the steps). A curve that leaves more within reach of its extreme: not refined.
BATCH = 8
MAX_BRACKETS = 128


@dataclass(frozen=True)
class Extreme:
    """One extreme of TE+ or TE- over the turn."""

    value: float        #: rad
    psi: float          #: generator angle (rad) where it lies
    at_jump: bool = False           #: the curve jumps beside it (at psi): the value is the curve's limit
                                    #: there, to within the zoom's last cell (else smooth or a kink)
    open_psi: float | None = None   #: the bracket of most reach that MAX_BRACKETS left unzoomed, where
                                    #: the curve may pass the value (None: every such bracket zoomed)

    @property
    def refined(self) -> bool:
        return self.open_psi is None


def _candidates(f, period: int | None) -> tuple[np.ndarray, np.ndarray]:
    """Sample indices whose local maximum of ``f`` the curve may lift above the sampled maximum
    between their neighbours, the sampled maximum first, and how far it may reach (``f`` + the bound)."""
    before, after = np.roll(f, 1), np.roll(f, -1)
    reach = f + RISE_FACTOR * np.maximum(f - before, f - after)
    k = np.nonzero((f >= before) & (f >= after) & (reach >= f.max()))[0]
    if period is not None:
        k = k[k < period]
    k = np.concatenate([[int(np.argmax(f[:period]))], k[k != int(np.argmax(f[:period]))]])
    return k, reach[k]


def _curve(gear, drive, errors, mirror: bool, psi, teeth):
    """TE at generator angles ``psi`` (n, m), solved over each row's ``teeth`` (n, t): (n, m)."""
    zr = drive.flexspline_teeth
    at = np.broadcast_to(psi[:, :, None], psi.shape + (teeth.shape[1],))
    j = np.broadcast_to(teeth[:, None, :], at.shape)
    body = 2 * math.pi * j / zr + ideal_output(at, drive)
    phi = np.mod(body - at + math.pi / 2, math.pi) - math.pi / 2     # the wave repeats every half turn
    # Each position solved once (a row's teeth are padded with repeats; the solve is per position).
    unique, back = np.unique(phi.ravel(), return_inverse=True)
    delta, _, _, _, contacts, _, _ = solve_positions(gear, drive, unique, mirror, math.inf,
                                                     offset_size(errors))
    delta, contacts = delta[back], contacts[back]
    if errors.offsets:
        turn = body.ravel() - table_body(drive, phi.ravel())
        delta = offset_closings(contacts, turn, cs_offset(errors, at.ravel()), mirror)[0]
    delta = delta.reshape(at.shape)
    # TE-: the last to open; TE+: the first to close. NaN where none of the teeth closes (there the
    # curve is not known: the zoom passes over it, and a neighbour of the extreme found NaN is a jump).
    first, open_tooth = (np.max, -np.inf) if mirror else (np.min, np.inf)
    shut = np.isfinite(delta)
    return np.where(shut.any(axis=-1), first(np.where(shut, delta, open_tooth), axis=-1), np.nan)


def _zoom(gear, drive, errors, turn: Turn, closings, mirror: bool, brackets, floors=None) -> dict:
    """The zoom on the brackets of samples ``brackets`` ((sense, k) pairs, any mix of senses), all in
    one :func:`maximise_zoom`: {(sense, k): (extreme (rad, times sense), its psi, smooth)}. ``floors``
    (one per bracket, times sense): a bracket that cannot reach its floor stops zooming once a round
    shows it (maximise_zoom's floor, by the RISE_FACTOR bound of :func:`_candidates`): its best sample,
    below the floor, is its value.

    Each bracket's curve is solved on its own teeth (a solve is per tooth position, so a bracket's
    values do not depend on the others zoomed with it), and a generator angle that a round shares
    with the one before (the new bracket's ends are the old samples beside the best) is not solved
    again: the zoom finds what bracket-by-bracket zooms find, in one solve a round.
    """
    h = 2 * math.pi / turn.psi.size
    index = np.arange(turn.psi.size)
    sense = np.array([s for s, _ in brackets])
    k = np.array([kk for _, kk in brackets], dtype=int)
    rows = np.stack([np.roll(index, 1)[k], k, np.roll(index, -1)[k]], axis=1)
    # The teeth that close first at the bracket's samples and their neighbours (the first contact
    # passes from a tooth to the next as the wave goes round).
    first = np.nanargmax(closings[rows], axis=2) if mirror else np.nanargmin(closings[rows], axis=2)
    teeth = [np.unique(np.mod(row[:, None] + np.arange(-1, 2), drive.flexspline_teeth)) for row in first]
    width = max(t.size for t in teeth)
    teeth = np.array([np.resize(t, width) for t in teeth])      # padded with repeats (no extreme moves)
    known = [dict() for _ in brackets]                         # per bracket: psi -> value (times sense)

    def value(x, sel):
        new = [(i, j) for i, row in enumerate(sel) for j in range(x.shape[1]) if float(x[i, j]) not in known[row]]
        if new:
            i, j = np.array(new).T
            at = sel[i]
            f = sense[at] * _curve(gear, drive, errors, mirror, x[i, j][:, None], teeth[at])[:, 0]
            for row, psi, v in zip(at, x[i, j], f):
                known[row][float(psi)] = float(v)
        return np.array([[known[row][float(p)] for p in xs] for row, xs in zip(sel, x)])

    x, fx = maximise_zoom(value, turn.psi[k] - h, turn.psi[k] + h, points=ZOOM_POINTS, rounds=ZOOM_ROUNDS,
                          floor=floors, rise=RISE_FACTOR)
    probe = 2 * h / ((ZOOM_POINTS - 1) / 2) ** ZOOM_ROUNDS
    side = value(np.stack([x - probe, x + probe], axis=1), np.arange(k.size))
    smooth = np.max(fx[:, None] - side, axis=1) <= JUMP_RAD
    return {b: (float(fx[i]), float(x[i]), bool(smooth[i])) for i, b in enumerate(brackets)}


def _search(curve, psi, sense: float, k, reach):
    """The search for one extreme (``sense`` 1: the largest of ``curve``, -1: the smallest), from the
    candidates ``k`` and their ``reach`` (:func:`_candidates`): a generator that yields the brackets
    ((sense, k) pairs) it wants zoomed next with the extreme found so far (times sense; -inf at first:
    a bracket that cannot pass it need not be zoomed to the end, :func:`_zoom`'s floors) and is sent
    the zooms (:func:`_zoom`'s dict, holding at least those); it returns the :class:`Extreme`.

    With the first bracket it asks for the others too where they make one batch and the first of them
    may reach past the sampled extreme (the search wants that batch unless the first rises above
    them): one zoom then serves the whole search. Else, once the first is
    refined, it asks for every batch that may reach past it in one zoom.
    """
    order = np.argsort(-reach[1:])
    more, reach_more = k[1:][order], reach[1:][order]
    first = [(sense, int(k[0]))]
    if 0 < more.size <= BATCH and reach_more[0] >= sense * curve[k[0]]:
        first += [(sense, int(kk)) for kk in more]
    zoomed = yield first, -math.inf
    top, where, smooth = zoomed[sense, int(k[0])]
    jump, left = not smooth, None
    # The batches below that may reach past this extreme, asked for at once (the extreme only rises
    # as they are taken in turn, so no later batch is wanted).
    ahead = int(np.count_nonzero(reach_more[:MAX_BRACKETS] >= top))
    if ahead:
        zoomed = yield [(sense, int(kk)) for kk in more[:-(-ahead // BATCH) * BATCH]], top
    done = 0
    while done < more.size and reach_more[done] >= top:
        if done >= MAX_BRACKETS:
            left = float(psi[more[done]])
            break
        batch = slice(done, min(done + BATCH, more.size))
        zoomed = yield [(sense, int(kk)) for kk in more[batch]], top
        fm, xm, sm = (np.array(v) for v in zip(*(zoomed[sense, int(kk)] for kk in more[batch])))
        i = int(np.argmax(fm))
        if fm[i] > top:
            top, where, jump = float(fm[i]), float(xm[i]), not sm[i]
        done = batch.stop
    return Extreme(sense * top, where, bool(jump), left)


def extremes(gear, drive, errors, turn: Turn, mirror: bool) -> tuple[Extreme, Extreme]:
    """(largest, smallest) of TE+ (TE- if ``mirror``) over the turn, refined between samples.

    The two searches (:func:`_search`) go on side by side, each step's brackets of both zoomed
    together (:func:`_zoom`; a bracket zoomed before is not zoomed again).
    """
    curve, closings = (turn.reverse, turn.minus) if mirror else (turn.drive, turn.plus)
    steps = turn.psi.size // drive.circular_spline_teeth
    # Without an offset fixed to the CS (runout, misalignment; WG runout turns with the generator)
    # the turn repeats every CS pitch exactly: one pitch is refined.
    period = None if errors.cs_runout or errors.misalignment else steps
    searches = {sense: _search(curve, turn.psi, sense, *_candidates(sense * curve, period)) for sense in (1.0, -1.0)}
    wanted = {sense: next(search) for sense, search in searches.items()}
    found, zoomed = {}, {}
    while wanted:
        floors = {b: floor for brackets, floor in wanted.values() for b in brackets}
        todo = [b for b in floors if b not in zoomed]
        if todo:
            zoomed.update(_zoom(gear, drive, errors, turn, closings, mirror, todo,
                                [floors[b] for b in todo]))
        for sense in list(wanted):
            try:
                wanted[sense] = searches[sense].send(zoomed)
            except StopIteration as done:
                found[sense] = done.value
                del wanted[sense]
    return found[1.0], found[-1.0]
