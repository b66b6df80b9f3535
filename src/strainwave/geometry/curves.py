"""Exact planar curve segments: the pieces profiles are composed of.

Each segment is a small frozen dataclass over a parameter ``u`` in ``[u_start, u_end]``; all methods
take NumPy arrays of ``u`` and return arrays with a trailing axis of length 2 (x, y) in mm.

Attributes shared by every segment:

``name``
    What the segment is, in the vocabulary of the paper (``"convex arc"``, ``"tip round"`` ...).
``u_start``, ``u_end``
    Parameter range. For :class:`Line` the parameter is the arc length from ``start``; for
    :class:`Arc` it is the polar angle (rad, measured from the +x axis towards +y) about ``center``.
``normal(u)``
    Unit normal pointing *out of the material* the profile bounds (out of the rack tooth, out of
    the FS tooth). The sense is fixed by ``material_side`` when the segment is made.

``tangent(u)`` is the unit tangent in the sense of increasing ``u``; ``point_normal(u)`` gives point and
normal in one call (generated segments compute both at once).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

Array = np.ndarray


def _stack(x: Array, y: Array) -> Array:
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    out = np.empty(np.broadcast_shapes(x.shape, y.shape) + (2,))
    out[..., 0] = x
    out[..., 1] = y
    return out


def length(x: Array, y: Array) -> Array:
    """|(x, y)| = sqrt(x^2 + y^2), elementwise: the distances of the clearance loops.

    np.hypot guards against overflow and underflow that no length in mm meets here, at about 8 times
    the cost; this agrees with it to an ulp or two (a test holds it to 4e-16 relative).
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    return np.sqrt(x * x + y * y)


def rotate(points: Array, angle: Array | float) -> Array:
    """Rotate vectors by ``angle`` (rad) *from the y axis towards the x axis* (clockwise).

    This is the sense of the paper's Eq. 1 and Eq. 5: (x, y) -> (x cos a + y sin a, -x sin a + y cos a).
    """
    c, s = np.cos(angle), np.sin(angle)
    x, y = points[..., 0], points[..., 1]
    return _stack(x * c + y * s, -x * s + y * c)


@dataclass(frozen=True)
class Line:
    """Straight segment from ``start`` along the unit vector ``direction`` for ``length`` mm.

    ``normal_sign`` +1 puts the outward normal at the direction turned +90 deg (counter-clockwise),
    -1 at -90 deg.
    """

    name: str
    start: tuple[float, float]
    direction: tuple[float, float]
    length: float
    normal_sign: float

    @property
    def u_start(self) -> float:
        return 0.0

    @property
    def u_end(self) -> float:
        return self.length

    def point(self, u: Array) -> Array:
        u = np.asarray(u, dtype=float)
        return _stack(self.start[0] + u * self.direction[0], self.start[1] + u * self.direction[1])

    def tangent(self, u: Array) -> Array:
        u = np.asarray(u, dtype=float)
        return _stack(np.full_like(u, self.direction[0]), np.full_like(u, self.direction[1]))

    def normal(self, u: Array) -> Array:
        t = self.tangent(u)
        return self.normal_sign * _stack(-t[..., 1], t[..., 0])

    def curvature(self, u: Array) -> Array:
        """Signed curvature (1/mm), positive when the curve bends away from its normal (convex)."""
        return np.zeros_like(np.asarray(u, dtype=float))

    def point_normal(self, u: Array) -> tuple[Array, Array]:
        return self.point(u), self.normal(u)

    def components(self, u: Array):
        """(x, y, n_x, n_y) of :meth:`point_normal` as separate arrays (the normal's as floats: it is
        constant), the same values without the (..., 2) arrays."""
        u = np.asarray(u, dtype=float)
        dx, dy = self.direction
        return self.start[0] + u * dx, self.start[1] + u * dy, self.normal_sign * -dy, self.normal_sign * dx


@dataclass(frozen=True)
class Arc:
    """Circular arc about ``center`` of ``radius``; ``u`` is the polar angle (rad, from +x to +y).

    ``convex`` True: the material is inside the circle, the outward normal points away from the
    centre; False: the material is outside (a concave flank), the normal points to the centre.
    """

    name: str
    center: tuple[float, float]
    radius: float
    u_start: float
    u_end: float
    convex: bool

    def point(self, u: Array) -> Array:
        u = np.asarray(u, dtype=float)
        return _stack(self.center[0] + self.radius * np.cos(u), self.center[1] + self.radius * np.sin(u))

    def tangent(self, u: Array) -> Array:
        u = np.asarray(u, dtype=float)
        sense = 1.0 if self.u_end >= self.u_start else -1.0
        return sense * _stack(-np.sin(u), np.cos(u))

    def normal(self, u: Array) -> Array:
        u = np.asarray(u, dtype=float)
        radial = _stack(np.cos(u), np.sin(u))
        return radial if self.convex else -radial

    def curvature(self, u: Array) -> Array:
        u = np.asarray(u, dtype=float)
        return np.full_like(u, (1.0 if self.convex else -1.0) / self.radius)

    def point_normal(self, u: Array) -> tuple[Array, Array]:
        x, y, nx, ny = self.components(u)
        return _stack(x, y), _stack(nx, ny)

    def components(self, u: Array):
        """(x, y, n_x, n_y) of :meth:`point_normal` as separate arrays (one cosine and one sine of u)."""
        u = np.asarray(u, dtype=float)
        c, s = np.cos(u), np.sin(u)
        x, y = self.center[0] + self.radius * c, self.center[1] + self.radius * s
        return (x, y, c, s) if self.convex else (x, y, -c, -s)


def sample(segment, count: int) -> Array:
    """``count`` parameter values evenly spread over the segment, ends included."""
    return np.linspace(segment.u_start, segment.u_end, count)


def sample_count(segment, spacing: float, minimum: int = 3) -> int:
    """Points (ends included) that place samples at most about ``spacing`` mm apart along ``segment``."""
    return max(minimum, int(math.ceil(segment_length(segment, 64) / spacing)) + 1)


def even_parameters(u: Array, points: Array, spacing: float, minimum: int = 3) -> Array:
    """Parameters at equal arc length along a curve probed at ``u`` (increasing) with ``points``
    (shape (len(u), 2)), as many as keep each step at most ``spacing`` mm on the probe's polyline: the
    arc length is inverted by linear interpolation between probes, so a curve whose speed varies
    along u (a generated root fillet) is not sampled coarsely where it runs fast."""
    arc = np.concatenate([[0.0], np.cumsum(np.sqrt(np.sum(np.diff(points, axis=0) ** 2, axis=1)))])
    n = max(minimum, int(math.ceil(arc[-1] / spacing)) + 1)
    return np.interp(np.linspace(0.0, arc[-1], n), arc, u)


#: Probe points per curve from which even arc-length samples are taken (:func:`even_samples`).
EVEN_PROBES = 513


def even_samples(segment, spacing: float, minimum: int = 3, probes: int = EVEN_PROBES) -> Array:
    """Parameters of ``segment`` about ``spacing`` mm apart in arc length (:func:`even_parameters` on
    ``probes`` points), ends included."""
    u = sample(segment, probes)
    return even_parameters(u, segment.point(u), spacing, minimum)


def segment_length(segment, count: int = 2001) -> float:
    """Arc length (mm) of any segment, by the trapezoidal rule on its points (exact for lines)."""
    p = segment.point(sample(segment, count))
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
