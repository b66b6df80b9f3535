"""Lever arms of the flanks' closings: how fast a flank closes per radian of output turn (mm/rad).

A flank closing at delta with lever L carries a normal load f where the output torque is f L
(docs/asbuilt.md, load sharing), and the first-order offset model moves a closing by the clearance's
offset gradient over L (both from :func:`contact_rates`). Symbols and frames as in :mod:`strainwave.asbuilt.pose`:

* :func:`lever_arm`: -d(clearance)/d(delta) of the sampled flank clearance, by central differences;
  the closing search's slope (:func:`search_slope`), where the sampled clearance is what the search
  sees;
* :func:`contact_rates`: n . dP/d(delta) and d(clearance)/d(FS ring offset) at the contact located
  on the exact FS outline, the lever and gradient the table keeps: the load sharing, the engaged
  teeth and the first-order offset model use them (tests/test_load_sharing.py checks the lever
  against the moment of the contact normal about the CS axis, (P x n)_z = L (Z_G / Z_R)(1 + d delta+
  / d phi), and the tooth loads against the fixed CS's reaction);
* :func:`contact_lever`: that lever alone, the torque-carrying test of a closing;
* :func:`search_slope`: the closing search's slope, :func:`lever_arm` at its start, at least a
  torque-carrying lever.
"""

from __future__ import annotations

import numpy as np

from strainwave.asbuilt.pose import Gear, tooth_state
from strainwave.asbuilt.solver import contact_neighbourhood, flank_clearance, local_clearance, pair_chunks
from strainwave.drive.kinematics import to_cs, vectors_to_cs

#: An offset gradient (contact_rates) that moves by more than GRADIENT_AGREEMENT (of mm per mm) when its
#: step shrinks OFFSET_STEP_SHRINK-fold is taken again finer, down to MIN_OFFSET_STEP (mm): the finest
#: step at which the CS wall's interpolation noise in a clearance, WALL_NOISE (mm; at the 171 contacts
#: the as-built example's analysis refines to that step 1.7e-10 typical, 1.6e-9 the largest:
#: tests/test_asbuilt_offsets.py measures the load sharing's 132 of them), moves the two
#: steps' one-sided differences apart by at most half of GRADIENT_AGREEMENT (2 WALL_NOISE / step on the
#: finer, a quarter of that on the coarser), so that noise alone takes no finer step: 1e-4 .. 1.6e-6 mm.
GRADIENT_AGREEMENT = 0.01
OFFSET_STEP_SHRINK = 4.0
WALL_NOISE = 3e-9
MIN_OFFSET_STEP = 2 * WALL_NOISE * (1 + 1 / OFFSET_STEP_SHRINK) / (GRADIENT_AGREEMENT / 2)


def lever_arm(gear: Gear, body, psi, offset, mirror: bool, delta, h: float = 1e-7, carrying=None):
    """-d(clearance)/d(delta) at ``delta`` (mm/rad): the moment arm of the contact normal (of the
    ``carrying`` samples, as in :func:`flank_clearance`)."""
    out = np.full(len(body), np.nan)
    ok = np.isfinite(delta)
    for sl in pair_chunks(len(body), len(gear.pair.samples.points)):
        m = ok[sl]
        if not np.any(m):
            continue
        b, p, o, d = body[sl][m], psi[sl][m], offset[sl][m], delta[sl][m]
        c = None if carrying is None else carrying[sl][m]
        up = flank_clearance(gear, b, p, o, mirror, d + h, carrying=c)[0]
        down = flank_clearance(gear, b, p, o, mirror, d - h, carrying=c)[0]
        out[np.arange(len(body))[sl][m]] = (down - up) / (2 * h)
    return out


def contact_point(gear: Gear, body, psi, offset, mirror: bool, delta, window, carrying=None):
    """The FS contact point and outward unit normal (tooth frame, (n, 2) each) at each closure, on the
    exact outline (:func:`~strainwave.asbuilt.solver.contact_neighbourhood`, ``window`` and the
    ``carrying`` samples as there), and whether it is the FS tip corner (where the FS has no normal:
    the CS wall's is the normal of contact)."""
    p = gear.pair
    segments = p.fs.flank + (p.fs.tip_land,)
    _, part, u = contact_neighbourhood(gear, body, psi, offset, mirror, delta, window, carrying=carrying)
    point, normal = np.empty((len(body), 2)), np.empty((len(body), 2))
    for k in np.unique(part):
        sel = part == k
        point[sel], normal[sel] = segments[k].point_normal(u[sel])
    corner = np.hypot(*(point - p.samples.points[p.samples.corner_index]).T) < 1e-6
    return point, normal, corner


def contact_rates(gear: Gear, body, psi, offset, mirror: bool, delta, window, carrying=None,
                  h: float = 1e-7, h_offset: float = 1e-4):
    """(lever (n,) mm/rad, offset gradient (n, 2, 2), reach) at each closure ``delta`` (NaN where open),
    all at the contact located on the exact FS outline (:func:`contact_point`; ``carrying``, (n, samples)
    bool, restricts it to the torque-carrying samples).

    The lever is n . dP/d(delta): the lever arm of the contact normal, the rate at which the flank
    closes per radian of output turn. P is the FS material point in contact and n the outline's
    outward normal there: the common normal of a smooth FS point touching a CS flank, and the normal
    of contact where the CS tip corner touches the FS flank. P moves with the tooth (central
    differences of its pose over +-h of output turn); n is taken at ``delta``. At the FS tip corner
    (the CS wall's normal is the normal of contact) it is the corner point's own clearance falling
    over the last h before the closure. The offset gradient is d(clearance of P)/d(FS ring offset),
    one-sided per axis and side, (n, axis, [+, -]), over h_offset: the first-order offset model moves
    the closing by gradient . d / lever (:func:`strainwave.asbuilt.offsets.offset_closings` takes each
    axis's side from the sign of d), so both rates are of the same contact. One-sided, because at a
    crease of the CS wall (two envelopes meeting, where P touches both) the clearance is the smaller
    of two distances and has a kink in the offset: a central difference averages the two sides,
    which fits neither (y of (-0.331, -0.344) alternating between neighbouring positions on the
    as-built example near phi 2 deg, 0.3 arcsec of TE); h_offset (0.1 um) is far above the wall's
    interpolation noise (WALL_NOISE) and far below the offsets modelled.

    reach = (margin (n,) mm, its offset gradient (n, 2)): where the FS tip corner presses the CS flank
    beyond the CS tip circle, how far beyond (:func:`tip_margin`): under an offset that takes it
    inside the circle the corner passes under the CS tip land (radially) and the contact is gone
    (:func:`strainwave.asbuilt.offsets.offset_closings`); inf and 0 elsewhere. A gradient whose step
    leaves the contact's regime reads another feature's rate: where a step OFFSET_STEP_SHRINK times
    finer moves it by more than GRADIENT_AGREEMENT, the finer one is taken (and checked in turn, down
    to MIN_OFFSET_STEP). The as-built example's tooth 96 near phi 62.71 deg, its FS tip corner under
    0.1 um from the CS tip corner, read the distance to that corner (x gradient -0.91 beside -0.75)
    and up to 10 arcsec of TE off the exact solve.

    Why not the derivatives of the flank's sampled clearance (:func:`lever_arm`, and its offset
    derivative as before): where the CS tip corner touches the FS flank the parabola-sharpened
    minimum switches between the distance to the corner and the gap to the wall within three
    samples, and read up to 51.6 mm/rad where n . dP/d(delta) is 45.4 (the S-tooth with a 2 um short
    cam): more than a point at radius 46.9 mm moves per radian; where another FS point already
    overlaps past the closure (the clearance jumps) the central difference straddled the jump: 557.7
    mm/rad. The exact lever beside the sampled offset gradient (as first merged) mixed two contacts
    and took the elliptical cam's TE with 3 um of CS runout from 36.9 to 109 arcsec p-p.
    """
    lever, grad = np.full(len(body), np.nan), np.full((len(body), 2, 2), np.nan)
    margin, margin_gradient = np.full(len(body), np.inf), np.zeros((len(body), 2))
    ok = np.nonzero(np.isfinite(delta))[0]
    if not ok.size:
        return lever, grad, (margin, margin_gradient)
    b, p, o, d = body[ok], psi[ok], offset[ok], delta[ok]
    point, normal, corner = contact_point(gear, b, p, o, mirror, d, window[ok],
                                          None if carrying is None else carrying[ok])
    rate = _normal_rate(gear, b, p, o, mirror, d, point, normal, corner, h)
    at = point[:, None, :]
    if corner.any():
        c = np.nonzero(corner)[0]
        # The FS tip corner presses the CS flank only while it lies beyond the CS tip circle: its margin
        # there bounds the contact under an offset (offsets.offset_closings).
        m = tip_margin(gear, b[c], p[c], o[c], mirror, d[c], point[c])
        slope = np.stack([(tip_margin(gear, b[c], p[c], o[c] + h_offset * np.eye(2)[axis], mirror, d[c], point[c])
                           - m) / h_offset for axis in (0, 1)], axis=-1)
        bounded = m > 0
        margin[ok[c[bounded]]], margin_gradient[ok[c[bounded]]] = m[bounded], slope[bounded]
    lever[ok] = rate
    here = local_clearance(gear, b, p, o, mirror, d, at)
    for axis in (0, 1):
        for side, sense in ((0, 1.0), (1, -1.0)):
            def gradient_at(rows, step):
                shift = np.zeros((rows.size, 2))
                shift[:, axis] = sense * step
                return sense * (local_clearance(gear, b[rows], p[rows], o[rows] + shift, mirror, d[rows], at[rows])
                                - here[rows]) / step
            rows, step = np.arange(ok.size), h_offset
            g = gradient_at(rows, step)
            # A step that leaves the contact's regime (past a feature of the CS wall, e.g. the FS tip corner
            # coming within it of the CS tip corner, whose distance moves as fast as the offset) reads a
            # rate the finer step does not: those are taken again finer, down to MIN_OFFSET_STEP.
            while rows.size and step / OFFSET_STEP_SHRINK >= MIN_OFFSET_STEP:
                step /= OFFSET_STEP_SHRINK
                finer = gradient_at(rows, step)
                moved = np.abs(finer - g[rows]) > GRADIENT_AGREEMENT
                g[rows[moved]] = finer[moved]
                rows = rows[moved]
            grad[ok, axis, side] = g
    return lever, grad, (margin, margin_gradient)


def contact_lever(gear: Gear, body, psi, offset, mirror: bool, delta, window, carrying=None, h: float = 1e-7):
    """The lever (n,) mm/rad of :func:`contact_rates` alone (NaN where ``delta`` is): the torque-carrying
    test of a closing (:func:`strainwave.asbuilt.turn.torque_closing_angles`)."""
    lever = np.full(len(body), np.nan)
    ok = np.nonzero(np.isfinite(delta))[0]
    if ok.size:
        b, p, o, d = body[ok], psi[ok], offset[ok], delta[ok]
        point, normal, corner = contact_point(gear, b, p, o, mirror, d, window[ok],
                                              None if carrying is None else carrying[ok])
        lever[ok] = _normal_rate(gear, b, p, o, mirror, d, point, normal, corner, h)
    return lever


def _normal_rate(gear: Gear, body, psi, offset, mirror: bool, delta, point, normal, corner, h: float):
    """n . dP/d(delta) (mm/rad) at the contact ``point`` with the FS outline's ``normal`` (tooth frame),
    central differences over +-h; at the FS tip ``corner`` its own clearance falling over the last h."""
    sign = -1.0 if mirror else 1.0
    n = vectors_to_cs(normal, tooth_state(gear, body + sign * delta, psi, offset, mirror))
    ahead, behind = (to_cs(point, tooth_state(gear, body + sign * (delta + s), psi, offset, mirror)) for s in (h, -h))
    rate = np.einsum("ij,ij->i", n, ahead - behind) / (2 * h)
    if corner.any():
        c = np.nonzero(corner)[0]
        sub = (gear, body[c], psi[c], offset[c], mirror)
        at = point[c, None, :]
        rate[c] = (local_clearance(*sub, delta[c] - h, at) - local_clearance(*sub, delta[c], at)) / h
    return rate


def tip_margin(gear: Gear, body, psi, offset, mirror: bool, delta, point):
    """How far (mm) the tooth-frame ``point`` (n, 2) of each flank lies beyond the CS tip circle (its
    radius about the CS axis less r_aG) at the output turn ``delta``."""
    sign = -1.0 if mirror else 1.0
    at = to_cs(point, tooth_state(gear, body + sign * delta, psi, offset, mirror))
    return np.hypot(at[:, 0], at[:, 1]) - gear.pair.wall.tip_radius


def search_slope(gear: Gear, body, psi, offset, mirror: bool, delta, min_lever: float, carrying=None):
    """The slope (mm/rad) the closing search (:func:`strainwave.asbuilt.solver.closing_angles`) sizes its
    steps by, from ``delta``: :func:`lever_arm` there (of the ``carrying`` samples), at least
    ``min_lever`` (a closing with less carries no torque; a clearance flat at the start, or a pair with
    no carrying sample, reads less or NaN). Not r_G cos(alpha) at the FS pitch circle: the S-tooth's
    flank is nearly circumferential there (alpha 89.4 deg, 0.47 mm/rad) and it closes with levers of
    40-45, so the search's steps overshot a hundredfold (tests/test_asbuilt_closing_exact.py)."""
    some = np.ones(len(body), dtype=bool) if carrying is None else carrying.any(axis=1)
    return np.fmax(lever_arm(gear, body, psi, offset, mirror, np.where(some, delta, np.nan), carrying=carrying),
                   min_lever)
