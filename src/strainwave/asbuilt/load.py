"""Load sharing under an output torque, the FS tooth's stiffness, root and contact stress.

Load sharing (the force negotiation of references 3b/3d): tooth j closes at delta_j (rad, from the
fixed-CS solver) with lever arm L_j (mm/rad); turned on by Delta, it carries the normal force
f_j = k_j max(0, L_j (Delta - delta_j)), and T = sum f_j L_j. T(Delta) is piecewise linear and
increasing, so Delta is found exactly; the mesh's torsional stiffness is dT/dDelta = sum k_j L_j^2
over the loaded teeth. With k_j = k0 max(0, cos 2 theta_j), L = R cos(alpha) and no clearance this
is the twin's model: K = R^2 cos^2(alpha) k0 sum max(0, cos 2 theta) and f_peak = T / (L sum cos 2 theta),
the uniform estimate W = pi T / (R z) being its continuous limit (tests check both).

Tooth stiffness (when [load] tooth_stiffness is left out): the FS tooth as a cantilever of its
actual half-thickness x(y), built in at the root circle, loaded by a unit normal force at the contact
height y_L with the normal at beta to the tooth's transverse axis (Timoshenko beam, plane strain
E' = E / (1 - nu^2), shear factor 1.2; Weber 1949, Cornell 1981 J. Mech. Des. 103:447):

    C = cos^2 beta / (E' b) int [12 (y_L - y)^2 / s^3 + 2.4 (1 + nu) / s] dy
        + sin^2 beta / (E' b) int dy / s + cos^2 beta 16.67 h^2 / (pi E' b s_0^2)

with s = 2 x the thickness; the last term is the rotation of the tooth's foundation (O'Donnell 1960,
J. Appl. Mech. 27:461, a tooth on a half-plane). The FS rim under the tooth bends too: the tooth's
moment F cos(beta) y_L (y_L measured from the neutral curve, the rim's middle surface) turns the rim
at the tooth, each side a span of one pitch p fixed at the next tooth and free to turn (but not to
move radially: the wave generator holds it) at this one, theta = M p / (4 E' I) per span (Young and
Budynas, Roark's Formulas for Stress and Strain, 7th ed. 2002, Table 8.1 case 3e, end moment on a
beam fixed at the far end), I = b s_r^3 / 12, both spans in parallel:

    C_rim = cos^2 beta y_L^2 / (8 E' I / p) = 3 p y_L^2 cos^2 beta / (2 E' b s_r^3)

(an isolated loaded tooth: neighbours loaded alike stiffen the rim to 6 E' I / p a span). The contact
flattens in series with these: the linearised Hertzian approach of a line contact of two bodies of the
same E (Yang and Lin 1987, "Hertzian damping, tooth friction and bending elasticity in gear impact
dynamics", J. Mech. Transm. Autom. Des. 109:189, k_h = pi E b / (4 (1 - nu^2)), independent of the
load and of the curvatures),

    C_h = 4 (1 - nu^2) / (pi E b),

so that no contact is stiffer than k_h however low on the tooth it lies (the CS tip corner a few tens of
micrometres above the S-tooth's root circle has almost no cantilever to bend). k = 1 / (C + C_rim + C_h)
(N/mm), each contact's own (at its height, with its normal): :func:`pair_compliance`.

Root stress: Lewis sigma = 6 M / (b s_F^2) at the weakest section (the largest sigma below the highest
contact), M = sum W_i (y_i - y)+ the moment of the bending components W_i = f_i cos(beta_i) of the
tooth's contacts (one or two), h_F = M / sum W_i, times the Dolan-Broghamer factor
K_t = H + (s_F / rho_F)^L (s_F / h_F)^M ((H, L, M) of the pressure angle, interpolated between 14.5,
20 and 25 deg; Dolan and Broghamer 1942, Univ. Illinois Bull. 335), rho_F the FS root round.
Contact: Hertz line contact p_max = sqrt(w E* / (pi R_x)), w = f / b, E* = E / (2 (1 - nu^2)),
1/R_x = kappa_FS - kappa_CS (convex FS on the concave CS; Johnson, Contact Mechanics, 1985, 4.2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_DOLAN = ((math.radians(14.5), 0.22, 0.20, 0.40), (math.radians(20.0), 0.18, 0.15, 0.45),
          (math.radians(25.0), 0.14, 0.11, 0.50))


@dataclass(frozen=True)
class Sharing:
    turn: float                 #: Delta (rad), the output's turn past the ideal position under T
    force: np.ndarray           #: normal force on each tooth (N)
    stiffness: float            #: dT/dDelta (N mm / rad)

    @property
    def loaded(self) -> int:
        return int(np.count_nonzero(self.force > 0))

    @property
    def peak(self) -> float:
        return float(np.max(self.force)) if self.force.size else 0.0


def share(delta, lever, stiffness, torque_nmm: float) -> Sharing:
    """Exact load sharing of ``torque_nmm`` (N mm) over teeth closing at ``delta`` (NaN: open)."""
    delta, lever = np.asarray(delta, float), np.asarray(lever, float)
    k = np.broadcast_to(np.asarray(stiffness, float), delta.shape)
    ok = np.isfinite(delta) & np.isfinite(lever) & (k > 0)
    order = np.argsort(np.where(ok, delta, np.inf))[: int(ok.sum())]
    d, a = delta[order], k[order] * lever[order] ** 2
    A, B = np.cumsum(a), np.cumsum(a * d)
    # T at each closing angle with the teeth before it loaded; the torque lies in the segment above.
    t_at = A * d - B
    n = int(np.searchsorted(np.append(t_at[1:], np.inf), torque_nmm, side="left"))
    turn = (torque_nmm + B[n]) / A[n]
    force = np.zeros(delta.shape)
    force[ok] = np.maximum(0.0, k[ok] * lever[ok] * (turn - delta[ok]))
    return Sharing(float(turn), force, float(A[n]))


def _section(points, y_max):
    """Tooth thickness s(y) = 2 x(y) below ``y_max`` from the right flank's points (root to tip)."""
    x, y = points[:, 0], points[:, 1]
    keep = (y <= y_max) & (x > 0)
    y, x = y[keep], x[keep]
    order = np.argsort(y)
    return y[order], 2 * x[order]


def tooth_compliance(flank_points, contact, normal, face_width, youngs, poisson) -> float:
    """Normal compliance (mm/N) of the FS tooth at ``contact`` (tooth frame), see module doc."""
    y, s = _section(flank_points, contact[1])
    e1 = youngs / (1 - poisson**2)
    c2 = normal[0] ** 2 / float(np.dot(normal, normal))
    h = contact[1] - y
    bend = np.trapezoid(12 * h**2 / s**3 + 2.4 * (1 + poisson) / s, y)
    comp = np.trapezoid(1 / s, y)
    found = 16.67 * (contact[1] - y[0]) ** 2 / (math.pi * s[0] ** 2)
    return float((c2 * (bend + found) + (1 - c2) * comp) / (e1 * face_width))


def rim_compliance(contact, normal, face_width, youngs, poisson, pitch, rim_thickness) -> float:
    """Normal compliance (mm/N) added by the rim's local bending under the tooth (module doc)."""
    e1 = youngs / (1 - poisson**2)
    c2 = normal[0] ** 2 / float(np.dot(normal, normal))
    return float(3 * pitch * contact[1] ** 2 * c2 / (2 * e1 * face_width * rim_thickness**3))


def dolan_broghamer(pressure_angle: float) -> tuple[float, float, float]:
    angles = [r[0] for r in _DOLAN]
    return tuple(float(np.interp(pressure_angle, angles, [r[i] for r in _DOLAN])) for i in (1, 2, 3))


def contact_compliance(face_width, youngs, poisson) -> float:
    """Linearised Hertzian approach (mm/N) of a line contact of two bodies of modulus E (module doc)."""
    return 4 * (1 - poisson**2) / (math.pi * youngs * face_width)


def pair_compliance(flank_points, contact, normal, face_width, youngs, poisson, pitch, rim_thickness) -> dict:
    """The normal compliance (mm/N) at ``contact`` and its parts, tooth, rim and contact, in series."""
    parts = {"tooth": tooth_compliance(flank_points, contact, normal, face_width, youngs, poisson),
             "rim": rim_compliance(contact, normal, face_width, youngs, poisson, pitch, rim_thickness),
             "contact": contact_compliance(face_width, youngs, poisson)}
    return {**parts, "total": sum(parts.values())}


def root_stress(flank_points, loads, face_width, root_round, pressure_angle) -> dict:
    """Lewis stress at the weakest section with the Dolan-Broghamer factor (MPa) under ``loads``, a list
    of (contact, normal, force) of one tooth, see module doc."""
    y, s = _section(flank_points, max(c[1] for c, _, _ in loads))
    w = [f * abs(n[0]) / math.hypot(*n) for _, n, f in loads]
    moment = sum(wi * np.maximum(0.0, c[1] - y) for wi, (c, _, _) in zip(w, loads))
    k = int(np.argmax(moment / s**2))
    bending = sum(wi for wi, (c, _, _) in zip(w, loads) if c[1] > y[k])
    nominal = 6 * moment[k] / (face_width * s[k] ** 2)
    h = moment[k] / bending
    H, L, M = dolan_broghamer(pressure_angle)
    kt = H + (s[k] / root_round) ** L * (s[k] / h) ** M
    return {"lewis_mpa": float(nominal), "stress_concentration": float(kt), "root_stress_mpa": float(kt * nominal),
            "section_thickness_mm": float(s[k]), "section_height_mm": float(h)}


def hertz(force, face_width, curvature_fs, curvature_cs, youngs, poisson) -> dict:
    """Hertz line contact of the convex FS flank on the CS (curvatures 1/mm; CS concave > 0)."""
    rel = curvature_fs - curvature_cs
    if rel <= 0:
        return {"contact_stress_mpa": float("nan"), "relative_radius_mm": float("inf"),
                "half_width_mm": float("nan")}
    rx = 1 / rel
    e_star = youngs / (2 * (1 - poisson**2))
    w = force / face_width
    return {"contact_stress_mpa": math.sqrt(w * e_star / (math.pi * rx)), "relative_radius_mm": rx,
            "half_width_mm": math.sqrt(4 * w * rx / (math.pi * e_star))}
