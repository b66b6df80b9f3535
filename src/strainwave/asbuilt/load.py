"""Load sharing under an output torque, the FS tooth's stiffness, root and contact stress.

Load sharing (the force negotiation of references 3b/3d): contact i of tooth j closes at delta_ji (rad,
from the fixed-CS solver) with lever arm L_ji (mm/rad); turned on by Delta, its rigid approach is
u_ji = L_ji (Delta - delta_ji). A tooth's contacts share its cantilever and rim, so its normal forces
f_j (one or two) obey the complementarity of a tooth with the compliance matrix C_j (mm/N, below):
f_j >= 0, C_j f_j >= u_j, f_ji (C_j f_j - u_j)_i = 0 (the loaded contacts close, the others stay open),
and T = sum_j L_j . f_j. C_j is symmetric positive definite, so each tooth's forces are unique and
piecewise linear in Delta (one linear piece per set of loaded contacts), and T(Delta) is piecewise
linear and increasing: :func:`share_steps` collects the ends of every tooth's pieces and solves
T(Delta) = T exactly on the piece that holds it, at every generator step at once. The mesh's torsional stiffness is dT/dDelta =
sum_j L_A^T C_AA^-1 L_A over each tooth's loaded contacts A. With one contact per tooth, k_j = 1 / C_j,
f_j = k_j max(0, L_j (Delta - delta_j)) and dT/dDelta = sum k_j L_j^2; with
k_j = k0 max(0, cos 2 theta_j), L = R cos(alpha) and no clearance this is the twin's model:
K = R^2 cos^2(alpha) k0 sum max(0, cos 2 theta) and f_peak = T / (L sum cos 2 theta), whose continuous
limit is the uniform estimate of the normal load pi T / (z L) = pi T / (R z cos alpha), pi T / (R z)
along the pitch circle (tests check both).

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
(N/mm), each contact's own (at its height, with its normal): the diagonal of :func:`compliance_matrix`.

Two contacts i, j of one tooth (heights y_i, y_j; unit normals n_i, n_j, n_x = cos beta and n_y = sin beta
signed) are coupled through the tooth's cantilever and rim, which both deflect: C_ij, the approach at i
under a unit normal force at j, is the same integrals over the section below both (y < min(y_i, y_j)),

    C_ij = n_xi n_xj / (E' b) {int [12 (y_i - y)(y_j - y) / s^3 + 2.4 (1 + nu) / s] dy + 16.67 h_i h_j / (pi s_0^2)}
           + n_yi n_yj / (E' b) int dy / s + 3 p y_i y_j n_xi n_xj / (2 E' b s_r^3) + C_h [i = j],

symmetric (Maxwell-Betti), C_ii the one-contact compliance above; the Hertz approach is each contact's
own (local, on the diagonal): :func:`compliance_matrix`. Two contacts at one point are then the tooth
carrying their sum in series with their two Hertz contacts in parallel, 1 / (C_b + C_h / 2), where two
uncoupled springs gave 2 / (C_b + C_h). As for one contact, the moment of the force's component along the
tooth about the section's middle is left out, and the CS tooth does not bend (it is rigid here).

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

import numpy as np

from strainwave.errors import ConvergenceError, GeometryError

_DOLAN = ((math.radians(14.5), 0.22, 0.20, 0.40), (math.radians(20.0), 0.18, 0.15, 0.45),
          (math.radians(25.0), 0.14, 0.11, 0.50))


def _active_sets(count: int) -> list[tuple[int, ...]]:
    """Every set of loaded contacts among ``count``, the empty one first."""
    return [tuple(i for i in range(count) if s >> i & 1) for s in range(2**count)]


def _pieces(delta, lever, compliance):
    """Each tooth's forces and gaps as lines in Delta, one per set of loaded contacts: the slopes and
    intercepts of the forces (n, S, c) (zero off the set) and of the gaps C f - u turned into forces,
    (C f - u)_i / C_ii (n, S, c) (zero on the set), and which sets hold only present contacts (n, S)."""
    n, c = delta.shape
    sets = _active_sets(c)
    shape = (n, len(sets), c)
    fp, fq, gp, gq = (np.zeros(shape) for _ in range(4))
    present = np.isfinite(delta) & np.isfinite(lever)
    allowed = np.ones((n, len(sets)), bool)
    d, L = np.where(present, delta, 0.0), np.where(present, lever, 0.0)
    # A missing contact neither couples nor carries: unit diagonal, no off-diagonal terms.
    both = present[:, :, None] & present[:, None, :]
    C = np.where(both, compliance, 0.0) + np.where(present, 0.0, 1.0)[:, :, None] * np.eye(c)
    # A tooth's compliance is a Gram matrix plus Hertz's diagonal: finite, symmetric, positive definite.
    # Anything else has no unique sharing (the sets below would pick one silently).
    if not (np.isfinite(C).all() and np.allclose(C, C.transpose(0, 2, 1), rtol=1e-12, atol=0.0)):
        raise GeometryError("load sharing: a tooth's contact compliance is not finite and symmetric")
    try:
        np.linalg.cholesky(C)
    except np.linalg.LinAlgError:
        raise GeometryError("load sharing: a tooth's contact compliance is not positive definite") from None
    diag = np.diagonal(C, axis1=1, axis2=2)
    for k, on in enumerate(sets):
        on, off = list(on), [i for i in range(c) if i not in on]
        allowed[:, k] = present[:, on].all(axis=1)
        if on:
            inv = np.linalg.inv(C[np.ix_(range(n), on, on)])
            fp[:, k, on] = np.einsum("nij,nj->ni", inv, L[:, on])
            fq[:, k, on] = -np.einsum("nij,nj->ni", inv, L[:, on] * d[:, on])
        if off:
            cross = C[np.ix_(range(n), off, on)]
            gp[:, k, off] = (np.einsum("nij,nj->ni", cross, fp[:, k, on]) - L[:, off]) / diag[:, off]
            gq[:, k, off] = (np.einsum("nij,nj->ni", cross, fq[:, k, on]) + L[:, off] * d[:, off]) / diag[:, off]
    return fp, fq, gp, gq, allowed


def _loaded(pieces, turn):
    """Each tooth's set of loaded contacts at ``turn`` ((K,) a step, the pieces (K, n, S, c)): the one
    whose forces are >= 0 and whose open contacts stay open (C positive definite: exactly one, up to
    rounding; two that agree at an end), (K, n)."""
    fp, fq, gp, gq, allowed = pieces
    t = np.asarray(turn, float)[:, None, None, None]
    worst = np.maximum((-(fp * t + fq)).max(axis=3), (-(gp * t + gq)).max(axis=3))
    return np.argmin(np.where(allowed, worst, np.inf), axis=2)


def share_steps(delta, lever, compliance, torque_nmm: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact load sharing of ``torque_nmm`` (N mm) at each of K generator steps over teeth with contacts
    closing at ``delta`` (K, n, c) (rad, NaN: no such contact) with levers ``lever`` (K, n, c) (mm/rad),
    each tooth's contacts coupled by its compliance matrix ``compliance`` (K, n, c, c) (mm/N), see module
    doc: the output's turn (K,) (rad), the forces (K, n, c) (N) and dT/dDelta (K,) (N mm/rad).
    ``torque_nmm`` > 0. The steps are solved together (one set of array operations for all). ConvergenceError
    where the forces miss the torque or leave a contact unloaded that the turn closes."""
    delta, lever, compliance = (np.asarray(v, float) for v in (delta, lever, compliance))
    K, n, c = delta.shape
    # Each step's teeth with a contact first (most of a drive's teeth are out of mesh and carry
    # nothing), the rest cut: the sharing over them is the sharing over all.
    present = (np.isfinite(delta) & np.isfinite(lever)).any(axis=2)
    width = max(1, int(present.sum(axis=1).max()))
    teeth = np.argsort(~present, axis=1, kind="stable")[:, :width]
    pick = teeth[:, :, None]
    d, L = np.take_along_axis(delta, pick, axis=1), np.take_along_axis(lever, pick, axis=1)
    C = np.take_along_axis(compliance, teeth[:, :, None, None], axis=1)
    flat = _pieces(d.reshape(-1, c), L.reshape(-1, c), C.reshape(-1, c, c))
    pieces = tuple(v.reshape((K, width) + v.shape[1:]) for v in flat)
    fp, fq, gp, gq, allowed = pieces
    lever0 = np.where(np.isfinite(L), L, 0.0)
    ts, tq = (np.einsum("kmsc,kmc->kms", f, lever0) for f in (fp, fq))
    with np.errstate(divide="ignore", invalid="ignore"):
        ends = np.concatenate([-fq / fp, -gq / gp], axis=3)
    ends = np.where(allowed[..., None] & np.isfinite(ends), ends, np.inf).reshape(K, -1)
    ends.sort(axis=1)
    count = np.isfinite(ends).sum(axis=1)
    if not count.all():
        raise GeometryError(f"no contact closes at {int((count == 0).sum())} of the {K} generator steps: "
                            "no load sharing")
    steps = np.arange(K)

    def carried(k, turn):
        rows = (steps[:, None], np.arange(width)[None, :], k)
        return np.sum(ts[rows] * turn[:, None] + tq[rows], axis=1), rows

    # T is 0 at the first end (below every closing) and increasing: bisect each step for the first end
    # reaching T.
    lo, hi = np.zeros(K, dtype=int), count.copy()
    while (open_ := hi - lo > 1).any():
        mid = (lo + hi) // 2
        turn = ends[steps, mid]
        below = carried(_loaded(pieces, turn), turn)[0] < torque_nmm
        lo, hi = np.where(open_ & below, mid, lo), np.where(open_ & ~below, mid, hi)
    a = ends[steps, lo]
    # T is linear from ``a`` to the next end (or beyond the last): its sets of loaded contacts hold there.
    inside = np.where(hi < count, (a + ends[steps, np.minimum(hi, ends.shape[1] - 1)]) / 2, a + 1.0)
    k = _loaded(pieces, inside)
    at_a, rows = carried(k, a)
    slope = np.sum(ts[rows], axis=1)
    turn = a + (torque_nmm - at_a) / slope
    picked = np.maximum(fp[rows] * turn[:, None, None] + fq[rows], 0.0)
    force = np.zeros((K, n, c))
    np.put_along_axis(force, pick, picked, axis=1)
    total = np.sum(force * np.nan_to_num(lever), axis=(1, 2))
    if not np.all(np.abs(total - torque_nmm) <= 1e-9 * torque_nmm):
        worst = int(np.argmax(np.abs(total - torque_nmm)))
        raise ConvergenceError(f"load sharing carries {total[worst]:.9g} N mm of {torque_nmm:.9g}")
    # Any piece carries T at its own turn: the picked one is the sharing only where the contacts it
    # leaves unloaded stay open, C f >= u (complementarity, module doc), within 1e-9 of the step's
    # largest rigid approach u = L (Delta - delta).
    closes = np.isfinite(d) & np.isfinite(L)
    approach = np.where(closes, L * (turn[:, None, None] - d), 0.0)
    coupled = np.where(closes[..., :, None] & closes[..., None, :], C, 0.0)
    gap = np.einsum("kmij,kmj->kmi", coupled, picked) - approach
    tolerance = 1e-9 * np.abs(approach).max(axis=(1, 2))
    shut = closes & (picked == 0) & (gap < -tolerance[:, None, None])
    if shut.any():
        worst = int(np.argmax(shut.any(axis=(1, 2))))
        raise ConvergenceError(f"load sharing leaves a contact unloaded that the turn closes (by "
                               f"{-gap[worst][shut[worst]].min():.3g} mm) at {int(shut.any(axis=(1, 2)).sum())} of the "
                               f"{K} generator steps: the loaded contacts picked are not the sharing")
    return turn, force, slope


def _section(points, y_max):
    """Tooth thickness s(y) = 2 x(y) below ``y_max`` from the right flank's points (root to tip)."""
    x, y = points[:, 0], points[:, 1]
    keep = (y <= y_max) & (x > 0)
    y, x = y[keep], x[keep]
    order = np.argsort(y)
    return y[order], 2 * x[order]


def _cantilever(flank_points, p, n, q, m, poisson) -> float:
    """E' b times the FS tooth's approach at ``p`` (normal ``n``) under a unit normal force at ``q``
    (normal ``m``): tooth frame, unit normals (module doc)."""
    y, s = _section(flank_points, min(p[1], q[1]))
    bend = np.trapezoid(12 * (p[1] - y) * (q[1] - y) / s**3 + 2.4 * (1 + poisson) / s, y)
    found = 16.67 * (p[1] - y[0]) * (q[1] - y[0]) / (math.pi * s[0] ** 2)
    return float(n[0] * m[0] * (bend + found) + n[1] * m[1] * np.trapezoid(1 / s, y))


def dolan_broghamer_applies(pressure_angle: float) -> bool:
    """The fit's table spans 14.5 to 25 deg; beyond, :func:`dolan_broghamer` holds its end row."""
    return _DOLAN[0][0] <= pressure_angle <= _DOLAN[-1][0]


def dolan_broghamer(pressure_angle: float) -> tuple[float, float, float]:
    angles = [r[0] for r in _DOLAN]
    return tuple(float(np.interp(pressure_angle, angles, [r[i] for r in _DOLAN])) for i in (1, 2, 3))


def contact_compliance(face_width, youngs, poisson) -> float:
    """Linearised Hertzian approach (mm/N) of a line contact of two bodies of modulus E (module doc)."""
    return 4 * (1 - poisson**2) / (math.pi * youngs * face_width)


def compliance_matrix(flank_points, points, normals, face_width, youngs, poisson, pitch, rim_thickness) -> dict:
    """The compliance matrix (mm/N) of one FS tooth's contacts at ``points`` (k, 2) with normals
    (k, 2) (tooth frame), its parts tooth, rim and contact (k, k) each and their sum (module doc)."""
    points = np.asarray(points, float)
    normals = np.asarray(normals, float)
    normals = normals / np.hypot(normals[:, 0], normals[:, 1])[:, None]
    e1b = youngs / (1 - poisson**2) * face_width
    # Maxwell-Betti: the approach at p under a force at q is the approach at q under one at p, so one
    # triangle is computed and mirrored (the two orders of the products differ in the last bit).
    k = len(points)
    tooth = np.zeros((k, k))
    for i in range(k):
        for j in range(i, k):
            tooth[i, j] = tooth[j, i] = _cantilever(flank_points, points[i], normals[i], points[j], normals[j], poisson)
    tooth /= e1b
    arm = points[:, 1] * normals[:, 0]
    rim = 3 * pitch * np.outer(arm, arm) / (2 * e1b * rim_thickness**3)
    contact = contact_compliance(face_width, youngs, poisson) * np.eye(len(points))
    return {"tooth": tooth, "rim": rim, "contact": contact, "total": tooth + rim + contact}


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
