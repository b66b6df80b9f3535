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
takes both as springs in parallel (asbuilt.load), so that which of two near-simultaneous contacts the
sampling names first changes nothing. Only the best second point is kept (three points: the third is
left out).

The normal of contact is the FS outline's, and at the FS tip corner (where the FS has none) the CS
wall's, taken as the gradient of the corner's clearance (CS frame) turned into the tooth frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.asbuilt.levers import contact_rates
from strainwave.asbuilt.solver import contact_neighbourhood, local_clearance, tooth_state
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


def _corner_normal(pair, state, P) -> np.ndarray:
    """The CS wall's normal at CS-frame point P (minus the clearance's gradient), in the tooth frame."""
    h = NORMAL_STEP_MM
    steps = np.array([(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)])
    g = solid_clearance(pair.wall, pair.tip_theta, pair.half_pitch, P[None, :] + steps)
    n_cs = -np.array([g[0] - g[1], g[2] - g[3]])
    c, s = (float(a[0]) for a in state.rotation)
    n = np.array([n_cs[0] * c - n_cs[1] * s, n_cs[0] * s + n_cs[1] * c])     # vectors_to_cs inverted
    return n / math.hypot(*n)


def _geometry(pair, gear, table, m: int, window, delta: float, lever: float) -> Contact:
    """The contact of table position ``m`` among the FS samples ``window``, the output at ``delta``."""
    fs = pair.fs
    body, psi = table.body[m:m + 1], table.body[m:m + 1] - table.phi[m:m + 1]
    zero = np.zeros((1, 2))
    d = np.array([delta])
    _, part, u = contact_neighbourhood(gear, body, psi, zero, False, d, window[None, :],
                                       carrying=table.carrying_plus[m:m + 1])
    seg = (fs.flank + (fs.tip_land,))[int(part[0])]
    u0 = float(u[0])
    point, normal = (a[0] for a in seg.point_normal(np.array([u0])))
    h = 1e-5 * abs(seg.u_end - seg.u_start)
    p0, pm, pp = (seg.point(np.array([x]))[0] for x in (u0, u0 - h, u0 + h))
    d1, d2 = (pp - pm) / (2 * h), (pp - 2 * p0 + pm) / h**2
    kappa_fs = -float(d2 @ normal) / float(d1 @ d1)      # > 0 convex (the centre inside the tooth)
    st = tooth_state(gear, body + delta, psi, zero, False)
    P = to_cs(point[None, :], st)[0]
    th = abs(math.atan2(P[0], P[1]))
    th = abs((th + pair.half_pitch) % (2 * pair.half_pitch) - pair.half_pitch)
    span = CURVATURE_ARC_MM / math.hypot(*P)
    theta = np.linspace(th - span, th + span, 21)
    W, into_cs = pair.wall.points(theta)
    # Least-squares circle x^2 + y^2 + D x + E y + F = 0 (Kasa), centre (-D/2, -E/2).
    A = np.column_stack([W[:, 0], W[:, 1], np.ones(len(W))])
    D, E, F = np.linalg.lstsq(A, -(W**2).sum(axis=1), rcond=None)[0]
    centre = np.array([-D / 2, -E / 2])
    radius = math.sqrt(max(centre @ centre - F, 0.0))
    # Concave CS (> 0): the centre on the FS side of the wall, against the normal into the CS.
    kappa_cs = (1.0 if float((centre - W[10]) @ into_cs[10]) < 0 else -1.0) / radius
    r_tip, t_tip, R = pair.wall.tip_radius, pair.tip_theta, math.hypot(*P)
    edge = None
    if seg is fs.flank[-1] and abs(u0 - seg.u_end) < 2 * h:
        edge = "FS tip corner"
        normal = _corner_normal(pair, st, P)
    elif math.hypot(R * math.sin(th) - r_tip * math.sin(t_tip), R * math.cos(th) - r_tip * math.cos(t_tip)) \
            < CURVATURE_ARC_MM:
        # Within the fitting arc of the corner: the fit would take wall beyond it, which is no CS material.
        edge = "CS tip corner"
    elif np.unique(pair.wall.piece_index(theta[5:16])).size > 1:
        edge = "CS wall crease"
    return Contact(float(table.phi[m]), point, normal, seg.name, kappa_fs, kappa_cs, edge, delta, lever)


def position_contacts(pair, gear, table, m: int) -> tuple[Contact, Contact | None]:
    """The first contact of table position ``m`` (closing at table.plus[m]) and the second, if any
    (module doc); ``m`` must close."""
    s = pair.samples
    last = len(s.points) - 1
    k = int(table.closest_plus[m])
    first = _geometry(pair, gear, table, m, np.clip(k + np.arange(-3, 4), 0, last), float(table.plus[m]),
                      float(table.lever_plus[m]))
    body, psi = table.body[m:m + 1], table.body[m:m + 1] - table.phi[m:m + 1]
    zero, d = np.zeros((1, 2)), table.plus[m:m + 1]
    carrying = table.carrying_plus[m:m + 1]
    st = tooth_state(gear, body + d, psi, zero, False)
    g = np.where(carrying[0], solid_clearance(pair.wall, pair.tip_theta, pair.half_pitch, to_cs(s.points, st)), np.inf)
    apart = np.hypot(*(s.points - first.point).T) >= SECOND_CONTACT_SEPARATION_MM
    local = (g <= np.roll(g, 1)) & (g <= np.roll(g, -1)) & apart & np.isfinite(g)
    if not local.any():
        return first, None
    i = int(np.argmin(np.where(local, g, np.inf)))
    window = np.clip(i + np.arange(-3, 4), 0, last)
    lever = float(contact_rates(gear, body, psi, zero, False, d, window[None, :], carrying=carrying)[0][0])
    if not lever > 0:
        return first, None
    probe = _geometry(pair, gear, table, m, window, float(d[0]), lever)
    if math.hypot(*(probe.point - first.point)) < SECOND_CONTACT_SEPARATION_MM:
        return first, None          # the zoom fell back onto the first contact
    gap = float(local_clearance(gear, body, psi, zero, False, d, probe.point[None, None, :])[0])
    return first, Contact(probe.phi, probe.point, probe.normal, probe.part, probe.kappa_fs, probe.kappa_cs,
                          probe.edge, float(d[0]) + gap / lever, lever)
