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
from dataclasses import dataclass

import numpy as np

from strainwave.asbuilt.solver import (SEARCH_LIMIT, Gear, closing_angles, cs_offset, flank_clearance, ideal_output,
                                       lever_arm, lever_estimate, offset_gradient, polish_closing, tooth_state)
from strainwave.drive.kinematics import to_cs
from strainwave.errors import GeometryError
from strainwave.meshing.contact import solid_clearance

#: A contact whose normal's lever arm about the axis is below this fraction of r_G (the normal within
#: about 11.5 deg of the radius: the FS tip on the CS root) carries no torque and closes nothing.
RADIAL_LEVER_FRACTION = 0.2
#: Samples each side of the table's closest sample searched when the FS ring is offset.
WINDOW = 12
#: Samples each side of the search's closest sample that the polish (:func:`polish`) looks at.
POLISH_WINDOW = 3
#: A flank's other local minimum of the sampled clearance within this (mm) is polished as a second contact.
SECOND_CONTACT_MM = 0.005


@dataclass(frozen=True)
class Table:
    """Closing angles of one FS pitch of tooth positions phi (ideal kinematics, no offsets)."""

    phi: np.ndarray             #: tooth position from the major axis (rad), [-pi/2, pi/2)
    plus: np.ndarray            #: delta+ (rad), NaN where the right flank stays open
    minus: np.ndarray           #: delta- (rad, <= 0 normally)
    lever_plus: np.ndarray      #: mm/rad
    lever_minus: np.ndarray
    closest_plus: np.ndarray    #: index of the FS sample closing first
    closest_minus: np.ndarray
    clearance_plus: np.ndarray  #: flank clearance at the ideal position (mm)
    clearance_minus: np.ndarray
    gradient_plus: np.ndarray   #: (n, 2) d(clearance at closure)/d(FS ring offset), table frame
    gradient_minus: np.ndarray  #: the same for the left flank, in the mirrored frame
    body: np.ndarray            #: body angle of the table's tooth (rad)
    unpolished: int = 0         #: closures left at the search's solve (a clearance jump: :func:`polish`)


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


def polish(gear: Gear, body, psi, offset, mirror: bool, delta, closest, lever):
    """The closing angles ``delta`` solved again on the exact FS outline (:func:`polish_closing`).

    The search sharpens the clearance between samples by a parabola through the closest three; near
    a contact of strongly curved flanks, or on a crease of the CS wall, the gap is far from a parabola
    over one sample spacing and the closing angle was off by up to about 7e-9 rad. The polish
    minimises over the exact outline within a window of samples around the search's closest one, and
    around the flank's best other local minimum of the sampled clearance within SECOND_CONTACT_MM (a
    flank that touches at two points, where E_A and E_D cross): the first of them to close.
    """
    ok = np.nonzero(np.isfinite(delta))[0]
    out = delta.copy()
    if not ok.size:
        return out, 0
    s = gear.pair.samples
    last = len(s.points) - 1
    span = np.arange(-POLISH_WINDOW, POLISH_WINDOW + 1)[None, :]
    args = (gear, body[ok], psi[ok], offset[ok], mirror, delta[ok], lever[ok])
    # Where the clearance jumps at the closure (the contact leaving over the CS tip corner: the search
    # bisected to the jump itself), the exact clearance near it has no sign change: the search's
    # closing angle stands, and is counted (Table.unpolished).
    first = polish_closing(*args, np.clip(closest[ok, None] + span, 0, last), strict=False)
    out[ok] = np.where(np.isfinite(first), first, delta[ok])
    # The other contacts: local minima of the sampled clearance outside the first window.
    sign = -1.0 if mirror else 1.0
    state = tooth_state(gear, body[ok] + sign * delta[ok], psi[ok], offset[ok], mirror).per_point()
    p = gear.pair
    g = solid_clearance(p.wall, p.tip_theta, p.half_pitch, to_cs(s.points[None, :, :], state))
    local = (g <= np.roll(g, 1, axis=1)) & (g <= np.roll(g, -1, axis=1)) & (g < SECOND_CONTACT_MM)
    local &= np.abs(np.arange(len(s.points))[None, :] - closest[ok, None]) > 2 * POLISH_WINDOW
    g = np.where(local, g, np.inf)
    other = np.argmin(g, axis=1)
    has = np.nonzero(np.isfinite(g[np.arange(ok.size), other]))[0]
    if has.size:
        sub = tuple(a[has] if isinstance(a, np.ndarray) else a for a in args)
        second = polish_closing(*sub, np.clip(other[has, None] + span, 0, last), strict=False,
                                reach=SECOND_CONTACT_MM / np.min(lever[ok][has]))
        out[ok[has]] = np.fmin(out[ok[has]], second)
    return out, int(np.count_nonzero(~np.isfinite(first)))


def _screened(gear: Gear, drive, body, psi, offset, mirror: bool, c0, screen: float) -> np.ndarray:
    """Table positions to solve: those whose clearance at delta = 0 is within ``screen`` (mm), while the
    nearest torque-carrying one is within half of it; otherwise all of them.

    A position beyond the screen would close first only with more than twice the lever arm of the
    nearest (flank contacts differ by less: 29 to 53 mm on the paper's drive). A CS thinned by about
    the screen or more leaves every flank open by more: then which pair closes first is not known in
    advance (on a few positions only, a generator step that sees none of them has no first pair),
    and every carrying position is solved."""
    def carrying(idx):
        # Radial contacts (the FS tip over the CS root, lever below RADIAL_LEVER_FRACTION r_G) neither
        # close under a turn nor carry torque: they do not make the nearest position. Every position
        # within the screen is solved, a radial nearest point included: its flank may close under the
        # turn (next to the major axis, a CS thinned by 1 um leaves the tip 5.3 um over the root and
        # the flank 5.5 um open); a closing found radial is dropped after the solve.
        lever = lever_arm(gear, body[idx], psi[idx], offset[idx], mirror, np.zeros(idx.size))
        return idx[lever >= RADIAL_LEVER_FRACTION * drive.cs_pitch_radius]

    within = np.nonzero(c0 <= screen)[0]
    near = carrying(within)
    if near.size and np.min(c0[near]) <= 0.5 * screen:
        return within
    return np.arange(c0.size)


def solve_table(gear: Gear, drive, pressure_angle: float, steps: int, screen: float) -> Table:
    """Closing angles of every tooth position of the ``steps``-per-pitch grid (ideal kinematics).

    Positions whose flank clearance at the ideal position exceeds ``screen`` (mm) are left open,
    unless every flank is open by about that much (:func:`_screened`: then all are solved).
    """
    phi = table_phi(drive.flexspline_teeth, steps)
    ratio = drive.flexspline_teeth / drive.circular_spline_teeth
    psi = -phi * ratio
    body = phi + psi
    offset = np.zeros((phi.size, 2))
    guess = lever_estimate(drive, pressure_angle)
    out = []
    unpolished = 0
    for mirror in (False, True):
        c0, k0 = flank_clearance(gear, body, psi, offset, mirror, np.zeros(phi.size))
        near = _screened(gear, drive, body, psi, offset, mirror, c0, screen)
        window = np.clip(k0[near, None] + np.arange(-2 * WINDOW, 2 * WINDOW + 1)[None, :], 0,
                         len(gear.pair.samples.points) - 1)
        delta = np.full(phi.size, np.nan)
        closest = np.zeros(phi.size, dtype=int)
        lever = np.full(phi.size, np.nan)
        grad = np.full((phi.size, 2), np.nan)
        if near.size:
            d, k = closing_angles(gear, body[near], psi[near], offset[near], mirror, np.zeros(near.size),
                                  np.full(near.size, guess), window)
            closest[near] = k
            lever[near] = lever_arm(gear, body[near], psi[near], offset[near], mirror, d)
            delta[near], count = polish(gear, body[near], psi[near], offset[near], mirror, d, k, lever[near])
            unpolished += count
            radial = lever < RADIAL_LEVER_FRACTION * drive.cs_pitch_radius
            delta[radial], lever[radial] = np.nan, np.nan
            grad[near] = offset_gradient(gear, body[near], psi[near], mirror, delta[near])
        sign = -1.0 if mirror else 1.0
        out.append((sign * delta, lever, closest, c0, grad))
    (p, lp, kp, cp, gp), (m, lm, km, cm, gm) = out
    return Table(phi, p, m, lp, lm, kp, km, cp, cm, gp, gm, body, unpolished)


def solve_turn(gear: Gear, drive, errors, table: Table, steps: int, engaged_clearance: float) -> Turn:
    zr, zg = drive.flexspline_teeth, drive.circular_spline_teeth
    k = np.arange(steps * zg)
    psi = 2 * math.pi * k / (steps * zg)
    j = np.arange(zr)
    index = np.mod(steps * j[None, :] - k[:, None], steps * zr // 2)     # (K, Z_R) into the table
    plus, minus = table.plus[index], table.minus[index]
    lever_p, lever_m = table.lever_plus[index], table.lever_minus[index]
    if errors.offsets:
        # First order in the offset d (docs/asbuilt.md): the flank closes where
        # f_0 - L (delta - delta_0) + grad f . d = 0, with grad f turned from the table's tooth to
        # this one (the same configuration turned by their body-angle difference).
        body = 2 * math.pi * j[None, :] / zr + ideal_output(psi, drive)[:, None]
        turn = body - table.body[index]
        d = cs_offset(errors, psi)[:, None, :]
        c, s = np.cos(turn), np.sin(turn)
        # The offset in the table tooth's frame: d turned back by -turn (y towards x positive).
        dx = d[..., 0] * c - d[..., 1] * s
        dy = d[..., 0] * s + d[..., 1] * c
        gp, gm = table.gradient_plus[index], table.gradient_minus[index]
        plus = plus + (gp[..., 0] * dx + gp[..., 1] * dy) / lever_p
        # The left flank's gradient is taken with the offset applied before the mirror image.
        minus = minus - (gm[..., 0] * dx + gm[..., 1] * dy) / lever_m
    for side, closures in (("drive", plus), ("reverse", minus)):
        shut = np.isfinite(closures).any(axis=1)
        if not shut.all():
            # No first pair to close: no transmission error or dead band to measure (and no warning).
            raise GeometryError(f"no tooth closes on its {side} flank at wave-generator angle "
                                f"{math.degrees(psi[np.argmin(shut)]):.2f} deg within an output turn of "
                                f"{SEARCH_LIMIT:g} rad: the drive as built has no {side} side to measure")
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


def check_offsets(gear: Gear, drive, errors, turn: Turn, count: int = 3) -> dict:
    """The first-order offset model against exact closing solves at ``count`` generator angles.

    Returns the largest difference (rad) of TE+ and TE- and of any tooth's closing angle, and the
    angles checked. Teeth the exact solve finds jammed (no sign change: radial interference) are
    left out of the comparison and counted; where every tooth is jammed there is nothing to compare,
    and the difference is None (not measured), never a NaN or a zero.
    """
    zr = drive.flexspline_teeth
    rows = np.linspace(0, turn.psi.size, count, endpoint=False).astype(int)
    j = np.arange(zr)
    worst_te, worst_tooth, jammed, compared = None, None, 0, 0
    for row in rows:
        psi = turn.psi[row]
        body = 2 * math.pi * j / zr + ideal_output(psi, drive)
        offset = np.broadcast_to(cs_offset(errors, np.array([psi])), (zr, 2))
        for mirror, model, lever in ((False, turn.plus[row], turn.lever_plus[row]),
                                     (True, turn.minus[row], turn.lever_minus[row])):
            sel = np.nonzero(np.isfinite(model))[0]
            sign = -1.0 if mirror else 1.0
            exact, _ = closing_angles(gear, body[sel], np.full(sel.size, psi), offset[sel], mirror,
                                      sign * model[sel], lever[sel])
            exact = sign * exact
            ok = np.isfinite(exact)
            jammed += int(np.count_nonzero(~ok))
            if not ok.any():
                continue
            compared += int(np.count_nonzero(ok))
            worst_tooth = max(worst_tooth or 0.0, float(np.max(np.abs(exact[ok] - model[sel][ok]))))
            first = np.max if mirror else np.min        # TE-: the last to open; TE+: the first to close
            worst_te = max(worst_te or 0.0, abs(float(first(exact[ok]) - first(model[sel]))))
    return {"te_rad": worst_te, "tooth_rad": worst_tooth, "jammed_teeth": jammed, "compared_teeth": compared,
            "psi_deg": [math.degrees(float(turn.psi[r])) for r in rows]}
