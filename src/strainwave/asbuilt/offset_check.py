"""The first-order ring-offset model checked against exact closing solves (``offset_model_check`` of
``strainwave analyse``), and the exact solve with the offsets that the check and ``--offsets exact``
(:mod:`strainwave.asbuilt.exact`) share.

At a few generator steps (:func:`check_rows`: evenly spread, and those of the sampled TE extremes)
every tooth the model closes is solved again by the closing-angle search with the ring offset d(psi)
in its pose (:func:`strainwave.asbuilt.turn.torque_closing_angles`, from the model's closing), and the
model's closings and TE are compared with the exact ones, like for like (:func:`check_offsets`). No
further equations here: the poses are :mod:`strainwave.asbuilt.pose`'s.
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.asbuilt.pose import Gear, cs_offset, ideal_output
from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION, Turn, torque_closing_angles


def check_rows(turn: Turn, count: int) -> np.ndarray:
    """Steps of the turn at which :func:`check_offsets` solves exactly: ``count`` evenly spread, and
    those of the sampled extremes of TE+ and TE- (the TE p-p rests on them, and there the first
    closer is the tooth the offset moves most: on the as-built example at 2 steps the even three
    found 0.19 arcsec of difference, the extremes' steps 4.88, the worst of every step of the turn)."""
    even = np.linspace(0, turn.psi.size, count, endpoint=False).astype(int)
    extreme = [np.argmin(turn.drive), np.argmax(turn.drive), np.argmin(turn.reverse), np.argmax(turn.reverse)]
    return np.unique(np.concatenate([even, extreme]))


def exact_closings(gear: Gear, drive, psi, offset, mirror: bool, model, lever):
    """One flank's closings solved exactly with the ring offsets ``offset`` (n, 2) at generator angles
    ``psi`` (n,), from the model's closings ``model`` (n, Z_R; the teeth where it is finite) with its
    levers ``lever`` as the search's slopes (:func:`torque_closing_angles`): the closings (n, Z_R),
    signed as ``model``, NaN elsewhere and where the exact solve finds no torque-carrying closing; and
    the solve (its pose arguments, closings, closest and carrying samples) for the contact's rates."""
    rows, teeth = np.nonzero(np.isfinite(model))
    body = 2 * math.pi * teeth / drive.flexspline_teeth + ideal_output(psi[rows], drive)
    sign = -1.0 if mirror else 1.0
    at = (gear, body, psi[rows], offset[rows], mirror)
    delta, closest, carrying, _ = torque_closing_angles(*at, sign * model[rows, teeth], lever[rows, teeth],
                                                        RADIAL_LEVER_FRACTION * drive.cs_pitch_radius)
    closing = np.full(np.shape(model), np.nan)
    closing[rows, teeth] = sign * delta
    return closing, (at, delta, closest, carrying, rows, teeth)


def check_offsets(gear: Gear, drive, errors, turn: Turn, count: int = 3) -> dict:
    """The first-order offset model against exact closing solves at the steps :func:`check_rows` picks
    (``count`` evenly spread and those of the TE extremes).

    The exact solve starts at each tooth the model closes. Teeth it finds no torque-carrying closing
    for (``jammed_teeth``: the flank stays open within the search, or touches only radially, as the
    FS tip jammed in the CS root) differ in status; the rest (``compared_teeth``) close in both, and
    the differences are over them alone, like for like: the largest of any tooth's closing angle, and
    of TE+ and TE- (rad), the first to close among the compared teeth in the model against the same
    in the exact solves. A jammed tooth that closes first in the model sets the model's TE but not the
    exact one: ``jammed_first`` counts those (angle, flank) checks and ``te_jammed_rad`` is the largest
    move of the model's TE by them (0 where none). A check at which the model closes teeth but the
    exact solve none (``unmatched``) has no TE to compare: its model TE rests wholly on teeth the exact
    solve drops. Where no tooth closes in the exact solves at all there is nothing to compare, and the
    differences are None (not measured), never a NaN or a zero.
    """
    rows = check_rows(turn, count)
    worst_te, worst_tooth, jammed, compared, jammed_first, te_jammed, unmatched = None, None, 0, 0, 0, 0.0, 0
    for row in rows:
        psi = turn.psi[row:row + 1]
        offset = cs_offset(errors, psi)
        for mirror, model, lever in ((False, turn.plus[row], turn.lever_plus[row]),
                                     (True, turn.minus[row], turn.lever_minus[row])):
            sel = np.nonzero(np.isfinite(model))[0]
            exact = exact_closings(gear, drive, psi, offset, mirror, model[None], lever[None])[0][0, sel]
            model = model[sel]
            ok = np.isfinite(exact)
            jammed += int(np.count_nonzero(~ok))
            if not ok.any():
                unmatched += int(sel.size > 0)
                continue
            compared += int(np.count_nonzero(ok))
            worst_tooth = max(worst_tooth or 0.0, float(np.max(np.abs(exact[ok] - model[ok]))))
            first = np.max if mirror else np.min        # TE-: the last to open; TE+: the first to close
            worst_te = max(worst_te or 0.0, abs(float(first(exact[ok]) - first(model[ok]))))
            moved = abs(float(first(model) - first(model[ok])))
            jammed_first += int(moved > 0.0)
            te_jammed = max(te_jammed, moved)
    return {"te_rad": worst_te, "tooth_rad": worst_tooth, "jammed_teeth": jammed, "compared_teeth": compared,
            "jammed_first": jammed_first, "te_jammed_rad": te_jammed, "unmatched": unmatched,
            "psi_deg": [math.degrees(float(turn.psi[r])) for r in rows]}
