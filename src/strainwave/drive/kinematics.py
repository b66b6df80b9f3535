"""Planar motions of the FS tooth frame in the CS frame (paper, Eq. 4, its exact reading, a gear pair).

A motion maps the FS tooth frame r onto the CS frame g at a motion parameter phi (rad):

    P_g = Rot(Phi(phi)) p_r + o(phi)

with ``Rot`` the rotation from the y axis towards the x axis (:func:`strainwave.geometry.curves.rotate`, the
sense of Eq. 5) and o the position of the tooth frame's origin in the CS frame. The envelope solver
(:mod:`strainwave.meshing.envelope`) only needs Phi, dPhi/dphi, o and do/dphi, so it is generic over
motions: :class:`HarmonicMotion` is the strain wave gear's, :class:`GearPairMotion` the ordinary
internal gear pair's that gives the closed-form involute check and drives the shaper cutter.

Harmonic motion (Eq. 4, as corrected in docs/readings.md, misprint 4), the wave generator held fixed:

    rho = r + w                     polar radius of the tooth frame's origin (deformed neutral curve)
    beta_1 = phi + v / r            its polar angle in the wave-generator frame ("v/R" reads v/r)
    beta_2 = (Z_R / Z_G) phi        the CS's turn in the wave-generator frame
    gamma = beta_1 - beta_2         polar angle of the tooth origin in the CS frame
    mu = -(dw/dphi) / r             tilt of the tooth axis from the radius (see wave_generator)
    Phi = gamma + mu                turn of the tooth frame in the CS frame
    o = rho (sin gamma, cos gamma)

Exact reading (``kinematics = "exact"``, :mod:`strainwave.drive.neutral_curve`): the FS point at
material angle phi lies on the exact deformed curve at arc length r phi from the major-axis vertex, at
polar radius rho and polar angle psi in the wave-generator frame, the tooth axis along the curve's
outward normal, tilted by mu from the radius; then gamma = psi - (Z_R / Z_G) phi, Phi = gamma + mu,
dPhi/dphi = r kappa - Z_R / Z_G. The two readings differ by O(w_0^2 / r) (the tests check the order).

At phi = 0 the FS tooth axis is the axis of a CS tooth space (y_g).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from strainwave.drive.generators.base import Deformation

#: The two readings of the deformed FS (``[analysis] kinematics``).
READINGS = ("paper", "exact")


def normal_rotation(deformation: Deformation, neutral_radius: float, exact: bool = False):
    """mu(phi) and dmu/dphi (rad, rad/rad) of the paper's reading: the tooth axis's tilt from the radius.

    ``exact=False`` is the paper's small-deformation reading mu = -(dw/dphi)/r (misprint 4 corrected);
    it needs d2w for the derivative. ``exact=True`` uses the true normal of the curve (r + w, phi + v/r)
    mu = atan(-w' / D) with D = (r + w)(1 + v'/r) = r - w^2/r.
    """
    r = neutral_radius
    d = deformation
    if not exact:
        return d.dw / -r, d.d2w / -r            # = -w'/r, -w''/r (the same floats, one operation each)
    D = r - d.w**2 / r
    dD = -2.0 * d.w * d.dw / r
    mu = np.arctan2(-d.dw, D)
    dmu = (-d.d2w * D + d.dw * dD) / (D**2 + d.dw**2)
    return mu, dmu


def theta(deformation: Deformation, neutral_radius: float):
    """The paper's theta = (v - dw/dphi)/r (rad): rotation of the deformed curve's normal (Eq. 2-3)."""
    return (deformation.v - deformation.dw) / neutral_radius


@dataclass(frozen=True)
class WaveShape:
    """The deformed neutral curve at material angles phi in one reading (mm, rad, 1/mm)."""

    w: np.ndarray                   #: radial displacement rho - r
    v: np.ndarray                   #: tangential displacement r (psi - phi)
    mu: np.ndarray                  #: tilt of the tooth axis from the radius
    curvature_change: np.ndarray    #: Delta kappa = kappa - 1/r


@dataclass(frozen=True)
class MotionState:
    """Phi, dPhi/dphi (rad, rad/rad), o and do/dphi ((..., 2) mm, mm/rad) at an array of phi."""

    turn: np.ndarray
    turn_rate: np.ndarray
    origin: np.ndarray
    origin_rate: np.ndarray

    @cached_property
    def rotation(self) -> tuple[np.ndarray, np.ndarray]:
        """(cos Phi, sin Phi), computed once for every frame change made with this state."""
        return np.cos(self.turn), np.sin(self.turn)

    def part(self, index) -> "MotionState":
        """The states at ``index`` (a basic index, e.g. a slice: views) of a 1-D phi array, the rotation
        too where computed."""
        out = MotionState(self.turn[index], self.turn_rate[index], self.origin[index], self.origin_rate[index])
        if "rotation" in self.__dict__:
            c, s = self.rotation
            out.__dict__["rotation"] = (c[index], s[index])
        return out

    def per_point(self) -> "MotionState":
        """The states of a 1-D phi array with an axis added, to map (phi, point) grids at once."""
        return self.part(np.s_[:, None])


def _polar_state(rho, drho, gamma, dgamma, mu, dmu) -> MotionState:
    """The state of a tooth frame at polar (rho, gamma) in the CS frame, its axis tilted by mu."""
    sg, cg = np.sin(gamma), np.cos(gamma)
    # Filled in place rather than stacked: the solvers call this with small arrays many times.
    origin = np.empty(sg.shape + (2,))
    origin_rate = np.empty(sg.shape + (2,))
    np.multiply(rho, sg, out=origin[..., 0])
    np.multiply(rho, cg, out=origin[..., 1])
    turn_speed = rho * dgamma
    origin_rate[..., 0] = drho * sg + turn_speed * cg
    origin_rate[..., 1] = drho * cg - turn_speed * sg
    return MotionState(gamma + mu, dgamma + dmu, origin, origin_rate)


@dataclass(frozen=True)
class HarmonicMotion:
    """FS tooth moving in the CS frame of a strain wave gear (Eq. 4-5)."""

    wave_generator: object      #: a strainwave.drive.generators WaveGenerator
    neutral_radius: float       #: r (mm)
    flexspline_teeth: int       #: Z_R
    circular_spline_teeth: int  #: Z_G
    exact_normal: bool = False  #: paper's reading: exact deformed normal instead of mu = -w'/r
    kinematics: str = "paper"   #: "paper" (small displacement, Eq. 4) or "exact" (arc length)

    def state(self, phi) -> MotionState:
        phi = np.asarray(phi, dtype=float)
        if self.kinematics == "exact":
            return self._exact_state(phi)
        return self._paper_state(phi, self.wave_generator.deformation(phi), self.neutral_radius)

    def _paper_state(self, phi, d: Deformation, r) -> MotionState:
        """Eq. 4 at phi from the deformation there, r the neutral radius (a float, or one for each phi)."""
        ratio = self.flexspline_teeth / self.circular_spline_teeth
        gamma = phi * (1.0 - ratio) + d.v / r
        dgamma = (1.0 - ratio) - d.w / r          # dv/dphi = -w (inextensible)
        mu, dmu = normal_rotation(d, r, self.exact_normal)
        return _polar_state(r + d.w, d.dw, gamma, dgamma, mu, dmu)

    def _exact_state(self, phi) -> MotionState:
        ratio = self.flexspline_teeth / self.circular_spline_teeth
        p = self.wave_generator.exact_pose(phi)
        return _polar_state(p.radius, p.radius_rate, p.angle - ratio * phi, p.angle_rate - ratio, p.tilt,
                            p.tilt_rate)

    def wave(self, phi) -> WaveShape:
        """w, v, mu and the curvature change of the neutral curve at material angles phi, this reading."""
        phi = np.asarray(phi, dtype=float)
        r = self.neutral_radius
        if self.kinematics == "exact":
            p = self.wave_generator.exact_pose(phi)
            return WaveShape(p.radius - r, r * (p.angle - phi), p.tilt, p.curvature - 1.0 / r)
        d = self.wave_generator.deformation(phi)
        mu, _dmu = normal_rotation(d, r, self.exact_normal)
        return WaveShape(d.w, d.v, mu, -(d.w + d.d2w) / r**2)

    def polar(self, phi):
        """(rho, gamma) of the tooth frame's origin: its distance from the centre and polar angle."""
        state = self.state(np.asarray(phi, dtype=float))
        o = state.origin
        return np.hypot(o[..., 0], o[..., 1]), np.arctan2(o[..., 0], o[..., 1])


def joint_state(motions, phi, member) -> MotionState | None:
    """The state of ``motions[member[i]]`` at each ``phi[i]`` (1-D arrays) in one evaluation, the values
    each motion's own :meth:`~HarmonicMotion.state` gives; None where the motions cannot share one.

    They can when they are harmonic motions in the paper's reading that differ only in r and in their
    wave generators' parameters, and the generators evaluate jointly
    (:meth:`~strainwave.drive.generators.base.WaveGenerator.joint_deformation`): the sensitivity runs'
    motions, whose envelopes are solved together, then cost one evaluation per solver step, not four.
    """
    first = motions[0]
    if not all(type(m) is HarmonicMotion for m in motions):
        return None
    kind = (first.flexspline_teeth, first.circular_spline_teeth, first.exact_normal, "paper")
    if not all((m.flexspline_teeth, m.circular_spline_teeth, m.exact_normal, m.kinematics) == kind for m in motions):
        return None
    d = type(first.wave_generator).joint_deformation([m.wave_generator for m in motions], phi, member)
    if d is None:
        return None
    return first._paper_state(phi, d, np.array([m.neutral_radius for m in motions]).take(member))


@dataclass(frozen=True)
class GearPairMotion:
    """Pinion tooth frame moving in the frame of an internal (or external) gear, constant ratio.

    The pinion's centre is at distance ``center_distance`` from the gear's centre, on the gear's +y
    axis at phi = 0; the tooth frame's origin is the pinion centre and its y axis the pinion tooth's
    axis. The pinion turns by phi, the gear by ``ratio * phi`` (``ratio = Z_pinion / Z_gear``), both in
    the same sense for an internal pair. ``external=True`` makes the gear turn the other way.

    A negative ``center_distance`` puts the pinion's centre on the gear's -y axis. That is the inverse
    view of an internal pair: the gear's frame moving in the pinion's, centre distance -a and ratio
    Z_gear / Z_pinion (the shaper cutter's computation uses it, see :mod:`strainwave.outputs.exports`).
    """

    center_distance: float
    ratio: float
    external: bool = False

    def state(self, phi) -> MotionState:
        phi = np.asarray(phi, dtype=float)
        k = -self.ratio if self.external else self.ratio
        g = k * phi                       # gear's turn
        a = self.center_distance
        sign = -1.0 if self.external else 1.0
        origin = sign * a * np.stack([-np.sin(g), np.cos(g)], axis=-1)
        origin_rate = sign * a * k * np.stack([-np.cos(g), -np.sin(g)], axis=-1)
        return MotionState(phi - g, np.full_like(phi, 1.0 - k), origin, origin_rate)


def vectors_to_cs(vectors, state: MotionState, planar: bool = False):
    """Turn tooth-frame vectors (normals, tangents) into the CS frame by Phi.

    ``planar``: the result's x and y each one contiguous array (its last axis outermost in memory),
    for callers that work on the two coordinates apart; the same values.
    """
    c, s = state.rotation
    x, y = vectors[..., 0], vectors[..., 1]
    shape = np.broadcast_shapes(x.shape, c.shape)
    out = np.moveaxis(np.empty((2,) + shape), 0, -1) if planar else np.empty(shape + (2,))
    # Each coordinate in place, x c + y s and -x s + y c rounded in that order: an expression's
    # temporaries copied into a strided coordinate, or one sum over the whole (..., 2) array, cost
    # NumPy's buffered iteration several times over.
    X, Y = out[..., 0], out[..., 1]
    if x.size < X.size:
        # Vectors broadcast over the states (one set at every phi): contiguous copies of the few
        # vectors keep the products' inner loop contiguous.
        x, y = x.copy(), y.copy()
    np.multiply(x, c, out=X)
    X += y * s
    np.multiply(-x, s, out=Y)
    Y += y * c
    return out


def to_cs(points, state: MotionState, planar: bool = False):
    """Map tooth-frame points (..., 2) to the CS frame with a broadcastable MotionState (``planar``:
    as in :func:`vectors_to_cs`)."""
    out = vectors_to_cs(points, state, planar)
    out[..., 0] += state.origin[..., 0]
    out[..., 1] += state.origin[..., 1]
    return out
