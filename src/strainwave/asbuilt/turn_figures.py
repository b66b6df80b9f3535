"""The figures of a solved turn (:class:`strainwave.asbuilt.turn.Turn`) as ``strainwave analyse`` reports
them: dead band, interference, engaged teeth and the sampled TE (:func:`turn_figures`), the TE p-p from
its extremes refined between the samples (:func:`te_figures`, :mod:`strainwave.asbuilt.extremes`) or,
for the exact turn, from the samples (:func:`sampled_te_figures`), and the smallest tooth backlash
(:func:`tooth_backlash_figures`). Angles at the output in arcseconds; the equations are
:mod:`strainwave.asbuilt.turn`'s.
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.asbuilt import ARCSEC
from strainwave.asbuilt.extremes import JUMP_RAD, extremes
from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION, Turn

def turn_figures(turn: Turn, cs_pitch_radius: float, interference_tolerance: float) -> dict:
    b = turn.backlash
    overlap = max(0.0, -float(b.min())) * cs_pitch_radius          # mm along the CS pitch circle
    return {
        # A negative dead band is interference: the rigid drive cannot take these errors without
        # elastic deflection (preload). A CS thinned by t opens every tooth by t / r_G (docs/asbuilt.md),
        # so t = -min(backlash) r_G clears it to first order. The ideal zero-backlash pair closes both
        # flanks at once, and its dead band comes out picometres either side of zero: an overlap counts
        # as interference beyond [analysis] interference_tolerance, as the design's own check does.
        "interference_as_built": bool(overlap > interference_tolerance),
        "interference_tolerance_um": interference_tolerance * 1e3,
        "cs_thickness_allowance_to_clear_um": overlap * 1e3,
        # The engineering bound behind every closing (turn.RADIAL_LEVER_FRACTION): a contact whose normal
        # has less lever about the CS axis is radial, carries no torque and closes no flank.
        "radial_lever_limit_mm_per_rad": RADIAL_LEVER_FRACTION * cs_pitch_radius,
        "backlash_min_arcsec": float(b.min() * ARCSEC),
        "backlash_max_arcsec": float(b.max() * ARCSEC),
        "lost_motion_arcsec": float(b.mean() * ARCSEC),
        "engaged_teeth_min": int(turn.engaged_plus.min()),
        "engaged_teeth_max": int(turn.engaged_plus.max()),
        "engaged_teeth_reverse_min": int(turn.engaged_minus.min()),
        "engaged_teeth_reverse_max": int(turn.engaged_minus.max()),
        "transmission_error_pp_sampled_arcsec": float(np.ptp(turn.drive) * ARCSEC),
        "transmission_error_reverse_pp_sampled_arcsec": float(np.ptp(turn.reverse) * ARCSEC),
        "transmission_error_mean_arcsec": float(turn.drive.mean() * ARCSEC),
    }


def te_figures(gear, drive, errors, turn: Turn) -> dict:
    """TE p-p of both sides from their extremes refined between the samples (asbuilt.extremes), each
    extreme with its generator angle, whether it was refined, whether the TE jumps beside it (it is the
    TE's limit there) and where a bracket that may pass it was left unzoomed."""
    return _te_extreme_figures(
        [(e.value, e.psi, e.refined, e.at_jump, e.open_psi)
         for e in extremes(gear, drive, errors, turn, mirror)]
        for mirror in (False, True))


def sampled_te_figures(turn: Turn) -> dict:
    """TE p-p of both sides from the samples alone, each extreme with its generator angle (not refined:
    the exact turn, ``--offsets exact``, has no model to refine between its samples)."""
    return _te_extreme_figures(
        [(float(curve[k]), float(turn.psi[k]), False, False, None) for k in (int(np.argmax(curve)), int(np.argmin(curve)))]
        for curve in (turn.drive, turn.reverse))


def _te_extreme_figures(sides) -> dict:
    """The TE figures of the drive and the reverse side from each one's (largest, smallest) extreme, each
    (TE (rad), generator angle (rad), refined, whether it lies at a jump of the TE (its limit there; JSON:
    the jump's angle, which is the extreme's) and where a bracket that may pass it was left unzoomed (rad,
    or None)): the p-p between them."""
    out = {"transmission_error_jump_tolerance_arcsec": JUMP_RAD * ARCSEC}
    for side, (top, bottom) in zip(("", "_reverse"), sides):
        out[f"transmission_error{side}_pp_arcsec"] = (top[0] - bottom[0]) * ARCSEC
        out[f"transmission_error{side}_extremes"] = [
            {"extreme": name, "arcsec": value * ARCSEC, "wg_deg": math.degrees(psi), "refined": refined,
             "jump_wg_deg": math.degrees(psi) if jump else None, "unzoomed_bracket_wg_deg": _degrees(left)}
            for name, (value, psi, refined, jump, left) in (("largest", top), ("smallest", bottom))]
    return out


def _degrees(angle):
    return None if angle is None else math.degrees(angle)


def tooth_backlash_figures(tooth_backlash) -> dict:
    """The smallest backlash of one tooth (both its flanks closed), or None with why it is missing.

    A zero-backlash pair touches on the drive flanks in one contact zone and on the reverse flanks
    in the other: where no tooth closes on both flanks at any generator angle (a pancake drive's
    dynamic spline), there is no tooth backlash to measure; the dead band is between teeth.
    """
    both = np.isfinite(tooth_backlash)
    if not both.any():
        return {"tooth_backlash_min_arcsec": None,
                "tooth_backlash_note": "no tooth closes on both of its flanks with a torque-carrying contact at "
                                       "any generator angle (one flank closes, the other only radially or "
                                       "not at all; the dead band is between different teeth)"}
    return {"tooth_backlash_min_arcsec": float(np.min(tooth_backlash[both]) * ARCSEC)}
