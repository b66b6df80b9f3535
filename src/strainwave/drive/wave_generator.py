"""Wave generators: the deformation of the FS neutral curve (paper, Eq. 2-3, and the cosine cam).

Symbols: phi is the polar angle of an FS point on the *undeformed* neutral curve, measured from the
wave generator's major axis (rad); w(phi) is the radial and v(phi) the tangential displacement of the
neutral curve (mm, v positive in the sense of increasing phi); w_0 = w(0) is the maximum radial
deformation. Every generator here is inextensible, dv/dphi = -w, which the tests check.

The *normal rotation* mu(phi) is the angle (rad) between the deformed curve's normal and its radius
vector, measured in the sense of Eq. 5 (from y towards x). The paper's Eq. 4 prints
``mu = (dw/dbeta)/r``; the reading that meshes (docs/readings.md, misprint 4) is ``mu = -(dw/dphi)/r``,
the small-deformation normal. ``exact`` gives the normal of the deformed curve
rho(phi) = r + w at polar angle phi + v/r exactly; the two agree to micrometres on the example.

Four-force ring (Eq. 2-3), with k = w_0 / (A - 4/pi), A = sin b + (pi/2 - b) cos b, B = cos b + b sin b:

    0 <= phi <= b:    w = k [A cos phi + phi sin b sin phi - 4/pi]
                      v = -k [A sin phi + sin b (sin phi - phi cos phi) - (4/pi) phi]
    b <= phi <= pi/2: w = k [B sin phi + (pi/2 - phi) cos b cos phi - 4/pi]
                      v = -k [-B cos phi + (pi/2 - phi) cos b sin phi - cos b cos phi - (4/pi) phi + 2]

Eq. 3 as printed has ``-cos b (cos phi + phi sin phi)`` in v: v then jumps at phi = b, is not zero
at 90 deg and breaks dv/dphi = -w; ``-cos b cos phi`` (docs/readings.md, misprint 2) fixes all three. The
printed theta of Eq. 3 has the wrong overall sign (misprint 3); here theta = (v - dw/dphi)/r in both
ranges, as in Eq. 2. Outside [0, pi/2] the ring is continued by its symmetry: w and v are even and
odd about phi = 0, even and odd about phi = pi/2 (w(pi - phi) = w(phi), v(pi - phi) = -v(phi)).

Cosine cam: w = w_0 cos 2 phi, v = -(w_0/2) sin 2 phi.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Deformation:
    """w, v and the derivatives of w (mm per rad^k) at an array of phi."""

    w: np.ndarray
    v: np.ndarray
    dw: np.ndarray
    d2w: np.ndarray


@dataclass(frozen=True)
class FourForceRing:
    """Ring deformed by four forces at +-beta about the major axis (Eq. 2-3, corrected)."""

    max_radial_deformation: float   #: w_0 (mm)
    beta: float                     #: force angle beta (rad)

    name = "four-force"

    def deformation(self, phi) -> Deformation:
        phi = np.asarray(phi, dtype=float)
        b = self.beta
        sb, cb = math.sin(b), math.cos(b)
        A = sb + (math.pi / 2 - b) * cb
        B = cb + b * sb
        k = self.max_radial_deformation / (A - 4 / math.pi)
        # Fold phi into [0, pi/2] by the ring's symmetries and remember the signs.
        x = np.mod(phi + math.pi / 2, math.pi) - math.pi / 2     # even/odd about 0 with period pi
        s_odd = np.where(x < 0, -1.0, 1.0)
        x = np.abs(x)
        s, c = np.sin(x), np.cos(x)
        first = x <= b
        q = math.pi / 2 - x
        w = np.where(first, A * c + x * sb * s - 4 / math.pi, B * s + q * cb * c - 4 / math.pi)
        v = np.where(first, A * s + sb * (s - x * c) - 4 / math.pi * x,
                     -B * c + q * cb * s - cb * c - 4 / math.pi * x + 2.0)
        dw = np.where(first, -A * s + sb * (s + x * c), B * c - cb * c - q * cb * s)
        d2w = np.where(first, -A * c + sb * (2 * c - x * s), -B * s + 2 * cb * s - q * cb * c)
        return Deformation(k * w, -k * v * s_odd, k * dw * s_odd, k * d2w)


@dataclass(frozen=True)
class CosineCam:
    """Cosine (elliptical-like) cam: w = w_0 cos 2phi."""

    max_radial_deformation: float   #: w_0 (mm)

    name = "cosine"

    def deformation(self, phi) -> Deformation:
        phi = np.asarray(phi, dtype=float)
        w0 = self.max_radial_deformation
        c2, s2 = np.cos(2 * phi), np.sin(2 * phi)
        return Deformation(w0 * c2, -0.5 * w0 * s2, -2 * w0 * s2, -4 * w0 * c2)


def normal_rotation(deformation: Deformation, neutral_radius: float, exact: bool = False):
    """mu(phi) and dmu/dphi (rad, rad/rad): the tooth axis's tilt from the radius vector.

    ``exact=False`` is the paper's small-deformation reading mu = -(dw/dphi)/r (misprint 4 corrected);
    it needs d2w for the derivative. ``exact=True`` uses the deformed curve's true normal
    mu = atan(-w' / D) with D = (r + w)(1 + v'/r) = r - w^2/r.
    """
    r = neutral_radius
    d = deformation
    if not exact:
        return -d.dw / r, -d.d2w / r
    D = r - d.w**2 / r
    dD = -2.0 * d.w * d.dw / r
    mu = np.arctan2(-d.dw, D)
    dmu = (-d.d2w * D + d.dw * dD) / (D**2 + d.dw**2)
    return mu, dmu


def theta(deformation: Deformation, neutral_radius: float):
    """The paper's theta = (v - dw/dphi)/r (rad): rotation of the deformed curve's normal (Eq. 2-3)."""
    return (deformation.v - deformation.dw) / neutral_radius
