"""The circular spline tooth: outer boundary of the region swept by the moving FS tooth (Eq. 5).

CS frame g (x_g, y_g): origin at the common centre, y_g along the axis of a CS tooth *space*; the
space's right wall is at x_g > 0. The wall is described in polar form, R_wall(theta), theta the polar
angle from y_g towards x_g (rad) and R the distance from the centre (mm): along a ray at theta the
swept FS material reaches out to R_wall(theta) and the CS material begins there. That is the paper's
"outside envelope" (docs/readings.md, "CS profile"); the CS tooth is the part at R >= r_aG (its tip circle).

Every envelope point and every point on the FS tip corner's path lies in the swept region, and its
boundary is made of such points, so R_wall(theta) is the largest R among all candidate curves (every
branch of every FS segment's envelope, and the corner path) at theta. Each candidate is cut into
pieces on which theta is monotone and interpolated as a cubic Hermite R(theta) through its
exact points with their exact slopes dR/dtheta (from the envelope tangent), so that the wall is known
between points to far better than a nanometre; where the winning candidate changes the crossing is
solved for exactly. The result is a :class:`CSWall`: a list of :class:`WallPiece`, each saying which
FS part forms which stretch of the CS profile.

The wall is a graph over theta as long as no part of it is radial or overhanging; that holds for
pressure angles well above zero and is checked (``CSWall.overhang``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from strainwave.geometry.brent import brent_root
from strainwave.geometry.curves import length
from strainwave.meshing.envelope import Branch
from strainwave.meshing.hermite import Hermite
from strainwave.errors import GeometryError


@dataclass(frozen=True)
class WallPiece:
    """A stretch theta in [theta_start, theta_end] of the CS wall formed by one candidate curve.

    ``source`` is the FS part (or ``"FS tip corner"``); ``radius`` the spline R(theta), ``phi`` and
    ``u`` the motion and profile parameters along it (linear in theta between exact points).
    """

    source: str
    theta_start: float
    theta_end: float
    radius: Hermite
    phi_theta: np.ndarray = field(repr=False)   # exact sample thetas of the candidate (sorted)
    phi_values: np.ndarray = field(repr=False)  # phi at those thetas

    def phi(self, theta):
        return np.interp(theta, self.phi_theta, self.phi_values)


@dataclass(frozen=True)
class Candidate:
    """A theta-monotone run of a branch: spline R(theta) on [theta_min, theta_max]."""

    source: str
    theta_min: float
    theta_max: float
    radius: Hermite
    theta: np.ndarray
    phi: np.ndarray
    u: np.ndarray = field(default=None, repr=False)   #: profile parameter at those thetas (NaN on a corner path)


def candidates_from_branch(branch: Branch) -> list[Candidate]:
    """Cut a branch into theta-monotone runs and spline each as R(theta)."""
    x, y = branch.point[:, 0], branch.point[:, 1]
    R = length(x, y)
    th = np.arctan2(x, y)
    tx, ty = branch.tangent[:, 0], branch.tangent[:, 1]
    dth = (y * tx - x * ty) / R**2            # dtheta/ds
    dR = (x * tx + y * ty) / R                # dR/ds
    out = []
    if len(th) < 2:
        return out
    step = np.diff(th)
    # Split where theta reverses (a fold of the branch in theta), comparing each step with the last
    # step that moved at all, so that a reversal across a vanishing step is not missed.
    n = len(th)
    moving = np.nonzero(np.abs(step) > 1e-13)[0]
    turns = moving[1:][np.sign(step[moving[1:]]) != np.sign(step[moving[:-1]])]
    bounds = [0, *turns.tolist(), n - 1]
    runs = [(a, b + 1) for a, b in zip(bounds[:-1], bounds[1:])]
    for a, b in runs:
        idx = np.arange(a, b)
        t = th[idx]
        order = np.argsort(t)
        idx = idx[order]
        t = th[idx]
        uniq = np.concatenate([[True], np.diff(t) > 1e-13])
        idx = idx[uniq]
        t = th[idx]
        if len(t) < 2:
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = dR[idx] / dth[idx]
        if not np.all(np.isfinite(slope)):
            # A radial tangent: fall back to chord slopes at those points.
            chord = np.gradient(R[idx], t)
            slope = np.where(np.isfinite(slope), slope, chord)
        out.append(Candidate(branch.source, float(t[0]), float(t[-1]),
                             Hermite(t, R[idx], slope), t, branch.phi[idx], branch.u[idx]))
    return out


@dataclass(frozen=True)
class CSWall:
    """The CS space's right wall R_wall(theta) on [0, theta_end], as pieces (see module doc)."""

    pieces: tuple
    tip_radius: float          #: r_aG (mm)
    overhang: bool             #: True if some stretch of the wall is not a graph over theta
    largest_jump: float        #: largest radial step (mm) where a winning candidate ends abruptly; of an
                               #: imported wall, how far its points leave it unresolved where two segments
                               #: meet (meshing.imported_cs)
    curve: Hermite = field(init=False, repr=False, compare=False)   #: the pieces as one piecewise cubic

    def __post_init__(self):
        object.__setattr__(self, "curve", Hermite.joined([(p.radius, p.theta_start, p.theta_end)
                                                          for p in self.pieces]))

    @property
    def theta_end(self) -> float:
        return self.pieces[-1].theta_end

    def piece_index(self, theta) -> np.ndarray:
        starts = np.array([p.theta_start for p in self.pieces])
        return np.clip(np.searchsorted(starts, theta, side="right") - 1, 0, len(self.pieces) - 1)

    def radius(self, theta, derivative: int = 0) -> np.ndarray:
        """R_wall(theta) (or its derivative) for theta in [0, theta_end] (mirrored for theta < 0)."""
        theta = np.asarray(theta, dtype=float)
        out = self.curve(np.abs(theta), derivative)
        if derivative % 2 == 1:
            out *= np.where(theta < 0, -1.0, 1.0)
        return out

    def source(self, theta) -> np.ndarray:
        idx = self.piece_index(np.abs(np.asarray(theta, dtype=float)))
        return np.array([self.pieces[k].source for k in np.atleast_1d(idx)])

    def phi(self, theta) -> np.ndarray:
        """Motion parameter phi (rad) at which the wall point at theta is formed."""
        th = np.abs(np.asarray(theta, dtype=float))
        idx = self.piece_index(th)
        out = np.empty(th.shape)
        for k in np.unique(idx):
            sel = idx == k
            out[sel] = self.pieces[k].phi(th[sel])
        return out

    def theta_at_radius(self, radius: float) -> float:
        """Largest theta at which the wall is at ``radius`` (the wall falls with theta)."""
        for p in reversed(self.pieces):
            r0, r1 = float(p.radius(p.theta_start)), float(p.radius(p.theta_end))
            if min(r0, r1) <= radius <= max(r0, r1):
                return brent_root(lambda t: float(p.radius(t)) - radius, p.theta_start, p.theta_end,
                                  xtol=1e-15, rtol=1e-15)
        raise ValueError(f"the wall never reaches R = {radius}")

    def points(self, theta) -> tuple[np.ndarray, np.ndarray]:
        """(points, outward normals into the CS material) at thetas, both (n, 2), frame g."""
        theta = np.asarray(theta, dtype=float)
        R = self.radius(theta)
        dR = self.radius(theta, 1)
        s, c = np.sin(theta), np.cos(theta)
        pts = np.stack([R * s, R * c], axis=-1)
        # Tangent d/dtheta: dR e_r + R e_theta, e_r = (s, c), e_theta = (c, -s).
        tan = np.stack([dR * s + R * c, dR * c - R * s], axis=-1)
        tan /= np.linalg.norm(tan, axis=-1, keepdims=True)
        # Normal into the CS material (away from the swept region): the tangent turned towards +R.
        nrm = np.stack([tan[:, 1], -tan[:, 0]], axis=-1)
        flip = np.einsum("ij,ij->i", nrm, np.stack([s, c], axis=-1)) < 0
        nrm[flip] *= -1
        return pts, nrm


def reach(cands: list[Candidate], theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Largest R among ``cands`` at each theta, and the index of the candidate giving it.

    Where no candidate is defined the reach is -inf.
    """
    table = np.full((len(cands), theta.size), -np.inf)
    for k, c in enumerate(cands):
        sel = (theta >= c.theta_min) & (theta <= c.theta_max)
        if np.any(sel):
            table[k, sel] = c.radius(theta[sel])
    winner = np.argmax(table, axis=0)
    return table[winner, np.arange(theta.size)], winner


def candidates(branches: list[Branch]) -> list[Candidate]:
    """Every theta-monotone run of every branch, splined (see :func:`candidates_from_branch`)."""
    return [c for b in branches for c in candidates_from_branch(b)]


def assemble_wall(cands: list[Candidate], tip_radius: float, theta_limit: float | None = None,
                  theta_count: int = 2048) -> CSWall:
    """Outer boundary R_wall(theta) of all ``cands`` (from :func:`candidates`) for theta in [0, theta_limit].

    ``theta_limit`` is the CS tooth's axis, pi / Z_G: beyond it lies the next space's mirror image.
    """
    cands = [c for c in cands if c.theta_max > 0]
    if not cands:
        raise GeometryError("no envelope of the FS tooth reaches the CS space")
    # The wall is needed from the space axis to beyond the CS tip circle.
    theta_hi = max(c.theta_max for c in cands)
    if theta_limit is not None:
        theta_hi = min(theta_hi, theta_limit)
    grid = np.linspace(0.0, theta_hi, theta_count)
    best, winner = reach(cands, grid)
    valid = np.isfinite(best)
    if not valid[0]:
        raise GeometryError("the envelopes of the FS tooth do not reach the CS space axis")
    last = np.nonzero(valid)[0].max()
    grid, winner = grid[: last + 1], winner[: last + 1]
    pieces = []
    jump = 0.0
    start = 0.0
    # Only the grid steps where the winner changes (a handful of the thousand) need a look.
    for j in np.flatnonzero(winner[1:] != winner[:-1]).tolist():
        ca, cb = cands[winner[j]], cands[winner[j + 1]]
        lo, hi = grid[j], grid[j + 1]
        lo2, hi2 = max(lo, ca.theta_min, cb.theta_min), min(hi, ca.theta_max, cb.theta_max)
        cross = None
        if lo2 < hi2:
            g_lo = float(ca.radius(lo2) - cb.radius(lo2))
            g_hi = float(ca.radius(hi2) - cb.radius(hi2))
            if g_lo >= 0 >= g_hi:
                cross = brent_root(lambda t: float(ca.radius(t) - cb.radius(t)), lo2, hi2, xtol=1e-16, rtol=1e-15)
        if cross is None:
            # The winner ends (or starts) inside the step: switch where it stops being defined.
            cross = min(ca.theta_max, hi) if ca.theta_max < hi else max(cb.theta_min, lo)
            r_a = float(ca.radius(np.clip(cross, ca.theta_min, ca.theta_max)))
            r_b = float(cb.radius(np.clip(cross, cb.theta_min, cb.theta_max)))
            if max(r_a, r_b) >= tip_radius:
                jump = max(jump, abs(r_a - r_b))
        pieces.append(WallPiece(ca.source, start, cross, ca.radius, ca.theta, ca.phi))
        start = cross
    cl = cands[winner[-1]]
    pieces.append(WallPiece(cl.source, start, float(grid[-1]), cl.radius, cl.theta, cl.phi))
    # Merge consecutive pieces from the same candidate spline.
    merged = [pieces[0]]
    for p in pieces[1:]:
        q = merged[-1]
        if p.radius is q.radius:
            merged[-1] = WallPiece(q.source, q.theta_start, p.theta_end, q.radius, q.phi_theta, q.phi_values)
        else:
            merged.append(p)
    merged = [p for p in merged if p.theta_end - p.theta_start > 0] or merged[:1]
    # Overhang: the polar description fails if some candidate spline has a near-radial tangent on the wall.
    overhang = any(np.any(np.abs(p.radius(np.linspace(p.theta_start, p.theta_end, 9), 1))
                          > 1e4 * tip_radius) for p in merged)
    return CSWall(tuple(merged), tip_radius, bool(overhang), jump)


#: An angle of the composition (deg) closer to zero than this is zero: the tip land formed at the major
#: axis comes out of the solve at phi = +-1e-14 deg (3e-16 rad of rounding), which the JSON would write as
#: "-9.1e-15"; the figures are accurate to 1e-4 deg, so nothing real is lost.
COMPOSITION_ZERO_DEG = 1e-12


def wall_composition(wall: CSWall, tip_theta: float) -> list[dict]:
    """Which FS part forms which stretch of the CS tooth (theta from 0 to the CS tip corner ``tip_theta``).

    One row per wall piece, with its R range (mm, exact at the ends), polar-angle range and the range of
    the wave-generator angle phi (deg) at which that stretch is formed; angles within
    :data:`COMPOSITION_ZERO_DEG` of zero are written as 0.0.
    """
    def degrees(angle: float) -> float:
        deg = math.degrees(angle)
        return 0.0 if abs(deg) < COMPOSITION_ZERO_DEG else deg

    rows = []
    for p in wall.pieces:
        a, b = p.theta_start, min(p.theta_end, tip_theta)
        if b <= a:
            continue
        t = np.linspace(a, b, 33)
        R = p.radius(t)
        ph = p.phi(t)
        rows.append({
            "source": p.source,
            "r_min_mm": float(R.min()),
            "r_max_mm": float(R.max()),
            "theta_min_deg": degrees(a),
            "theta_max_deg": degrees(b),
            "phi_min_deg": degrees(float(ph.min())),
            "phi_max_deg": degrees(float(ph.max())),
        })
    return rows
