"""Backlash, engaged teeth, transmission error and lost motion over a turn of the wave generator.

The wave generator turns through one revolution in ``steps`` x Z_G equal steps (``steps`` per CS
pitch of it); at every step every FS tooth's closing angles delta+ (right flank, the drive side) and
delta- (left flank) are solved (:mod:`strainwave.asbuilt.solver`). Then, at each angle psi:

* the *tooth backlash* of tooth j is delta+_j - delta-_j (an output angle), and along the line of
  action delta+_j L+_j - delta-_j L-_j, L the lever arms of the contact normals (mm/rad);
* the output, turned forward until its first pair closes, stands at theta_0 + min_j delta+_j: the
  *transmission error* (drive side) is TE+ = min_j delta+_j, TE- = max_j delta-_j the reverse side;
* the drive's *backlash* (the dead band between the two directions) is TE+ - TE-;
* the *engaged teeth* are those whose drive flank lies within ``engaged_clearance`` of contact
  along the line of action once the first pair has closed, (delta+_j - TE+) L+_j <= c_e.

None of the modelled errors is bound to a tooth or to the output, so the drive repeats itself after
each turn of the generator (the FS teeth move on by Z_G - Z_R identical teeth): one output turn is
Z_R / (Z_G - Z_R) generator turns of the same curve, and the harmonics are reported in orders of the
generator's turn (order Z_G is the tooth-mesh order). The *lost motion* is the mean dead band over
the turn, the backlash range its smallest and largest value.

Without offsets of the FS ring (runout, misalignment) the drive repeats every CS pitch of the
generator's turn, and tooth j at step k is the tooth of the table at phi = 2 pi (N j - k)/(N Z_R)
exactly, so the table of one FS pitch (solved once) is the whole turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from strainwave.asbuilt.carrying import carrying_points
from strainwave.asbuilt.levers import contact_lever, contact_rates, search_slope
from strainwave.asbuilt.offsets import CANDIDATE_REACH, LEVER_RATIO, Contacts, flank_contacts, offset_closings
from strainwave.asbuilt.pose import Gear, cs_offset, ideal_output
from strainwave.asbuilt.polish import POLISH_WINDOW, polish
from strainwave.asbuilt.solver import CONVERGED_MM, SEARCH_LIMIT, closing_angles, flank_clearance, sample_clearances
from strainwave.errors import GeometryError

#: A contact whose normal's lever arm about the axis is below this fraction of r_G (the normal within
#: about 11.5 deg of the radius: the FS tip on the CS root) carries no torque and closes nothing: FS
#: samples whose own clearance has less lever, and that did not enter the CS with more, are left out
#: of the closing solve (asbuilt.carrying).
RADIAL_LEVER_FRACTION = 0.2
#: Samples each side of the table's closest sample at the ideal position searched (twice this).
WINDOW = 12
#: Output angles, evenly from the guess (left out) to the first closing, at which samples may join the
#: torque-carrying ones (:func:`torque_closing_angles`).
SPAN_SAMPLES = 7


@dataclass(frozen=True)
class Table:
    """Closing angles of one FS pitch of tooth positions phi (ideal kinematics, no offsets)."""

    phi: np.ndarray             #: tooth position from the major axis (rad), [-pi/2, pi/2)
    closest_plus: np.ndarray    #: index of the FS sample closing first
    closest_minus: np.ndarray
    clearance_plus: np.ndarray  #: flank clearance at the ideal position (mm), of the carrying samples
    clearance_minus: np.ndarray
    contacts_plus: Contacts     #: the right flank's candidate contacts under an FS ring offset, with their
                                #: levers and offset gradients, table frame (asbuilt.offsets)
    contacts_minus: Contacts    #: the same for the left flank, its gradients in the mirrored frame
    body: np.ndarray            #: body angle of the table's tooth (rad)
    carrying_plus: np.ndarray   #: (n, samples) bool: the FS samples the solve looked at (not radial)
    carrying_minus: np.ndarray
    unpolished: int = 0         #: closures not polished: left at the search's solve (a clearance jump),
                                #: or not settled on the exact outline (:func:`polish`)

    # Each flank's closing and lever at it are its first contact's: column 0 of its candidate contacts.
    plus = property(lambda self: self.contacts_plus.delta[:, 0], doc="delta+ (rad), NaN where the right flank stays open")
    minus = property(lambda self: self.contacts_minus.delta[:, 0], doc="delta- (rad, <= 0 normally)")
    lever_plus = property(lambda self: self.contacts_plus.lever[:, 0], doc="lever arm at the closing (mm/rad)")
    lever_minus = property(lambda self: self.contacts_minus.lever[:, 0], doc="the same for the left flank")


@dataclass(frozen=True)
class Turn:
    psi: np.ndarray             #: (K,) generator angles (rad) over one turn
    plus: np.ndarray            #: (K, Z_R) delta+ of every tooth (rad)
    minus: np.ndarray           #: (K, Z_R) delta-
    lever_plus: np.ndarray
    lever_minus: np.ndarray
    drive: np.ndarray           #: TE+ (rad)
    reverse: np.ndarray         #: TE- (rad)
    engaged_plus: np.ndarray    #: (K,) engaged teeth, drive side
    engaged_minus: np.ndarray
    engaged_clearance: float
    table: Table

    @property
    def backlash(self) -> np.ndarray:
        return self.drive - self.reverse

    @property
    def tooth_backlash(self) -> np.ndarray:
        return self.plus - self.minus

    @property
    def tooth_backlash_linear(self) -> np.ndarray:
        return self.plus * self.lever_plus - self.minus * self.lever_minus


def table_phi(flexspline_teeth: int, steps: int) -> np.ndarray:
    m = np.arange(steps * flexspline_teeth // 2)
    return np.mod(m * 2 * math.pi / (steps * flexspline_teeth) + math.pi / 2, math.pi) - math.pi / 2


def torque_closing_angles(gear: Gear, body, psi, offset, mirror: bool, start, slope, min_lever: float,
                          window=None, carrying=None):
    """Closing angles of the flanks' torque-carrying contacts: (delta, closest sample, carrying samples,
    lever arm at the closing).

    :func:`closing_angles` over the samples that carry at ``start``, a lever arm of at least
    ``min_lever`` (mm/rad) there or where a sample inside the CS entered it (:func:`carrying_points`). A sample radial there may gain its lever before the flank
    closes (the FS tip corner on the CS root, climbing into the root round as the output turns: the
    involute with a CS thinned by 1 um, next to the major axis; the contact sliding over the FS tip
    of a section that overlaps by micrometres). More samples can only bring the closing forward, so
    the closing of every sample that carries somewhere between ``start`` and that first closing lies
    in between: a sample that carries at one of SPAN_SAMPLES angles there and is inside the CS at
    the first closing joins, and the pair is solved once more with them. A closing whose lever arm
    (at the contact on the exact outline: :func:`strainwave.asbuilt.levers.contact_lever`) is still
    below ``min_lever`` (a sample with a lever only at a kink of its clearance, radial on either side)
    carries no torque: NaN, no closing. ``carrying`` may give :func:`carrying_points` at
    ``start`` already (it is updated in place).
    """
    if carrying is None:
        carrying = carrying_points(gear, body, psi, offset, mirror, start, min_lever)
    delta, closest = closing_angles(gear, body, psi, offset, mirror, start, slope, window, carrying)
    ok = np.nonzero(np.isfinite(delta))[0]
    # Only a pair with a left-out sample inside the CS at the first closing can have one join.
    inside = ~carrying[ok] & (sample_clearances(gear, body[ok], psi[ok], offset[ok], mirror, delta[ok])[0]
                              < -CONVERGED_MM)
    some = np.nonzero(inside.any(axis=1))[0]
    ok, inside = ok[some], inside[some]
    at = (gear, body[ok], psi[ok], offset[ok], mirror)
    span = np.zeros((ok.size, carrying.shape[1]), dtype=bool)
    for t in np.linspace(0.0, 1.0, SPAN_SAMPLES + 1)[1:]:
        span |= carrying_points(*at, start[ok] + t * (delta[ok] - start[ok]), min_lever)
    joins = span & inside
    rows = np.nonzero(joins.any(axis=1))[0]
    if rows.size:
        redo = ok[rows]
        carrying[redo] |= joins[rows]
        delta[redo], closest[redo] = closing_angles(gear, body[redo], psi[redo], offset[redo], mirror, start[redo],
                                                    slope[redo], carrying=carrying[redo])
    # The lever at the contact on the exact outline, as the table keeps it: the sampled clearance's own
    # slope misreads the CS tip corner on the FS flank (7.66 mm/rad for 40.09 at the S-tooth's front
    # section, phi -30.1 deg, read radial).
    last = len(gear.pair.samples.points) - 1
    lever = contact_lever(gear, body, psi, offset, mirror, delta,
                          np.clip(closest[:, None] + np.arange(-POLISH_WINDOW, POLISH_WINDOW + 1), 0, last),
                          carrying=carrying)
    radial = ~(lever >= min_lever)
    delta[radial], lever[radial] = np.nan, np.nan
    return delta, closest, carrying, lever


def _screened(c0, screen: float, size: float = 0.0) -> np.ndarray:
    """Table positions to solve: those whose clearance at delta = 0 (of the carrying samples) is within
    ``screen`` + 3 ``size`` (mm; ``size`` the largest ring offset), while the nearest is within half
    the screen; otherwise all that have a carrying sample.

    Without offsets, a position beyond the screen would close first only with more than twice the
    lever arm of the nearest (flank contacts differ by less: 29 to 53 mm on the paper's drive). An
    offset of size s moves a clearance by at most s (the ring translates; the clearance changes by
    its normal's component), so a position open by c_f closes first under some offset only if
    c_f - s < 2 (c_n + s), c_n <= screen / 2 the nearest's: the screen widened by 3 s keeps every
    such position. A CS thinned by about the screen or more leaves every flank open by more: then
    which pair closes first is not known in advance (on a few positions only, a generator step that
    sees none of them has no first pair), and every position is solved."""
    within = np.nonzero(c0 <= screen + CANDIDATE_REACH * size)[0]
    if within.size and np.min(c0[within]) <= screen / LEVER_RATIO:
        return within
    return np.nonzero(np.isfinite(c0))[0]


def solve_table(gear: Gear, drive, steps: int, screen: float, size: float = 0.0) -> Table:
    """Closing angles of every tooth position of the ``steps``-per-pitch grid (ideal kinematics).

    Positions whose flank clearance at the ideal position exceeds ``screen`` + 3 ``size`` (mm) are left
    open, unless every flank is open by about the screen (:func:`_screened`: then all are solved). Only
    the FS samples that carry torque at the ideal position take part (a lever arm of at least
    RADIAL_LEVER_FRACTION r_G there, or for one inside the CS where it entered it:
    :func:`strainwave.asbuilt.carrying.carrying_points`): a radial touch (the FS tip
    on the CS root of a zero-root-clearance pair) neither stops the turn nor carries torque, so the
    flank's own closing is sought past it. Each flank keeps its candidate contacts for ring offsets up
    to ``size`` (mm; :func:`strainwave.asbuilt.offsets.flank_contacts`; the first alone at 0).
    """
    phi = table_phi(drive.flexspline_teeth, steps)
    # The closings and levers are the contacts' column 0 (Table.plus ...).
    (_p, _lp, kp, cp, gp, sp, up), (_m, _lm, km, cm, gm, sm, um) = (
        solve_positions(gear, drive, phi, mirror, screen, size) for mirror in (False, True))
    return Table(phi, kp, km, cp, cm, gp, gm, table_body(drive, phi), sp, sm, up + um)


def table_body(drive, phi):
    """Body angle (rad) of the tooth solved at position ``phi``: the one at phi with the generator at
    psi = -phi Z_R / Z_G (its ideal output turn then puts it there)."""
    return phi - phi * (drive.flexspline_teeth / drive.circular_spline_teeth)


def solve_positions(gear: Gear, drive, phi, mirror: bool, screen: float,
                    size: float = 0.0) -> tuple:
    """One flank's closings at tooth positions ``phi`` (ideal kinematics, no offsets): (delta (rad, the
    left flank's <= 0), lever arm, closest sample, clearance at delta = 0, candidate contacts for the
    ring offsets up to ``size`` (mm; :func:`strainwave.asbuilt.offsets.flank_contacts`),
    carrying samples, closures left unpolished), as :class:`Table` holds them."""
    body = table_body(drive, phi)
    psi = body - phi
    offset = np.zeros((phi.size, 2))
    zero = np.zeros(phi.size)
    min_lever = RADIAL_LEVER_FRACTION * drive.cs_pitch_radius
    carrying = carrying_points(gear, body, psi, offset, mirror, zero, min_lever)
    c0, k0 = flank_clearance(gear, body, psi, offset, mirror, zero, carrying=carrying)
    near = _screened(c0, screen, size)
    window = np.clip(k0[near, None] + np.arange(-2 * WINDOW, 2 * WINDOW + 1)[None, :], 0,
                     len(gear.pair.samples.points) - 1)
    delta = np.full(phi.size, np.nan)
    closest = np.zeros(phi.size, dtype=int)
    lever = np.full(phi.size, np.nan)
    grad = np.full((phi.size, 2, 2), np.nan)
    reach = (np.full(phi.size, np.inf), np.zeros((phi.size, 2)))
    unpolished = 0
    at = closest.copy()                 # the sample of each closing's contact (the polish may move it)
    if near.size:
        slope = search_slope(gear, body[near], psi[near], offset[near], mirror, zero[near], min_lever, carrying[near])
        d, k, c, lever[near] = torque_closing_angles(gear, body[near], psi[near], offset[near], mirror, zero[near],
                                                     slope, min_lever, window, carrying[near])
        carrying[near] = c
        closest[near] = k
        delta[near], unpolished = polish(gear, body[near], psi[near], offset[near], mirror, d, k, lever[near], c)
        # The lever and offset gradient at the polished closure, on the exact outline (contact_rates: the
        # sampled clearance's derivatives misread a contact of the CS tip corner on the FS flank).
        at[near] = flank_clearance(gear, body[near], psi[near], offset[near], mirror, np.nan_to_num(delta[near]),
                                   carrying=c)[1]
        lever[near], grad[near], (reach[0][near], reach[1][near]) = contact_rates(
            gear, body[near], psi[near], offset[near], mirror, delta[near],
            np.clip(at[near, None] + np.arange(-POLISH_WINDOW, POLISH_WINDOW + 1), 0, len(gear.pair.samples.points) - 1),
            carrying=c)
        radial = ~(lever >= min_lever)
        delta[radial], lever[radial], grad[radial] = np.nan, np.nan, np.nan
    contacts = flank_contacts(gear, body, psi, offset, mirror, delta, lever, grad, reach, at, carrying, size,
                              drive.cs_pitch_radius)
    sign = -1.0 if mirror else 1.0
    return sign * delta, lever, closest, c0, replace(contacts, delta=sign * contacts.delta), carrying, unpolished


def table_index(drive, steps: int) -> np.ndarray:
    """(K, Z_R) table entry of tooth j at generator step k of a turn: steps j - k, modulo the table's
    steps Z_R / 2 positions (the wave repeats every half turn)."""
    k = np.arange(steps * drive.circular_spline_teeth)
    j = np.arange(drive.flexspline_teeth)
    return np.mod(steps * j[None, :] - k[:, None], steps * drive.flexspline_teeth // 2)


def solve_turn(gear: Gear, drive, errors, table: Table, steps: int, engaged_clearance: float) -> Turn:
    zr, zg = drive.flexspline_teeth, drive.circular_spline_teeth
    k = np.arange(steps * zg)
    psi = 2 * math.pi * k / (steps * zg)
    j = np.arange(zr)
    index = table_index(drive, steps)
    plus, minus = table.plus[index], table.minus[index]
    lever_p, lever_m = table.lever_plus[index], table.lever_minus[index]
    if errors.offsets:
        turn = 2 * math.pi * j[None, :] / zr + ideal_output(psi, drive)[:, None] - table.body[index]
        d = cs_offset(errors, psi)[:, None, :]
        plus, lever_p = offset_closings(table.contacts_plus[index], turn, d, False)
        minus, lever_m = offset_closings(table.contacts_minus[index], turn, d, True)
    return turn_of(psi, plus, minus, lever_p, lever_m, engaged_clearance, table,
                   f"within an output turn of {SEARCH_LIMIT:g} rad")


def turn_of(psi, plus, minus, lever_p, lever_m, engaged_clearance: float, table: Table, solved: str) -> Turn:
    """The :class:`Turn` of the closings (K, Z_R) of both flanks at generator angles ``psi``: TE+ the first
    to close, TE- the last to open, the teeth engaged within ``engaged_clearance``. GeometryError where
    a step has no tooth closing on a flank (``solved`` says how the closings were sought)."""
    for side, closures in (("drive", plus), ("reverse", minus)):
        shut = np.isfinite(closures).any(axis=1)
        if not shut.all():
            # No first pair to close: no transmission error or dead band to measure (and no warning).
            raise GeometryError(f"no tooth closes on its {side} flank at wave-generator angle "
                                f"{math.degrees(psi[np.argmin(shut)]):.2f} deg {solved}: the drive as built "
                                f"has no {side} side to measure")
    drive_te = np.nanmin(plus, axis=1)
    reverse_te = np.nanmax(minus, axis=1)
    eng_p = np.sum((plus - drive_te[:, None]) * lever_p <= engaged_clearance, axis=1)
    eng_m = np.sum((reverse_te[:, None] - minus) * lever_m <= engaged_clearance, axis=1)
    return Turn(psi, plus, minus, lever_p, lever_m, drive_te, reverse_te, eng_p, eng_m, engaged_clearance, table)


def harmonics(curve: np.ndarray, orders: int = 8) -> list[dict]:
    """Amplitudes (rad) and phases (deg) of the largest Fourier orders of a curve over one turn."""
    spec = np.fft.rfft(curve - curve.mean()) / curve.size
    amp = 2 * np.abs(spec)
    top = np.argsort(amp[1:])[::-1][:orders] + 1
    return [{"order": int(o), "amplitude_rad": float(amp[o]), "phase_deg": math.degrees(float(np.angle(spec[o])))}
            for o in sorted(top)]
