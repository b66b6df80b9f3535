"""The FS ring offsets solved exactly at every generator step (``strainwave analyse --offsets exact``),
and the figures of the offsets either way (the first-order model's check, or the exact solves').

The first-order model (:mod:`strainwave.asbuilt.offsets`) moves each table closing by G . d / L; where
its check (:func:`strainwave.asbuilt.offset_check.check_offsets`) finds it off, the turn can be solved again
with the offset itself: at each generator step psi_k every tooth the model closes is solved by the
closing-angle search with the ring offset d(psi_k) in its pose
(:func:`strainwave.asbuilt.turn.torque_closing_angles`, over every FS sample, from the model's closing: the check's own solve), and
its lever arm is taken at the contact found (:func:`strainwave.asbuilt.levers.contact_rates`, as in
the table). Teeth the model leaves open (beyond the table's screen) are not solved; a tooth the
exact solve finds no torque-carrying closing for (the flank stays open within the search, or the FS
tip jammed radially in the CS root) closes nothing (``jammed``). The closings are the search's
(to 1e-11 mm of clearance over the FS samples), not polished on the exact outline: with no offset they
differ from the table's polished closings by up to 4.2e-7 rad (0.087 arcsec) on the as-built example
(docs/asbuilt.md).
"""

from __future__ import annotations


import numpy as np

from strainwave.asbuilt import ARCSEC
from strainwave.asbuilt.levers import contact_rates
from strainwave.asbuilt.pose import cs_offset
from strainwave.asbuilt.offset_check import check_offsets, exact_closings
from strainwave.asbuilt.turn import POLISH_WINDOW, Turn, turn_of

#: The first-order offset model (runout, misalignment) is reliable where its TE differs from exact
#: closing solves by at most this share of the TE p-p, or by the floor (arcsec): 5 um of CS runout
#: alone, 0.24 of 17.2, passes; the S-tooth with the as-built example's errors (68 of 79: contacts the
#: offset moves between features) does not, and its figures are then said to be unreliable
#: (docs/asbuilt.md).
OFFSET_MODEL_SHARE = 0.1
OFFSET_MODEL_FLOOR_ARCSEC = 0.5


def exact_flank(gear, drive, psi, offset, mirror: bool, model, lever):
    """One flank's exact closings (rad, signed as ``model``) and levers at generator angles ``psi``
    (n,) with the ring offsets ``offset`` (n, 2), for the teeth whose model closings ``model`` (n,
    Z_R) are finite (:func:`~strainwave.asbuilt.offset_check.exact_closings`, the check's own solve); NaN
    elsewhere and where the exact solve finds no closing."""
    closing, solve = exact_closings(gear, drive, psi, offset, mirror, model, lever)
    at, delta, closest, carrying, rows, teeth = solve
    # The contact (and its lever) located as the table's: around the closest sample, POLISH_WINDOW each side.
    last = len(gear.pair.samples.points) - 1
    window = np.clip(closest[:, None] + np.arange(-POLISH_WINDOW, POLISH_WINDOW + 1), 0, last)
    levers = np.full(model.shape, np.nan)
    levers[rows, teeth] = contact_rates(*at, delta, window, carrying=carrying)[0]
    return closing, levers


def exact_turn(gear, drive, errors, turn: Turn, chunk: int = 16) -> tuple[Turn, int]:
    """``turn`` (the first-order model's) solved again exactly with the ring offsets at every step
    (module doc), ``chunk`` steps at a time: (the exact turn, tooth closings the exact solve did not
    find)."""
    offset = cs_offset(errors, turn.psi)
    plus, minus = np.full(turn.plus.shape, np.nan), np.full(turn.minus.shape, np.nan)
    lever_p, lever_m = np.full(turn.plus.shape, np.nan), np.full(turn.minus.shape, np.nan)
    for start in range(0, turn.psi.size, chunk):
        k = slice(start, start + chunk)
        plus[k], lever_p[k] = exact_flank(gear, drive, turn.psi[k], offset[k], False, turn.plus[k], turn.lever_plus[k])
        minus[k], lever_m[k] = exact_flank(gear, drive, turn.psi[k], offset[k], True, turn.minus[k],
                                           turn.lever_minus[k])
    jammed = int(np.count_nonzero(np.isfinite(turn.plus) & ~np.isfinite(plus))
                 + np.count_nonzero(np.isfinite(turn.minus) & ~np.isfinite(minus)))
    exact = turn_of(turn.psi, plus, minus, lever_p, lever_m, turn.engaged_clearance, turn.table,
                    "in the exact solves with the ring offsets")
    return exact, jammed


def _arcsec(rad):
    """An angle in arcsec, None (not measured) kept as None."""
    return None if rad is None else rad * ARCSEC


def offset_figures(gear, design, turn: Turn, figures: dict, jammed: int | None) -> dict:
    """How the ring offsets entered (``offsets_mode``: "first-order", "exact", None without offsets) and
    their figures: the first-order model's check against exact solves (``offset_model_check``,
    :func:`strainwave.asbuilt.offset_check.check_offsets`), or, where the turn was solved exactly (``jammed``
    not None: its tooth closings not found), that count; and the smallest root clearance over the turn.
    ``figures`` holds the TE p-p already (the check's bound is a share of it)."""
    errors = design.errors
    if not errors.offsets:
        return {"offsets_first_order": False, "offsets_mode": None}
    out = {"offsets_first_order": jammed is None, "offsets_mode": "first-order" if jammed is None else "exact"}
    if jammed is not None:
        out["offsets_exact_teeth_not_closing"] = jammed
    else:
        chk = check_offsets(gear, design.drive, errors, turn)
        # None where no tooth closes in the exact solves: nothing to compare (not a zero difference).
        te, te_jammed = _arcsec(chk["te_rad"]), _arcsec(chk["te_jammed_rad"])
        pp = max(figures["transmission_error_pp_arcsec"], figures["transmission_error_reverse_pp_arcsec"])
        bound = max(OFFSET_MODEL_SHARE * pp, OFFSET_MODEL_FLOOR_ARCSEC)
        # Reliable where the model agrees with the exact solves on the teeth both close, the teeth only
        # the model closes do not move its TE by more either, and every check had a TE to compare.
        out["offset_model_check"] = {"te_arcsec": te, "tooth_arcsec": _arcsec(chk["tooth_rad"]),
                                     "jammed_teeth": chk["jammed_teeth"], "compared_teeth": chk["compared_teeth"],
                                     "jammed_first": chk["jammed_first"], "te_jammed_arcsec": te_jammed,
                                     "checks_without_exact_closing": chk["unmatched"], "psi_deg": chk["psi_deg"],
                                     "bound_arcsec": bound,
                                     "reliable": (te is not None and te <= bound and te_jammed <= bound
                                                  and chk["unmatched"] == 0)}
    # The FS tip against the CS root at both ends of the major axis, the ring offset along it.
    d = cs_offset(errors, turn.psi)
    along = np.abs(d[:, 0] * np.sin(turn.psi) + d[:, 1] * np.cos(turn.psi))
    out["root_clearance_min_um"] = figures["root_clearance_um"] - float(along.max()) * 1e3
    return out
