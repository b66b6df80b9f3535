"""Brute-force swept boundary: the CS wall computed without the envelope equation.

This is the independent check of :mod:`strainwave.meshing.envelope` and :mod:`strainwave.meshing.circular_spline`.
Along each ray at polar angle theta (CS frame g, rad from y_g towards x_g) it finds how far out the
moving FS tooth reaches, over every position phi, by plain geometry:

1. the exact FS outline (right flank and tip land, evaluated by Eq. 1 at any parameter) is placed in
   the CS frame at every phi of a dense grid (Eq. 5's transformation only);
2. where the outline's polyline crosses the ray, the crossing radius is interpolated, and the best
   few local maxima over phi are kept;
3. each maximum is polished by a golden-section search over phi in which every evaluation puts the
   tooth at that phi and solves exactly (bracketed root in the segment parameter) for where its
   outline crosses the ray.

Nothing here uses f(u, phi) = 0 or its branches, so agreement with the envelope-built wall checks
the envelope condition, the branch tracing, the assembly and the interpolation together.
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.meshing.roots import solve_bracketed
from strainwave.drive.kinematics import MotionState, to_cs

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def _outline(fs):
    return list(fs.flank) + [fs.tip_land]


def _crossing_radius(segments, motion, phi, theta, samples: int) -> np.ndarray:
    """Largest R where the FS outline at phi[j] crosses the ray theta[j] (exact), -inf if none."""
    state = motion.state(phi)
    st = state.per_point()
    best = np.full(phi.shape, -np.inf)
    for seg in segments:
        u = np.linspace(seg.u_start, seg.u_end, samples)
        P = to_cs(seg.point(u)[None, :, :], st)                 # (J, n, 2)
        d = np.arctan2(P[..., 0], P[..., 1]) - theta[:, None]
        j, k = np.nonzero(np.signbit(d[:, :-1]) != np.signbit(d[:, 1:]))
        if j.size == 0:
            continue
        sj = MotionState(state.turn[j], state.turn_rate[j], state.origin[j], state.origin_rate[j])

        def g(z, sj=sj, seg=seg, j=j):
            Q = to_cs(seg.point(z), sj)
            return np.arctan2(Q[:, 0], Q[:, 1]) - theta[j]

        root = solve_bracketed(g, u[k], u[k + 1], d[j, k], d[j, k + 1])
        Q = to_cs(seg.point(root), sj)
        np.maximum.at(best, j, np.hypot(Q[:, 0], Q[:, 1]))
    return best


def swept_wall(fs, motion, theta, phi_count: int = 7201, samples: int = 600,
               phi_range=(-math.pi / 2, math.pi / 2), maxima: int = 3) -> np.ndarray:
    """R (mm) reached by the moving FS tooth along each ray ``theta`` (rad): the CS wall by brute force."""
    theta = np.asarray(theta, dtype=float)
    segments = _outline(fs)
    phi = np.linspace(phi_range[0], phi_range[1], phi_count)
    # Dense table of polyline crossings: R_lin[phi, theta].
    table = np.full((phi.size, theta.size), -np.inf)
    order = np.argsort(theta)
    ts = theta[order]
    chunk = 256
    for a in range(0, phi.size, chunk):
        ph = phi[a:a + chunk]
        state = motion.state(ph)
        st = state.per_point()
        for seg in segments:
            u = np.linspace(seg.u_start, seg.u_end, samples)
            P = to_cs(seg.point(u)[None, :, :], st)
            th = np.arctan2(P[..., 0], P[..., 1])
            R = np.hypot(P[..., 0], P[..., 1])
            t0, t1 = th[:, :-1], th[:, 1:]
            lo = np.searchsorted(ts, np.minimum(t0, t1), side="left")
            hi = np.searchsorted(ts, np.maximum(t0, t1), side="right")
            count = (hi - lo).ravel()
            if not count.any():
                continue
            edge = np.repeat(np.arange(count.size), count)
            first = np.repeat(lo.ravel(), count)
            offs = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
            tj = first + offs
            row, col = np.divmod(edge, t0.shape[1])
            ta, tb = t0[row, col], t1[row, col]
            w = np.where(tb != ta, (ts[tj] - ta) / np.where(tb != ta, tb - ta, 1.0), 0.0)
            r = R[row, col] * (1 - w) + R[row, col + 1] * w
            np.maximum.at(table, (a + row, order[tj]), r)
    # Local maxima over phi for each theta; refine the best few.
    inner = (table[1:-1] >= table[:-2]) & (table[1:-1] >= table[2:]) & np.isfinite(table[1:-1])
    cand = np.where(inner, table[1:-1], -np.inf)
    top = np.argsort(-cand, axis=0)[:maxima]                 # (maxima, ntheta) indices into 1..n-2
    jj = np.tile(np.arange(theta.size), maxima)
    kk = top.ravel() + 1
    valid = np.isfinite(cand[top.ravel(), jj])
    jj, kk = jj[valid], kk[valid]
    a, b = phi[kk - 1], phi[kk + 1]
    th_j = theta[jj]
    c = b - _GOLDEN * (b - a)
    d = a + _GOLDEN * (b - a)
    fc = _crossing_radius(segments, motion, c, th_j, samples)
    fd = _crossing_radius(segments, motion, d, th_j, samples)
    for _ in range(60):
        # Golden-section step for a maximum: keep [a, d] when f(c) >= f(d), else [c, b]; the kept
        # interior point is reused, so each step costs one new evaluation per bracket.
        left = fc >= fd
        a_next = np.where(left, a, c)
        b_next = np.where(left, d, b)
        c_next = np.where(left, b_next - _GOLDEN * (b_next - a_next), d)
        d_next = np.where(left, c, a_next + _GOLDEN * (b_next - a_next))
        f_new = _crossing_radius(segments, motion, np.where(left, c_next, d_next), th_j, samples)
        fc, fd = np.where(left, f_new, fd), np.where(left, fc, f_new)
        a, b, c, d = a_next, b_next, c_next, d_next
        if np.max(b - a) < 1e-10:
            break
    # Only exact crossings count: the polyline table can overestimate where the outline meets the ray
    # at a shallow angle (chord error / sin of that angle).
    out = np.full(theta.size, -np.inf)
    np.maximum.at(out, jj, np.maximum(fc, fd))
    return out
