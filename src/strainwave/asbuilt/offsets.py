"""The FS ring offsets (runout, misalignment) to first order, over every contact a flank may close at.

A table position (no offsets) closes its flank at delta_0, at the contact P_0 with lever L_0 and offset
gradient G_0 (:func:`strainwave.asbuilt.levers.contact_rates`, on the exact FS outline). Under a small
ring offset d each contact i of the flank closes to first order at

    delta_i(d) = delta_i + G_i . d / L_i,        the flank at  min_i delta_i(d)

(docs/asbuilt.md, "Errors and their first-order effects"), delta_i the closing of contact i alone: the
rule for one contact, over the flank's candidate contacts. Column 0 is the table's contact. The others
are FS samples (torque-carrying) that close first under some offset of the modelled size e, tried in
TRIAL_DIRECTIONS directions: each with its own clearance g_i, lever L_i and one-sided offset gradient
G_i at delta_0 (finite differences of the sample's clearance), closing alone at delta_0 + g_i / L_i.
A clearance is a distance and moves by at most |d| under an offset d, so a point open by g_i overtakes
the first contact only where g_i < e (1 + L_i / L_0); flank levers differ by less than a factor 2,
so points open by more than CANDIDATE_REACH e are left out, and so are those whose clearance moves
faster than the offset (it jumps between features: not first order) and those with a lever below
CANDIDATE_LEVER_FRACTION r_G (on the turn from the flank to the FS tip land, where the clearance
bends with the output's turn: a closing extrapolated along L_i is far off). With column 0 alone
(no offsets) this is the one-contact model.

Why: near the major axis of the as-built example the teeth touch along a nearly conformal stretch of
the flank, and the 5 um CS runout tilts it: tooth 116 at WG 157.3 deg (2 steps) closes at FS sample
199 where the table's contact is sample 98, at -16.14 arcsec (a brute-force scan of the output turn),
where the one-contact rule said -11.48.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from strainwave.asbuilt.solver import sample_clearances

#: Flank contacts' lever arms differ by less than this factor (29 to 53 mm/rad on the paper's drive): the
#: bound behind the candidates' reach and the table's position screen (asbuilt.turn._screened).
LEVER_RATIO = 2.0
#: An FS sample is a candidate where its clearance at the first closing is within this many times the
#: largest ring offset (module doc: 1 + L_i / L_0 < 3).
CANDIDATE_REACH = 1 + LEVER_RATIO
#: Candidates kept per flank besides the first contact at the most (those closing first at the most
#: trial offsets).
CANDIDATES = 4
#: Directions of the trial offsets (of the largest size) at which the candidates are picked.
TRIAL_DIRECTIONS = 16
#: Samples each side of the first contact's sample left to it (column 0 holds that contact exactly; a
#: sample next to it reads the clearance of the same contact, less well).
FIRST_CONTACT_SAMPLES = 6
#: A candidate's lever is at least this fraction of r_G (module doc). The example's first contacts have
#: 0.74-0.95 r_G; at 0.6 a point near the FS tip (0.62 r_G) that 12 um of runout pushes into the CS
#: root round closed 13 arcsec early against the exact solve; at 0.5 the example's TE p-p read 22.99
#: (exact 24.43); 0.65 and 0.7 alike (docs/asbuilt.md).
CANDIDATE_LEVER_FRACTION = 0.65
#: A distance moves by at most the offset: a clearance moving faster (|G| > 1 + this) jumps between features.
LIPSCHITZ_SLACK = 0.05


@dataclass(frozen=True)
class Contacts:
    """A flank's candidate contacts at each tooth position: column 0 the first to close, the others
    NaN where there is none (module doc)."""

    delta: np.ndarray       #: (n, k) closing angle of each contact alone (rad; the left flank's <= 0)
    lever: np.ndarray       #: (n, k) mm/rad, at its closing
    gradient: np.ndarray    #: (n, k, 2, 2) d(clearance)/d(offset), per axis and side (levers.contact_rates)
    margin: np.ndarray      #: (n, k) mm: how far the contact lies within its regime (levers.contact_rates'
                            #: reach; inf: unbounded)
    margin_gradient: np.ndarray     #: (n, k, 2) its offset gradient

    def __getitem__(self, index) -> Contacts:
        return Contacts(self.delta[index], self.lever[index], self.gradient[index], self.margin[index],
                        self.margin_gradient[index])


def offset_size(errors) -> float:
    """The largest offset of the FS ring from the CS axis (mm; 0 without offsets: the first contact alone)."""
    return errors.wg_runout + errors.cs_runout + errors.misalignment


def flank_contacts(gear, body, psi, offset, mirror: bool, delta, lever, gradient, reach, first, carrying,
                   size: float, cs_pitch_radius: float, h: float = 1e-7, h_offset: float = 1e-4) -> Contacts:
    """The candidate contacts of flanks closing at ``delta`` (> 0, NaN open; the mirrored flank's > 0)
    whose first contact, at FS sample ``first``, has ``lever``, ``gradient`` and ``reach`` (margin,
    its gradient: levers.contact_rates; the others' margins are unbounded), for ring offsets up
    to ``size`` (mm; module doc): column 0 that contact; the others FS samples (of the ``carrying``
    ones) that close first under some offset of that size (tried in TRIAL_DIRECTIONS directions), each
    with its clearance g, lever L (central differences over ``h`` rad) and offset gradient G (one-sided
    per axis and side over ``h_offset`` mm, as levers.contact_rates) at ``delta``, closing alone at
    delta + g / L; the CANDIDATES that win at the most trial offsets are kept. Left out: samples within
    FIRST_CONTACT_SAMPLES of the first contact, open by more than CANDIDATE_REACH ``size``, with a
    lever below CANDIDATE_LEVER_FRACTION ``cs_pitch_radius`` (r_G), or whose clearance moves by more
    than the offset (|G| > 1 + LIPSCHITZ_SLACK)."""
    n = len(body)
    out = Contacts(np.full((n, 1 + CANDIDATES), np.nan), np.full((n, 1 + CANDIDATES), np.nan),
                   np.full((n, 1 + CANDIDATES, 2, 2), np.nan), np.full((n, 1 + CANDIDATES), np.inf),
                   np.zeros((n, 1 + CANDIDATES, 2)))
    out.delta[:, 0], out.lever[:, 0], out.gradient[:, 0] = delta, lever, gradient
    out.margin[:, 0], out.margin_gradient[:, 0] = reach
    ok = np.nonzero(np.isfinite(delta))[0]
    if size <= 0 or not ok.size:
        return out
    b, p, o, d0 = body[ok], psi[ok], offset[ok], delta[ok]

    def gap(off, x):
        return sample_clearances(gear, b, p, off, mirror, x)[0]

    g = gap(o, d0)
    L = (gap(o, d0 - h) - gap(o, d0 + h)) / (2 * h)
    G = np.empty(g.shape + (2, 2))
    for axis in (0, 1):
        step = np.zeros_like(o)
        step[:, axis] = h_offset
        G[..., axis, 0] = (gap(o + step, d0) - g) / h_offset
        G[..., axis, 1] = (g - gap(o - step, d0)) / h_offset
    samples = np.arange(g.shape[1])[None, :]
    valid = (carrying[ok] & (np.abs(samples - first[ok, None]) > FIRST_CONTACT_SAMPLES) & (g < CANDIDATE_REACH * size)
             & (L >= CANDIDATE_LEVER_FRACTION * cs_pitch_radius)
             & np.all(np.abs(G) <= 1 + LIPSCHITZ_SLACK, axis=(2, 3)))
    # Each trial offset's first closer, column 0 (the first contact) against every valid sample.
    angle = 2 * np.pi * np.arange(TRIAL_DIRECTIONS) / TRIAL_DIRECTIONS
    trial = size * np.stack([np.sin(angle), np.cos(angle)], axis=-1)          # (t, 2)
    rows = np.arange(ok.size)
    wins = np.zeros(g.shape, dtype=int)
    for dx, dy in trial:
        def shift(grad):
            return (grad[..., 0, 0 if dx >= 0 else 1] * dx + grad[..., 1, 0 if dy >= 0 else 1] * dy)
        own = d0 + shift(gradient[ok]) / lever[ok]
        each = np.where(valid, d0[:, None] + (g + shift(G)) / np.where(valid, L, 1.0), np.inf)
        k = np.argmin(each, axis=1)
        beats = each[rows, k] < own
        wins[rows[beats], k[beats]] += 1
    # The samples that win most often (those closing first at some trial offset), each its own candidate.
    order = np.argsort(-wins, axis=1, kind="stable")[:, :CANDIDATES]
    for slot in range(CANDIDATES):
        k = order[:, slot]
        has = wins[rows, k] > 0
        put, k = ok[has], k[has]
        out.delta[put, 1 + slot] = d0[has] + g[has, k] / L[has, k]
        out.lever[put, 1 + slot] = L[has, k]
        out.gradient[put, 1 + slot] = G[has, k]
    return out


def offset_closings(contacts: Contacts, turn, d, mirror: bool):
    """Closing angles under a small FS ring offset ``d`` (mm, (..., 2)), first order (module doc), and
    the lever of the contact that closes: each contact i closes where f_i - L_i (delta - delta_i) +
    G_i . d = 0, G_i (the table tooth's, per axis, for a positive and a negative offset) with d turned
    from the table's tooth to this one by ``turn`` (rad: their body-angle difference); each axis
    takes the side of its sign. A contact whose margin (``contacts.margin`` + its gradient . d) falls
    below 0 is gone (the FS tip corner passed inside the CS tip circle: levers.contact_rates). The
    flank closes at the first of them (the right flank's smallest, the left flank's largest delta)."""
    c, s = np.cos(turn)[..., None], np.sin(turn)[..., None]
    # The offset in the table tooth's frame: d turned back by -turn (y towards x positive).
    dx = d[..., :1] * c - d[..., 1:] * s
    dy = d[..., :1] * s + d[..., 1:] * c
    g = contacts.gradient
    gx = np.where(dx >= 0, g[..., 0, 0], g[..., 0, 1])
    gy = np.where(dy >= 0, g[..., 1, 0], g[..., 1, 1])
    shift = (gx * dx + gy * dy) / contacts.lever
    # The left flank's gradient is taken with the offset applied before the mirror image.
    each = contacts.delta - shift if mirror else contacts.delta + shift
    m = contacts.margin_gradient
    each = np.where(contacts.margin + m[..., 0] * dx + m[..., 1] * dy >= 0, each, np.nan)
    # The first to close; a flank none of whose contacts closes stays open (NaN).
    key = np.where(np.isfinite(each), -each if mirror else each, np.inf)
    first = np.argmin(key, axis=-1)[..., None]
    return (np.take_along_axis(each, first, axis=-1)[..., 0],
            np.take_along_axis(contacts.lever, first, axis=-1)[..., 0])
