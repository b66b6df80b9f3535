"""Where each tooth position of the table touches on its drive flank, on the exact curves (load sharing).

A tooth position m of the fixed-CS table closes at delta_m with lever L_m (asbuilt.turn). Its contact
is located on the exact FS outline (:func:`~strainwave.asbuilt.solver.contact_neighbourhood`); the FS
curvature is the exact segment's there (central differences, 1e-5 of its parameter range), the CS
curvature that of the circle fitted (least squares, Kasa) to the wall over +-CURVATURE_ARC_MM of arc
around the contact (the wall is made of exact envelope points).

A contact is an *edge* (no Hertz line contact: docs/asbuilt.md) at the FS tip corner, at the CS tip
corner (the contact point within CURVATURE_ARC_MM of it, so that the fitted arc would reach past the
corner, where the wall is no CS material: the corner indents the FS flank), or on a
crease of the CS wall (two wall pieces within +-CURVATURE_ARC_MM / 2: two envelopes crossing).

A flank may touch at two points: its best other local minimum of the clearance, at least
SECOND_CONTACT_SEPARATION_MM from the first contact, located on the exact outline too, open by g at the
first closing and closing with its own lever L2 at delta_m + g / L2 (first order). The load sharing
takes both as contacts of one tooth, coupled through its compliance (asbuilt.load), so that which of two
near-simultaneous contacts the sampling names first changes nothing. A third point, the best local minimum
that far from both, is located the same way; the load sharing leaves it out and says where it would
close under the load (asbuilt.analysis).

The normal of contact is the FS outline's, and at the FS tip corner (where the FS has none) the CS
wall's, taken as the gradient of the corner's clearance (CS frame) turned into the tooth frame.

:func:`table_contacts` locates the contacts of all the table's positions at once (the solver's
functions take arrays of positions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from strainwave.asbuilt.levers import contact_rates
from strainwave.asbuilt.pose import tooth_state
from strainwave.asbuilt.solver import contact_neighbourhood, local_clearance
from strainwave.drive.kinematics import to_cs
from strainwave.meshing.contact import solid_clearance

#: Half the arc (mm) of CS wall a contact's curvature is fitted over; a contact within it of the CS tip
#: corner, or within half of it of a crease of the wall, is an edge.
CURVATURE_ARC_MM = 0.005
#: A second local minimum of a flank's sampled clearance is a second contact when its sample lies at
#: least this far (mm) from the first contact point: a length, so that the test does not move with the
#: sample spacing (the minima of one smooth contact lie within a sample or two of it).
SECOND_CONTACT_SEPARATION_MM = 0.01
#: Step (mm) of the central differences giving the CS wall's normal at the FS tip corner.
NORMAL_STEP_MM = 1e-7


@dataclass(frozen=True)
class Contact:
    phi: float                  #: table tooth position (rad)
    point: np.ndarray           #: FS contact point (tooth frame, mm)
    normal: np.ndarray          #: unit normal of contact, out of the FS (tooth frame)
    part: str                   #: FS part touched
    kappa_fs: float             #: FS curvature (1/mm, > 0 convex)
    kappa_cs: float             #: CS wall curvature (1/mm, > 0 concave)
    edge: str | None            #: "FS tip corner", "CS tip corner", "CS wall crease" or None (smooth)
    delta: float                #: closing angle (rad) in the table's pose
    lever: float                #: mm/rad


def _corner_normals(pair, cos, sin, P) -> np.ndarray:
    """The CS wall's normals at CS-frame points P (n, 2) (minus the clearance's gradient), in the tooth
    frames turned by Phi, (cos Phi, sin Phi) (n,) each."""
    h = NORMAL_STEP_MM
    steps = np.array([(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)])
    g = solid_clearance(pair.wall, pair.tip_theta, pair.half_pitch, P[:, None, :] + steps)
    n_cs = -np.stack([g[:, 0] - g[:, 1], g[:, 2] - g[:, 3]], axis=-1)
    # vectors_to_cs inverted
    n = np.stack([n_cs[:, 0] * cos - n_cs[:, 1] * sin, n_cs[:, 0] * sin + n_cs[:, 1] * cos], axis=-1)
    return n / np.hypot(*n.T)[:, None]


def _geometry(pair, gear, table, ms, windows, delta, lever) -> list[Contact]:
    """The contacts of table positions ``ms`` (n,) among the FS samples ``windows`` (n, k), the output at
    ``delta`` (n,), with levers ``lever`` (n,)."""
    if not ms.size:
        return []
    fs = pair.fs
    segments = fs.flank + (fs.tip_land,)
    body, psi = table.body[ms], table.body[ms] - table.phi[ms]
    zero = np.zeros((ms.size, 2))
    _, part, u = contact_neighbourhood(gear, body, psi, zero, False, delta, windows, carrying=table.carrying_plus[ms])
    point, normal = np.empty((ms.size, 2)), np.empty((ms.size, 2))
    kappa_fs, h = np.empty(ms.size), np.empty(ms.size)
    for k in np.unique(part):
        sel, seg = part == k, segments[k]
        point[sel], normal[sel] = seg.point_normal(u[sel])
        h[sel] = hk = 1e-5 * abs(seg.u_end - seg.u_start)
        p0, pm, pp = (seg.point(x) for x in (u[sel], u[sel] - hk, u[sel] + hk))
        d1, d2 = (pp - pm) / (2 * hk), (pp - 2 * p0 + pm) / hk**2
        # > 0 convex (the centre inside the tooth)
        kappa_fs[sel] = -(d2 * normal[sel]).sum(axis=1) / (d1 * d1).sum(axis=1)
    st = tooth_state(gear, body + delta, psi, zero, False)
    P = to_cs(point, st)
    th = np.abs(np.arctan2(P[:, 0], P[:, 1]))
    th = np.abs((th + pair.half_pitch) % (2 * pair.half_pitch) - pair.half_pitch)
    R = np.hypot(P[:, 0], P[:, 1])
    span = CURVATURE_ARC_MM / R
    theta = np.linspace(th - span, th + span, 21, axis=1)
    W, into_cs = (a.reshape(ms.size, 21, 2) for a in pair.wall.points(theta.ravel()))
    # Least-squares circle x^2 + y^2 + D x + E y + F = 0 (Kasa), centre (-D/2, -E/2), one position at a
    # time: lstsq does not take stacks, and the fit over so short an arc is too ill-conditioned for
    # batched normal equations.
    A = np.concatenate([W, np.ones((ms.size, 21, 1))], axis=2)
    DEF = np.array([np.linalg.lstsq(a, -(w**2).sum(axis=1), rcond=None)[0] for a, w in zip(A, W)])
    centre, F = -DEF[:, :2] / 2, DEF[:, 2]
    radius = np.sqrt(np.maximum((centre**2).sum(axis=1) - F, 0.0))
    # Concave CS (> 0): the centre on the FS side of the wall, against the normal into the CS.
    kappa_cs = np.where(((centre - W[:, 10]) * into_cs[:, 10]).sum(axis=1) < 0, 1.0, -1.0) / radius
    r_tip, t_tip = pair.wall.tip_radius, pair.tip_theta
    fs_corner = (part == len(fs.flank) - 1) & (np.abs(u - segments[len(fs.flank) - 1].u_end) < 2 * h)
    # Within the fitting arc of the corner: the fit would take wall beyond it, which is no CS material.
    cs_corner = np.hypot(R * np.sin(th) - r_tip * math.sin(t_tip), R * np.cos(th) - r_tip * math.cos(t_tip)) \
        < CURVATURE_ARC_MM
    pieces = pair.wall.piece_index(theta[:, 5:16])
    crease = (pieces != pieces[:, :1]).any(axis=1)
    edge = np.select([fs_corner, cs_corner, crease], ["FS tip corner", "CS tip corner", "CS wall crease"], "")
    if fs_corner.any():
        c, s = st.rotation
        normal[fs_corner] = _corner_normals(pair, c[fs_corner], s[fs_corner], P[fs_corner])
    return [Contact(float(table.phi[m]), point[i], normal[i], segments[part[i]].name, float(kappa_fs[i]),
                    float(kappa_cs[i]), str(edge[i]) or None, float(delta[i]), float(lever[i]))
            for i, m in enumerate(ms)]


def _next_contacts(pair, gear, table, ms, g, away, min_lever) -> list[Contact | None]:
    """At each table position of ``ms`` (n,), the contact at the best local minimum of the samples'
    clearances ``g`` (n, samples) (at the first closing) lying at least SECOND_CONTACT_SEPARATION_MM from
    every point of ``away`` ((n, 2) arrays; NaN rows: nowhere allowed), located on the exact outline and
    closing at delta + g / L2 (module doc); None where there is none or its lever is below
    ``min_lever`` (radial)."""
    s = pair.samples
    last = len(s.points) - 1
    body, psi, zero = table.body[ms], table.body[ms] - table.phi[ms], np.zeros((ms.size, 2))
    delta, carrying = table.plus[ms], table.carrying_plus[ms]

    def apart(points, at):
        off = points - at[:, None]
        return np.hypot(off[..., 0], off[..., 1]) >= SECOND_CONTACT_SEPARATION_MM

    free = np.all([apart(s.points[None], at) for at in away], axis=0)
    local = (g <= np.roll(g, 1, axis=1)) & (g <= np.roll(g, -1, axis=1)) & free & np.isfinite(g)
    rows = np.nonzero(local.any(axis=1))[0]
    windows = np.clip(np.argmin(np.where(local, g, np.inf), axis=1)[rows][:, None] + np.arange(-3, 4), 0, last)
    lever = contact_rates(gear, body[rows], psi[rows], zero[rows], False, delta[rows], windows,
                          carrying=carrying[rows])[0]
    closes = (lever > 0) & (lever >= min_lever)
    rows, windows, lever = rows[closes], windows[closes], lever[closes]
    probes = _geometry(pair, gear, table, ms[rows], windows, delta[rows], lever)
    out = [None] * ms.size
    # A probe within the separation of a point it must keep away from is not a new contact: the zoom fell
    # back onto that one.
    kept = [(i, p) for i, p in zip(rows, probes) if all(apart(p.point[None, None], at[i:i + 1])[0, 0] for at in away)]
    if kept:
        idx = np.array([i for i, _ in kept])
        gap = local_clearance(gear, body[idx], psi[idx], zero[idx], False, delta[idx],
                              np.stack([p.point for _, p in kept])[:, None, :])
        for (i, p), gi in zip(kept, gap):
            out[i] = replace(p, delta=float(delta[i]) + float(gi) / p.lever)
    return out


def table_contacts(pair, gear, table, ms, min_lever: float = 0.0) -> list[tuple[Contact, Contact | None, Contact | None]]:
    """The first contact of each table position of ``ms`` (closing at table.plus), the second, if any,
    and a third beside a second (module doc), all positions at once; every position of ``ms`` must
    close. A second or third contact whose lever is below ``min_lever`` (mm/rad; the turn's radial
    bound, turn.RADIAL_LEVER_FRACTION r_G) is radial, as for the first contacts: it carries no torque
    and is none."""
    ms = np.asarray(ms, dtype=int)
    if not ms.size:
        return []
    s = pair.samples
    body, psi, zero = table.body[ms], table.body[ms] - table.phi[ms], np.zeros((ms.size, 2))
    delta, carrying = table.plus[ms], table.carrying_plus[ms]
    windows = np.clip(table.closest_plus[ms].astype(int)[:, None] + np.arange(-3, 4), 0, len(s.points) - 1)
    first = _geometry(pair, gear, table, ms, windows, delta, table.lever_plus[ms])
    at = np.stack([c.point for c in first])
    st = tooth_state(gear, body + delta, psi, zero, False).per_point()
    g = np.where(carrying, solid_clearance(pair.wall, pair.tip_theta, pair.half_pitch, to_cs(s.points, st)), np.inf)
    seconds = _next_contacts(pair, gear, table, ms, g, [at], min_lever)
    at2 = np.array([c.point if c is not None else (np.nan, np.nan) for c in seconds])
    thirds = _next_contacts(pair, gear, table, ms, g, [at, at2], min_lever)
    return list(zip(first, seconds, thirds))
