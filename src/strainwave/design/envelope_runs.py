"""The design's envelopes (Eq. 5) over the phi grid of its :class:`~strainwave.design.pipeline.Accuracy`,
and the windows of phi on which the gap-sensitivity runs solve them.

No equations of their own: :func:`envelopes_of` places the grids (phi from the envelope step, u rows
by the envelope spacing on each FS segment) and hands every segment of every (FS tooth, motion) pair
to :func:`strainwave.meshing.envelope.envelope_batch` in one batch, with the FS tip corner's path
(:func:`strainwave.meshing.envelope.corner_path`). :func:`gap_window` is the stretch of the motion
in which E_A and E_D (meshing/double_envelope.py) form on the rays the gap compares: a 0.1 % change
of r or w_0 moves them by far less than its margin, so the sensitivity runs need no more.
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.geometry.curves import sample_count
from strainwave.meshing.double_envelope import ADDENDUM_SOURCES, BOTH_SIDES, DEDENDUM_SOURCES, SMOOTH_ADDENDUM_SOURCES
from strainwave.meshing.envelope import Branch, corner_path, envelope_batch
from strainwave.meshing.roots import shifted_grid


def envelopes_of(pairs, accuracy, sources=None,
                 phi_range: tuple[float, float] | dict = (-math.pi / 2, math.pi / 2)) -> list[list[Branch]]:
    """:func:`envelopes` of several (FS tooth, motion) ``pairs`` at once, solved together (one list each).

    ``phi_range`` may instead give each FS part its own range ({source: (lo, hi)}, one for every part
    solved): each part is then solved on those nodes of the grid over all the ranges that fall in its
    own (and one more either side), so its points are the ones that grid gives (a branch that leaves
    the range ends at its edge). The sensitivity runs' E_A and E_D are formed in different stretches
    of the motion (:func:`gap_window`). ``accuracy`` is the design's
    :class:`~strainwave.design.pipeline.Accuracy` (its envelope phi step, u spacing and grid shift).
    """
    ranges = list(phi_range.values()) if isinstance(phi_range, dict) else [phi_range]
    lo, hi = min(r[0] for r in ranges), max(r[1] for r in ranges)
    n_phi = int(round(math.degrees(hi - lo) / accuracy.envelope_phi_step_deg)) + 1
    phi = shifted_grid(lo, hi, n_phi, accuracy.grid_shift)
    parts = {}          # (lo, hi): its nodes of phi, one array for every part with that range

    def grid_of(source):
        a, b = phi_range[source] if isinstance(phi_range, dict) else (lo, hi)
        if (a, b) not in parts:
            parts[a, b] = phi[max(0, int(phi.searchsorted(a)) - 1):int(phi.searchsorted(b, "right")) + 1]
        return parts[a, b]

    jobs, owner = [], []
    for k, (fs, motion) in enumerate(pairs):
        for seg in fs.segments:
            if sources is None or seg.name in sources:
                jobs.append((seg, motion, sample_count(seg, accuracy.envelope_u_spacing, minimum=8), grid_of(seg.name)))
                owner.append(k)
    states = {}         # each motion's state on each grid, filled by envelope_batch: the corner's path shares it
    out = [[] for _ in pairs]
    for k, branches in zip(owner, envelope_batch(jobs, u_shift=accuracy.grid_shift, grid_states=states)):
        out[k] += branches
    if sources is None or "FS tip corner" in sources:
        grid = grid_of("FS tip corner")
        for k, (fs, motion) in enumerate(pairs):
            last = fs.flank[-1]
            normals = (last.normal(last.u_end), fs.tip_land.normal(fs.tip_land.u_start))
            out[k].append(corner_path(fs.corner, normals, motion, grid, state=states.get((id(motion), id(grid)))))
    return out


def envelopes(fs, motion, accuracy, sources=None,
              phi_range: tuple[float, float] = (-math.pi / 2, math.pi / 2)) -> list[Branch]:
    """Every envelope branch of the FS outline and the tip corner's path over ``phi_range`` (rad).

    The full range [-90, 90] deg is the FS tooth's passage through one CS space; ``sources`` limits
    the FS parts (by name, ``"FS tip corner"`` for the corner's path).
    """
    return envelopes_of([(fs, motion)], accuracy, sources, phi_range)[0]


#: The FS parts whose envelopes the double-envelope gap compares (E_A and E_D, see checks).
GAP_SOURCES = ADDENDUM_SOURCES + DEDENDUM_SOURCES


def gap_window(branches, zone, r_high: float, margin: float = math.radians(5.0)) -> dict:
    """phi range (rad) of each FS part whose envelope the gap compares ({source: (lo, hi)}): that of its
    group's points (E_A: FS addendum and tip corner; E_D) on the rays the gap compares (``zone``, the
    base design's :class:`ZoneSamples` with the tip corner), widened.

    A 0.1 % change of r or w_0 moves these branches by far less than the margin, so the sensitivity
    runs solve each envelope on its group's window only: E_A and E_D are formed in different stretches
    of the motion (on the example phi 24-68 and 0-34 deg; one window over both, -4.6-72.8 deg, traced
    half as many points again). The inner envelope of a ray may lie well below the zone (by the gap
    itself): the windows reach down to the lowest R either envelope has on the rays.
    """
    whole = (-math.pi / 2, math.pi / 2)
    if zone is None or not zone.theta.size:
        return dict.fromkeys(GAP_SOURCES, whole)
    # Points on (or near) the rays the gap compares: the polar-angle range of the comparison, widened.
    t_lo, t_hi = zone.theta.min(), zone.theta.max()
    widen = 0.5 * (t_hi - t_lo) + 1e-4
    r_low = min(zone.radius_a.min(), zone.radius_d.min())
    out = {}
    for group in (ADDENDUM_SOURCES, DEDENDUM_SOURCES):
        phis = [np.empty(0)]
        for b in branches:
            if b.source in group:
                R = np.hypot(b.point[:, 0], b.point[:, 1])
                th = np.arctan2(b.point[:, 0], b.point[:, 1])
                near = (R >= r_low - 0.05) & (R <= r_high + 0.05) & (th >= t_lo - widen) & (th <= t_hi + widen)
                phis.append(b.phi[near])
        phi = np.concatenate(phis)
        if phi.size:
            window = (max(-math.pi / 2, float(phi.min()) - margin), min(math.pi / 2, float(phi.max()) + margin))
        out.update(dict.fromkeys(group, window if phi.size else whole))
    return out


def gap_jobs(cands, corner_sides=BOTH_SIDES) -> list:
    """E_A (smooth FS addendum) against E_D, and E_A extended by the tip corner's path against E_D (its
    extremes ``corner_sides``): two jobs of :func:`~strainwave.meshing.double_envelope.zone_samples`."""
    return [(cands, SMOOTH_ADDENDUM_SOURCES, BOTH_SIDES), (cands, ADDENDUM_SOURCES, corner_sides)]
