"""Contact and clearance over the quarter wave: the near-contact intervals and the clearance extremes.

No equations of the paper: the clearance at each phi is :mod:`strainwave.meshing.contact`'s (the
tooth's, both flanks); here it is sampled on the phi grid of the quarter wave phi in [0, 90 deg], the
ends of the near-contact intervals (the clearance crossing the near-contact tolerance) are root-solved
(:func:`strainwave.meshing.roots.solve_bracketed`), and the smallest clearance over the whole motion and
the largest while meshing (phi up to the meshing start) are refined over phi from their best grid
samples by zooming samples (:func:`strainwave.meshing.roots.maximise_zoom`) of the clearance solved
over the FS outline (:func:`strainwave.meshing.contact.tooth_outline_clearance`), so neither moves
with the phi grid. Their angles are angles at which the extremes are reached (docs/figures.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.meshing.contact import Clearance, clearance, tooth_clearance, tooth_outline_clearance
from strainwave.meshing.roots import maximise_zoom, shifted_grid, solve_bracketed


#: The clearance extremes over phi (:func:`meshing`) stop zooming where the best exact value's neighbours
#: are within this of it (mm; :func:`maximise_zoom`'s ``ftol``): the clearance is flat there.
EXTREME_TOLERANCE = 1e-12


@dataclass(frozen=True)
class Meshing:
    """Contact and clearance over the quarter wave phi in [0, 90 deg] (angles in rad, lengths in mm).

    ``meshing_start`` and ``contact_intervals`` are conjugate contact (:mod:`strainwave.meshing.conjugate`);
    ``near_contact_intervals`` is the backlash view: phi where the tooth clearance is at most
    ``near_contact_tolerance``. ``min_clearance`` and ``max_clearance_in_meshing`` are the extremes;
    their ``*_phi`` are angles at which they are reached: where the clearance is within 1e-9 mm of
    the extreme over a range of phi (flat, as over a contact zone), any angle of it is correct.
    """

    phi: np.ndarray             # quarter-wave grid
    clearance: np.ndarray       # tooth clearance: min of right flank at +phi and -phi
    right: Clearance
    left: Clearance             # right flank at -phi, i.e. the left flank at +phi by symmetry
    meshing_start: float        # largest phi with conjugate contact (rad), nan if none
    contact_intervals: list     # conjugate contact [(a, b)]
    contact_share: float        # share of [0, pi/2] in conjugate contact
    near_contact_tolerance: float
    near_contact_intervals: list
    near_contact_share: float
    min_clearance: float
    min_clearance_phi: float    # an angle at which min_clearance is reached (within 1e-9 mm: docs/figures.md)
    min_clearance_part: str     # FS part and CS-frame R of the sampled point nearest the CS at that angle
    min_clearance_radius: float
    max_clearance_in_meshing: float
    max_clearance_in_meshing_phi: float     # likewise an angle at which it is reached


def _runs(phi, inside, edges):
    """Intervals of ``inside`` on the grid ``phi``, with the solved ``edges`` {grid index: root}."""
    runs = []
    start = float(phi[0]) if inside[0] else None
    for j in range(len(phi) - 1):
        if j in edges:
            if inside[j]:
                runs.append((start, edges[j]))
                start = None
            else:
                start = edges[j]
    if start is not None:
        runs.append((start, float(phi[-1])))
    return runs


def meshing(fs_samples, motion, wall, tip_theta: float, half_pitch_angle: float, phi_step: float,
            near_tolerance: float, meshing_start: float | None = None, contact_intervals: list | None = None,
            grid_shift: float = 0.0) -> Meshing:
    """Clearance over the quarter wave on a grid of ``phi_step`` (rad), near-contact limits solved.

    ``meshing_start`` and ``contact_intervals`` (conjugate contact) are taken as given; left out (a pair
    that is not conjugate, e.g. as built), they are the near-contact ones. Every boundary of
    a near-contact interval (the tooth clearance crossing ``near_tolerance``) is root-solved between its
    grid neighbours; the smallest clearance and the largest clearance while meshing (phi up to the
    meshing start) are refined from their best samples by zooming samples (:func:`maximise_zoom`),
    each stopping where the exact values are flat to EXTREME_TOLERANCE (then any angle there reaches
    the extreme: the reported angle is one of them).
    """
    n = int(round((math.pi / 2) / phi_step)) + 1
    phi = shifted_grid(0.0, math.pi / 2, n, grid_shift)
    # A given meshing start is sampled with the grid (the largest clearance while meshing is sought up
    # to it): one clearance call for both; rows are independent, so the values are those of two calls.
    start = [meshing_start] if meshing_start is not None and math.isfinite(meshing_start) else []
    m = n + len(start)
    both = clearance(fs_samples, motion, wall, np.concatenate([phi, start, -phi, np.negative(start)]), tip_theta,
                     half_pitch_angle)
    right = Clearance(*(getattr(both, f)[:n] for f in Clearance.__dataclass_fields__))
    left = Clearance(*(getattr(both, f)[m:m + n] for f in Clearance.__dataclass_fields__))
    tooth = np.minimum(right.clearance, left.clearance)
    at_start = np.minimum(both.clearance[n:m], both.clearance[m + n:])

    def tooth_at(x):
        return tooth_clearance(fs_samples, motion, wall, tip_theta, half_pitch_angle, x)

    solved = {}

    def exact_at(x):
        # The extremes are solved over the FS outline too, not read on its samples. Each phi once: a
        # zoom round's bracket ends are samples of the round before.
        x = np.asarray(x, dtype=float).ravel().tolist()
        todo = sorted({v for v in x if v not in solved})
        if todo:
            solved.update(zip(todo, tooth_outline_clearance(fs_samples, motion, wall, tip_theta, half_pitch_angle,
                                                            np.array(todo)).tolist()))
        return np.array([solved[v] for v in x])

    near = tooth <= near_tolerance
    flips = np.nonzero(near[1:] != near[:-1])[0]
    edges = {}
    if flips.size:
        roots = solve_bracketed(lambda x, _open: tooth_at(x) - near_tolerance, phi[flips], phi[flips + 1],
                                tooth[flips] - near_tolerance, tooth[flips + 1] - near_tolerance, xtol=1e-9,
                                indexed=True)
        edges = dict(zip(flips.tolist(), roots.tolist()))
    near_runs = _runs(phi, near, edges)
    if meshing_start is None:
        contact_intervals = near_runs
        meshing_start = near_runs[-1][1] if near_runs else float("nan")
    share = sum(b - a for a, b in contact_intervals) / (math.pi / 2)
    # Both extremes zoom together (one outline solve per round for both): the smallest clearance over
    # the whole motion (both flanks) from its best sample, and the largest clearance while meshing,
    # phi in [0, meshing start], from its best sample (the peak may sit on a kink, where the closest FS
    # point changes); each round takes 17 samples between the best one's neighbours (to 1/512 of the
    # grid step after three rounds), and an extreme stops where its samples are flat (a contact zone).
    j = int(np.argmin(tooth))
    lo, hi, sign = [phi[max(j - 1, 0)]], [phi[min(j + 1, n - 1)]], [-1.0]
    if math.isfinite(meshing_start):
        grid = np.append(phi[phi < meshing_start], meshing_start)
        if not at_start.size:
            at_start = tooth_at(np.array([meshing_start]))
        vals = np.append(tooth[phi < meshing_start], at_start)
        k = int(np.argmax(vals))
        lo, hi, sign = lo + [grid[max(k - 1, 0)]], hi + [grid[min(k + 1, grid.size - 1)]], sign + [1.0]
    sign = np.array(sign)
    best_phi, best = maximise_zoom(lambda z, rows: sign[rows, None] * exact_at(z).reshape(z.shape), lo, hi,
                                   ftol=EXTREME_TOLERANCE)
    min_phi, min_c = float(best_phi[0]), float(-best[0])
    max_in, max_phi = (float(best[1]), float(best_phi[1])) if sign.size > 1 else (float("nan"), float("nan"))
    at = clearance(fs_samples, motion, wall, np.array([min_phi, -min_phi]), tip_theta, half_pitch_angle)
    side = int(np.argmin(at.clearance))
    return Meshing(phi, tooth, right, left, meshing_start, list(contact_intervals), share, near_tolerance,
                   near_runs, sum(b - a for a, b in near_runs) / (math.pi / 2), min_c, min_phi,
                   str(at.part[side]), float(at.radius[side]), max_in, max_phi)
