"""The deformed neutral curve as an exact closed curve, its arc length and the exact pose on it.

A neutral curve is a complex function z(t) = y + i x of a parameter t in the wave-generator frame:
y along the major axis, t = 0 at the major-axis vertex, t increasing from y towards x (the sense of
Eq. 5), 2 pi periodic, with dz/dt and d2z/dt2 analytic (:class:`CurvePoints`).

The exact kinematic reading (issue 9; the arc-length form of Yao 2025 / the twin's
``flex_common/ellipse.py`` as quoted in docs/readings.md): the FS point whose undeformed polar angle
is phi lies on the deformed curve at arc length s = r phi from the vertex; the FS tooth axis lies along
the curve's outward normal there. With sigma = |dz/dt| and t(s) the inverse of s(t):

    rho = |z|,        psi = arg z                     (polar radius and angle of the point)
    mu = arg(n / z),  n = -i (dz/dt) / sigma          (tilt of the outward normal from the radius)
    d/dphi = (r / sigma) d/dt
    kappa = Im(conj(dz/dt) d2z/dt2) / sigma^3,        d(psi + mu)/dphi = r kappa

s(t) is integrated by 8-point Gauss-Legendre on panels whose edges include the curve's break points
(where a derivative jumps), so it is exact to rounding; t(s) is the quintic Hermite interpolant on the
panels (t, dt/ds = 1/sigma, d2t/ds2 = -sigma'/sigma^3 at their ends), checked on tabulation against
Newton's method on s(t) (which converges to rounding or raises) within PARAMETER_TOLERANCE.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from strainwave.geometry.brent import brent_root
from strainwave.errors import GeometryError

TWO_PI = 2.0 * math.pi
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(8)


@dataclass(frozen=True)
class CurvePoints:
    """z, dz/dt, d2z/dt2 (complex, mm per rad^k) at an array of t."""

    z: np.ndarray
    dz: np.ndarray
    d2z: np.ndarray


def _speed(curve: Callable, t) -> np.ndarray:
    return np.abs(curve(t).dz)


@dataclass(frozen=True)
class ArcLength:
    """s(t) of a closed curve, tabulated on panels, and its inverse t(s)."""

    curve: Callable                 #: t -> CurvePoints
    edges: np.ndarray               #: panel edges on [0, 2 pi]
    cumulative: np.ndarray          #: s at the edges
    edge_rates: np.ndarray          #: dt/ds and d2t/ds2 at the edges, shape (2, n)

    @property
    def perimeter(self) -> float:
        return float(self.cumulative[-1])

    def _partial(self, t: np.ndarray) -> np.ndarray:
        """s(t) for t in [0, 2 pi]."""
        j = np.clip(np.searchsorted(self.edges, t, side="right") - 1, 0, self.edges.size - 2)
        a = self.edges[j]
        half = 0.5 * (t - a)
        nodes = a[..., None] + half[..., None] * (_NODES + 1.0)
        return self.cumulative[j] + half * (_speed(self.curve, nodes) @ _WEIGHTS)

    def length(self, t) -> np.ndarray:
        """Arc length from the vertex to parameter t (any real t)."""
        t = np.asarray(t, dtype=float)
        turns = np.floor(t / TWO_PI)
        return turns * self.perimeter + self._partial(t - turns * TWO_PI)

    def _reduce(self, s):
        s = np.asarray(s, dtype=float)
        turns = np.floor(s / self.perimeter)
        return s - turns * self.perimeter, turns * TWO_PI

    def parameter(self, s) -> np.ndarray:
        """The t at arc length s from the vertex (any real s): the quintic Hermite interpolant of t(s)
        on the panels (t, dt/ds, d2t/ds2 at both ends), checked against :meth:`solve` when tabulated."""
        s0, shift = self._reduce(s)
        j = np.clip(np.searchsorted(self.cumulative, s0, side="right") - 1, 0, self.edges.size - 2)
        ds = self.cumulative[j + 1] - self.cumulative[j]
        x = (s0 - self.cumulative[j]) / ds
        x2, x3 = x * x, x * x * x
        x4, x5 = x3 * x, x3 * x2
        d1, d2 = self.edge_rates
        t = ((1 - 10 * x3 + 15 * x4 - 6 * x5) * self.edges[j] + (10 * x3 - 15 * x4 + 6 * x5) * self.edges[j + 1]
             + ds * ((x - 6 * x3 + 8 * x4 - 3 * x5) * d1[j] + (-4 * x3 + 7 * x4 - 3 * x5) * d1[j + 1])
             + ds * ds * (0.5 * (x2 - 3 * x3 + 3 * x4 - x5) * d2[j] + 0.5 * (x3 - 2 * x4 + x5) * d2[j + 1]))
        return t + shift

    def solve(self, s) -> np.ndarray:
        """The t at arc length s by Newton's method on s(t), to rounding, or GeometryError."""
        s0, shift = self._reduce(s)
        t = np.interp(s0, self.cumulative, self.edges)
        for _ in range(30):
            step = (self._partial(t) - s0) / _speed(self.curve, t)
            t = np.clip(t - step, 0.0, TWO_PI)
            if np.all(np.abs(step) <= 1e-14):
                return t + shift
        raise GeometryError(f"the arc length of the neutral curve cannot be inverted (Newton step "
                            f"{np.max(np.abs(step)):.3g} rad after 30 iterations)")


#: Largest error (rad) of the interpolant of t(s) against Newton's solution, checked when tabulated.
PARAMETER_TOLERANCE = 1e-13


def _edges(breaks, panels: int) -> np.ndarray:
    edges = np.union1d(np.linspace(0.0, TWO_PI, panels + 1), np.mod(np.asarray(breaks, dtype=float), TWO_PI))
    edges = edges[np.concatenate([[True], np.diff(edges) > 1e-12])]
    edges[-1] = TWO_PI
    return edges


def _panel_lengths(curve: Callable, edges: np.ndarray) -> np.ndarray:
    half = 0.5 * np.diff(edges)
    nodes = edges[:-1, None] + half[:, None] * (_NODES + 1.0)
    return half * (_speed(curve, nodes) @ _WEIGHTS)


def perimeter(curve: Callable, breaks=(), panels: int = 256) -> float:
    """Perimeter of ``curve`` (mm), Gauss-Legendre on panels as :func:`arc_length` tabulates them."""
    return float(np.sum(_panel_lengths(curve, _edges(breaks, panels))))


def _table(curve: Callable, edges: np.ndarray) -> ArcLength:
    pieces = _panel_lengths(curve, edges)
    p = curve(edges)
    sigma = np.abs(p.dz)
    dsigma = np.real(np.conj(p.dz) * p.d2z) / sigma             # d sigma / dt
    rates = np.stack([1.0 / sigma, -dsigma / sigma**3])          # dt/ds, d2t/ds2
    return ArcLength(curve, edges, np.concatenate([[0.0], np.cumsum(pieces)]), rates)


def arc_length(curve: Callable, breaks=(), panels: int = 256) -> ArcLength:
    """Tabulate s(t) of ``curve`` over one turn; ``breaks`` (rad) are where its derivatives may jump.

    The panels are halved until the interpolant of t(s) agrees with Newton's solution within
    PARAMETER_TOLERANCE at three points inside every panel.
    """
    for _ in range(4):
        table = _table(curve, _edges(breaks, panels))
        probe = (table.cumulative[:-1, None] + np.diff(table.cumulative)[:, None] * np.array([0.25, 0.5, 0.75])).ravel()
        error = float(np.max(np.abs(table.parameter(probe) - table.solve(probe))))
        if error <= PARAMETER_TOLERANCE:
            return table
        panels *= 2
    raise GeometryError(f"the neutral curve's arc length cannot be tabulated: the interpolant of t(s) is off by "
                        f"{error:.3g} rad with {panels // 2} panels")


@dataclass(frozen=True)
class ExactPose:
    """The FS point at material angle phi on the exact curve (WG frame) and its phi-derivatives."""

    radius: np.ndarray          #: rho (mm)
    radius_rate: np.ndarray     #: drho/dphi (mm/rad)
    angle: np.ndarray           #: psi, polar angle from the major axis (rad)
    angle_rate: np.ndarray      #: dpsi/dphi
    tilt: np.ndarray            #: mu, outward normal from the radius vector (rad)
    tilt_rate: np.ndarray       #: dmu/dphi
    curvature: np.ndarray       #: kappa (1/mm)


def exact_pose(arc: ArcLength, neutral_radius: float, phi) -> ExactPose:
    """Pose of the FS point at material angle phi: arc length r phi from the vertex (module doc)."""
    r = neutral_radius
    t = arc.parameter(r * np.asarray(phi, dtype=float))
    p = arc.curve(t)
    sigma = np.abs(p.dz)
    rate = r / sigma
    rho = np.abs(p.z)
    # arg z continued from t: the curve winds once, near a circle, so arg(z e^{-it}) stays near 0.
    psi = t + np.angle(p.z * np.exp(-1j * t))
    mu = np.angle(-1j * p.dz * np.conj(p.z))
    kappa = np.imag(np.conj(p.dz) * p.d2z) / sigma**3
    dpsi = np.imag(p.dz / p.z) * rate
    return ExactPose(rho, np.real(p.dz * np.conj(p.z)) / rho * rate, psi, dpsi, mu, r * kappa - dpsi, kappa)


def polar_curve(radius: Callable) -> Callable:
    """The curve z = rho(psi) e^{i psi} (t = psi) of ``radius``: psi -> (rho, drho, d2rho)."""
    def curve(t):
        rho, d1, d2 = radius(t)
        e = np.exp(1j * np.asarray(t, dtype=float))
        return CurvePoints(rho * e, (d1 + 1j * rho) * e, (d2 + 2j * d1 - rho) * e)
    return curve


def _inextensible(scaled, neutral_radius: float, w0: float, breaks):
    """scaled(lam) and the lam in [0.5, 2] that makes its perimeter 2 pi r (Brent's method)."""
    r = neutral_radius

    def excess(lam):
        return perimeter(scaled(lam), breaks) - TWO_PI * r

    try:
        lam = brent_root(excess, 0.5, 2.0, xtol=1e-15, rtol=4 * np.finfo(float).eps)
    except ValueError:
        # Reached only with w_0 a large part of r (above r/3 for the cosine cam), far outside a
        # thin ring's deformation; the measured curve's perimeter is bounded before (measured.py).
        raise GeometryError(f"w_0 = {w0:.6g} mm is too large for r = {r:g} mm: no shape scale lam in [0.5, 2] "
                            f"makes the exact neutral curve's perimeter 2 pi r = {TWO_PI * r:.6f} mm") from None
    return scaled(lam), lam


def inextensible_polar_curve(shape: Callable, neutral_radius: float, w0: float, breaks=()):
    """The curve rho(psi) = r + w0 + lam (w(psi) - w0) whose perimeter is 2 pi r, and lam.

    ``shape`` gives (w, dw, d2w) with w(0) = w0 as functions of the polar angle psi (a measured
    curve). The major-axis vertex stays at r + w0; the shape is deepened by lam until the curve is
    inextensible, as the equal-perimeter ellipse keeps its major axis and solves its minor one.
    """
    r = neutral_radius

    def scaled(lam):
        def radius(psi):
            w, dw, d2w = shape(psi)
            return r + w0 + lam * (w - w0), lam * dw, lam * d2w
        return polar_curve(radius)

    return _inextensible(scaled, r, w0, breaks)


def inextensible_material_curve(deformation: Callable, neutral_radius: float, w0: float, breaks=()):
    """The exact curve of a small-displacement deformation, and its lam: the paper's deformed curve
    z(phi) = (r + w0 + lam (w - w0)) exp(i (phi + lam v / r)), t = phi the material angle, with lam
    (1 + O(w0/r)) making its perimeter 2 pi r; the vertex stays at r + w0.

    The paper's curve (lam = 1) is long by about pi w0^2 / r (its pose is inextensible to first order
    only); ``deformation`` gives w, v, dw, d2w with dv/dphi = -w.
    """
    r = neutral_radius

    def scaled(lam):
        def curve(t):
            d = deformation(t)
            rho, d1, d2 = r + w0 + lam * (d.w - w0), lam * d.dw, lam * d.d2w
            e = np.exp(1j * (np.asarray(t, dtype=float) + lam * d.v / r))
            a1 = 1.0 - lam * d.w / r                 # d(phi + lam v/r)/dphi, dv/dphi = -w
            a2 = -lam * d.dw / r
            return CurvePoints(rho * e, (d1 + 1j * rho * a1) * e,
                               (d2 + 2j * d1 * a1 + 1j * rho * a2 - rho * a1 * a1) * e)
        return curve

    return _inextensible(scaled, r, w0, breaks)
