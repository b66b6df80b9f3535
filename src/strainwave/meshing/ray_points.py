"""Exact envelope points on rays, and the exact phi range of a conjugate stretch (no equations of their
own: the envelope condition f(u, phi) = 0 of Eq. 5 is :mod:`strainwave.meshing.envelope`'s).

The point of a smooth FS segment's envelope on the ray at polar angle theta is the (u, phi) with
f(u, phi) = 0 and polar angle theta, found by Newton's method from the candidate's exact samples;
the FS tip corner's point on a ray by a bracketed solve in phi (its polar angle is monotone along its
path). A fold of an envelope (f = 0 and df/du = 0) bounds the phi of a stretch from inside. Every
stretch's ends are solved for together (one motion and one profile evaluation per Newton step for
all of them); each stretch's iteration stops when its own points have converged, so every answer is
the one it gets when solved alone.
"""

from __future__ import annotations

import math

import numpy as np

from strainwave.drive.kinematics import to_cs
from strainwave.errors import ConvergenceError
from strainwave.geometry.segment_set import SegmentSet
from strainwave.meshing.circular_spline import Candidate
from strainwave.meshing.envelope import _condition_terms
from strainwave.meshing.roots import maximise_bracketed, solve_bracketed

CORNER = "FS tip corner"


class PointSolver:
    """Exact envelope points on a ray: (u, phi) with f(u, phi) = 0 and polar angle theta (or the corner's).

    ``segments`` maps FS part names to segments; ``corner`` is the tip corner (tooth frame).
    """

    def __init__(self, segments: dict, corner, motion):
        self.segments = segments
        self.corner = np.asarray(corner, dtype=float)
        self.motion = motion
        self._index = {name: g for g, name in enumerate(segments)}
        self._profiles = SegmentSet(segments.values())
        self._span = np.array([abs(s.u_end - s.u_start) for s in segments.values()])

    def _theta(self, seg, u, phi):
        p = seg.point(u) if seg is not None else np.broadcast_to(self.corner, u.shape + (2,))
        P = to_cs(p, self.motion.state(phi))
        return np.arctan2(P[..., 0], P[..., 1])

    def phi_at(self, cand: Candidate, theta) -> np.ndarray:
        """Exact phi (rad) at which ``cand``'s curve passes the rays ``theta`` (inside its theta range)."""
        return self.phi_at_many([(cand, theta)])[0]

    def phi_at_many(self, requests) -> list:
        """:meth:`phi_at` of several (candidate, theta) ``requests``: the corner's rays in one bracketed
        solve, the smooth segments' rays in one Newton iteration (each request's answer its own)."""
        out = [None] * len(requests)
        corner, smooth = [], []
        for n, (cand, theta) in enumerate(requests):
            theta = np.atleast_1d(np.asarray(theta, dtype=float))
            (corner if cand.source == CORNER else smooth).append((n, cand, theta))
        if corner:
            for (n, _c, _t), phi in zip(corner, self._split(self._corner(corner), corner)):
                out[n] = phi
        if smooth:
            theta = np.concatenate([t for _n, _c, t in smooth])
            u0 = np.concatenate([np.interp(t, c.theta, c.u) for _n, c, t in smooth])
            phi0 = np.concatenate([np.interp(t, c.theta, c.phi) for _n, c, t in smooth])
            member = np.concatenate([np.full(t.size, self._index[c.source]) for _n, c, t in smooth])
            group = np.concatenate([np.full(t.size, i) for i, (_n, _c, t) in enumerate(smooth)])

            def residual(uu, pp, at):
                f, th = self._terms(member[at], uu, pp)
                return f, th - theta[at]

            _, phi = self._newton(member, u0, phi0, residual, group, "the envelope point on a ray")
            for (n, _c, _t), part in zip(smooth, self._split(phi, smooth)):
                out[n] = part
        return out

    @staticmethod
    def _split(values, requests):
        bounds = np.cumsum([t.size for _n, _c, t in requests])[:-1]
        return np.split(values, bounds)

    def _corner(self, requests):
        # The corner's polar angle is monotone along its candidate: bracket each ray between the
        # neighbouring exact samples and solve (safeguarded, to 1e-15 rad).
        lo, hi = [], []
        for _n, cand, theta in requests:
            k = np.clip(np.searchsorted(cand.theta, theta, side="right") - 1, 0, cand.theta.size - 2)
            lo.append(cand.phi[k])
            hi.append(cand.phi[k + 1])
        lo, hi = np.concatenate(lo), np.concatenate(hi)
        theta = np.concatenate([t for _n, _c, t in requests])
        zeros = np.zeros(theta.shape)

        def g(p):
            return self._theta(None, zeros, p) - theta

        return solve_bracketed(g, lo, hi, g(lo), g(hi), xtol=1e-15)

    def _terms(self, member, u, phi):
        """f(u, phi) and the point's polar angle at every (u, phi) of FS segment ``member`` (an index per
        point; one motion and one profile call)."""
        x, y, nx, ny = self._profiles.components(u.ravel(), np.broadcast_to(member, u.shape).ravel())
        x, y, nx, ny = (v.reshape(u.shape) for v in (x, y, nx, ny))
        state = self.motion.state(phi)
        k, a, b = _condition_terms(state)
        f = (nx * y - ny * x) * k + nx * a + ny * b
        c, s = state.rotation
        # The point in the CS frame as to_cs gives it.
        px = x * c + y * s + state.origin[..., 0]
        py = -x * s + y * c + state.origin[..., 1]
        return f, np.arctan2(px, py)

    def _newton(self, member, u, phi, residual, group, what: str):
        """Newton's method on two residuals of (u, phi), Jacobian by central differences (steps 1e-6).

        Points of one ``group`` are iterated together until all of them have converged, independently
        of the other groups; ``residual(uu, pp, at)`` is evaluated at the points ``at`` still open.
        """
        u, phi = u.astype(float), phi.astype(float)
        span = self._span[member]
        hu, hp = 1e-6 * span, 1e-6
        zero = np.zeros(u.shape)
        du_ = np.stack([zero, hu, -hu, zero, zero])
        dp_ = np.array([0.0, 0.0, 0.0, hp, -hp])[:, None]
        at = np.arange(u.size)
        for _ in range(40):
            uu, pp = u[at], phi[at]
            r1, r2 = residual(uu[None, :] + du_[:, at], pp[None, :] + dp_, at)
            h2 = 2 * hu[at]
            a11, a21 = (r1[1] - r1[2]) / h2, (r2[1] - r2[2]) / h2
            a12, a22 = (r1[3] - r1[4]) / (2 * hp), (r2[3] - r2[4]) / (2 * hp)
            det = a11 * a22 - a12 * a21
            with np.errstate(divide="ignore", invalid="ignore"):
                du = (r1[0] * a22 - r2[0] * a12) / det
                dp = (a11 * r2[0] - a21 * r1[0]) / det
            if not np.all(np.isfinite(du) & np.isfinite(dp)):
                break
            u[at], phi[at] = uu - du, pp - dp
            small = (np.abs(du) <= 1e-13 * span[at]) & (np.abs(dp) <= 1e-13)
            # A group is done when every one of its points took a small step.
            open_groups = np.unique(group[at][~small])
            at = at[np.isin(group[at], open_groups)]
            if not at.size:
                return u, phi
        names = sorted({self._profiles.members[g].name for g in np.unique(member[at])})
        raise ConvergenceError(f"conjugate: {what} of {', '.join(names)} did not converge")

    def fold(self, cand: Candidate, k: int) -> tuple[float, float]:
        """The fold of ``cand``'s envelope next to its sample k: f = 0 and df/du = 0; (theta, phi)."""
        g = self._index[cand.source]
        h = 1e-5 * self._span[g]

        def residual(uu, pp, _at):
            f, _ = self._terms(g, uu, pp)
            f_p, _ = self._terms(g, uu + h, pp)
            f_m, _ = self._terms(g, uu - h, pp)
            return f, (f_p - f_m) / (2 * h)

        member = np.array([g])
        u, phi = self._newton(member, np.array([cand.u[k]]), np.array([cand.phi[k]]), residual,
                              np.zeros(1, dtype=int), "a fold")
        _, th = self._terms(g, u, phi)
        return float(th[0]), float(phi[0])


def phi_ranges(solver: PointSolver, items) -> list:
    """Exact (min, max) of the generating phi over each (candidate, theta_a, theta_b, refine) of ``items``.

    phi is monotone along a corner path; along a smooth segment's envelope an extreme inside the
    stretch is a fold (f = 0 and df/du = 0), solved for from the best sample next to it (without
    ``refine``, the exact samples and the ends interpolated between them: root contact, which counts
    for no figure but its report). Every refined stretch's ends are solved for together.
    """
    refined = [(cand, np.array([a, b])) for cand, a, b, refine in items if refine]
    ends = iter(solver.phi_at_many(refined)) if refined else iter(())
    out = []
    for cand, a, b, refine in items:
        inside = (cand.theta > a) & (cand.theta < b)
        if not refine:
            e = np.interp([a, b], cand.theta, cand.phi)
            out.append((float(min(e.min(), cand.phi[inside].min(initial=np.inf))),
                        float(max(e.max(), cand.phi[inside].max(initial=-np.inf)))))
            continue
        e = next(ends)
        lo, hi = float(e.min()), float(e.max())
        if cand.source != CORNER and np.any(inside):
            lo, hi = _folds(solver, cand, a, b, inside, lo, hi)
        out.append((lo, hi))
    return out


def _folds(solver: PointSolver, cand: Candidate, a: float, b: float, inside, lo: float, hi: float):
    """(lo, hi) widened by the folds of ``cand``'s envelope inside theta in (a, b)."""
    idx = np.nonzero(inside)[0]
    for sign in (1.0, -1.0):
        k = idx[int(np.argmax(sign * cand.phi[idx]))]
        if sign * cand.phi[k] <= sign * (hi if sign > 0 else lo):
            continue
        t_lo = cand.theta[k - 1] if k > 0 else a
        t_hi = cand.theta[k + 1] if k + 1 < cand.theta.size else b
        try:
            th, ph = solver.fold(cand, k)
        except ConvergenceError:
            th = math.nan
        if not max(a, t_lo) <= th <= min(b, t_hi):
            # Newton's method on the fold failed or left the neighbours (a degenerate fold, e.g. on a
            # near-circular tip land): golden-section search on the exact points instead.
            _, best = maximise_bracketed(lambda t: sign * solver.phi_at(cand, t), np.array([max(a, t_lo)]),
                                         np.array([min(b, t_hi)]), xtol=1e-9)
            ph = sign * float(best[0])
        lo, hi = (lo, max(hi, ph)) if sign > 0 else (min(lo, ph), hi)
    return lo, hi
