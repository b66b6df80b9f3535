"""The paper's four-force ring (Eq. 2-3, corrected) and its modal series.

Four-force ring, with k = w_0 / (A - 4/pi), A = sin b + (pi/2 - b) cos b, B = cos b + b sin b:

    0 <= phi <= b:    w = k [A cos phi + phi sin b sin phi - 4/pi]
                      v = -k [A sin phi + sin b (sin phi - phi cos phi) - (4/pi) phi]
    b <= phi <= pi/2: w = k [B sin phi + (pi/2 - phi) cos b cos phi - 4/pi]
                      v = -k [-B cos phi + (pi/2 - phi) cos b sin phi - cos b cos phi - (4/pi) phi + 2]

Eq. 3 as printed has ``-cos b (cos phi + phi sin phi)`` in v: v then jumps at phi = b, is not zero
at 90 deg and breaks dv/dphi = -w; ``-cos b cos phi`` (docs/readings.md, misprint 2) fixes all three. The
printed theta of Eq. 3 has the wrong overall sign (misprint 3); here theta = (v - dw/dphi)/r in both
ranges, as in Eq. 2. Outside [0, pi/2] the ring is continued by its symmetry: w and v are even and
odd about phi = 0, even and odd about phi = pi/2 (w(pi - phi) = w(phi), v(pi - phi) = -v(phi)).

The same ring as a modal series (references.md section 1.1, an inextensible ring under equal radial
forces at +-b, pi +- b): w = c sum_{k = 2, 4, ...} cos(k b) / (k^2 - 1)^2 cos k phi, c normalising
w(0) = w_0 (:func:`loaded_ring_coefficients`; the tests check it against the closed form).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np

from strainwave.drive.generators.base import GeneratorSpec, Deformation, SmallDisplacementGenerator
from strainwave.errors import DesignError
from strainwave.geometry.families.base import degrees
from strainwave.geometry.rack import radians_slip

TYPE = "four-force"
KEYS = {"beta_deg": float}
REQUIRED = {"beta_deg"}
DEFAULT_KINEMATICS = "paper"


@dataclass(frozen=True)
class FourForceRing(SmallDisplacementGenerator):
    """Ring deformed by four forces at +-beta about the major axis (Eq. 2-3, corrected)."""

    max_radial_deformation: float   #: w_0 (mm)
    beta: float                     #: force angle beta (rad)
    neutral_radius: float           #: r (mm)

    name: ClassVar[str] = "four-force"

    @property
    def curve_breaks(self) -> tuple:
        b = self.beta
        return (b, math.pi - b, math.pi + b, 2 * math.pi - b)

    def description(self) -> str:
        return f"four-force ring, β = {math.degrees(self.beta):.4g}°"

    @cached_property
    def _factors(self):
        """sin b, cos b, A, B and k = w_0 / (A - 4/pi) of Eq. 2-3."""
        b = self.beta
        sb, cb = math.sin(b), math.cos(b)
        A = sb + (math.pi / 2 - b) * cb
        return sb, cb, A, cb + b * sb, self.max_radial_deformation / (A - 4 / math.pi)

    @cached_property
    def _scales(self):
        """The factors of (w, v, dw, d2w) of Eq. 2-3 beyond the brackets: k, -k, k, k."""
        k = self._factors[4]
        return np.array([k, -k, k, k])

    def deformation(self, phi) -> Deformation:
        return self._deformation(phi, self._scales)

    def _joint_key(self):
        """Rings of one beta (a two-roller's, 0, too) share the brackets of Eq. 2-3; only the factor k
        (w_0) differs (:attr:`_scales`)."""
        return self.beta

    def _joint_parameters(self):
        return self._scales

    def _joint_evaluation(self, phi, per_point) -> Deformation:
        return self._deformation(phi, per_point)

    def _deformation(self, phi, factors) -> Deformation:
        """w, v, dw, d2w at phi: the brackets of Eq. 2-3 (beta's) times ``factors`` (:attr:`_scales`, or those
        of each phi: (4, phi.size)) and the signs of the fold."""
        phi = np.asarray(phi, dtype=float)
        scalar = not phi.ndim
        if scalar:
            phi = phi.reshape(1)         # the rows of the terms below are then arrays
        b = self.beta
        sb, cb, A, B, _k = self._factors
        # Fold phi into [0, pi/2] by the ring's symmetries and remember the signs (x is never -0.0:
        # it is a difference of unequal numbers or +0.0, so its sign is that of x < 0).
        x = np.mod(phi + math.pi / 2, math.pi) - math.pi / 2     # even/odd about 0 with period pi
        s_odd = np.copysign(1.0, x)
        x = np.abs(x)
        s, c = np.sin(x), np.cos(x)
        first = x <= b
        # The brackets of w, v, dw and d2w as the rows of one array, so that the choice of range, the
        # factor k and the signs are one operation each on all four (the solvers call this with small
        # arrays many times: each NumPy call costs more than its arithmetic).

        def near(out):         # 0 <= phi <= beta
            As, Ac, xc = A * s, A * c, x * c
            np.subtract(Ac + x * sb * s, 4 / math.pi, out=out[0])
            np.subtract(As + sb * (s - xc), 4 / math.pi * x, out=out[1])
            np.subtract(sb * (s + xc), As, out=out[2])
            np.subtract(sb * (2 * c - x * s), Ac, out=out[3])
            return out

        def far(out):          # beta <= phi <= pi/2
            qcb = (math.pi / 2 - x) * cb
            Bs, Bc, cbc, qs, qc = B * s, B * c, cb * c, qcb * s, qcb * c
            np.subtract(Bs + qc, 4 / math.pi, out=out[0])
            np.add(qs - Bc - cbc - 4 / math.pi * x, 2.0, out=out[1])
            np.subtract(Bc - cbc, qs, out=out[2])
            np.subtract(2 * cb * s - Bs, qc, out=out[3])
            return out

        # Only the range that holds every phi is evaluated when one does (the root solves' small calls).
        near_count = np.count_nonzero(first)
        terms = np.empty((4,) + x.shape)
        if near_count == x.size:
            near(terms)
        elif not near_count:
            far(terms)
        else:
            np.copyto(far(terms), near(np.empty_like(terms)), where=first)
        terms *= factors if factors.ndim > 1 else factors.reshape((4,) + (1,) * x.ndim)
        terms[1:3] *= s_odd
        return Deformation(*(t[0] for t in terms)) if scalar else Deformation(*terms)


def loaded_ring_coefficients(beta: float, w0: float, terms: int) -> dict:
    """a_k (mm), k = 2, 4, ... 2 terms, of the ring under equal radial forces at +-beta, pi +- beta."""
    k = np.arange(2, 2 * terms + 1, 2)
    a = np.cos(k * beta) / (k * k - 1.0) ** 2
    a *= w0 / a.sum()
    return dict(zip(k.tolist(), a.tolist()))


def check_ring(w0: float, beta: float, key: str = "wave_generator.beta_deg") -> None:
    """Eq. 2-3 describe a ring whose largest radial deformation is on the major axis; for beta above
    about 40.8 deg the ring's w(phi) peaks elsewhere (and its factor w_0 / (A - 4/pi) is singular near
    43.9 deg), so such a beta is refused rather than computed into a wrong shape."""
    phi = np.linspace(0.0, math.pi / 2, 2001)
    w = FourForceRing(w0, beta, 1.0).deformation(phi).w
    k = int(np.argmax(w))
    if not np.all(np.isfinite(w)) or w[k] > w0 * (1 + 1e-9):
        raise DesignError(key,
                          f"beta = {math.degrees(beta):.4g} deg: the four-force ring's radial deformation "
                          f"then peaks at phi = {math.degrees(phi[k]):.1f} deg, not on the major axis "
                          "(Eq. 2-3 hold for beta up to about 40.8 deg)")
    force_term = math.sin(beta) + (math.pi / 2 - beta) * math.cos(beta) - 4 / math.pi
    if force_term <= 0:
        # k = w_0 / (A - 4/pi) changes sign near 43.9 deg: beyond it Eq. 2-3 give w_0 on the major axis
        # only with the forces pulling the ring inwards, which no wave generator does.
        raise DesignError(key, f"beta = {math.degrees(beta):.4g} deg: Eq. 2-3 then need the four forces to pull the "
                          f"ring inwards (A - 4/pi = {force_term:.3g} <= 0); they hold for beta up to about 40.8 deg")


@dataclass(frozen=True)
class FourForceSpec(GeneratorSpec):
    beta: float                         #: force angle (rad)

    type: ClassVar[str] = TYPE

    def file_keys(self) -> dict:
        return {"beta_deg": degrees(self.beta)}

    def build(self, neutral_radius: float, w0: float) -> FourForceRing:
        return FourForceRing(w0, self.beta, neutral_radius)

    def validate(self, neutral_radius: float, w0: float) -> None:
        check_ring(w0, self.beta)

    def warnings(self, neutral_radius: float) -> tuple:
        # A beta near 0 is a ring all but held at its major axis (the two-roller generator's limit), so it
        # is built; but below a degree it is most likely a value in radians.
        beta_deg = math.degrees(self.beta)
        slip = radians_slip(beta_deg, 90)       # the range spec_from_table takes
        if not slip:
            return ()
        return (f"wave_generator.beta_deg: beta = {beta_deg:.4g} deg puts the four forces all but on the major axis; "
                f"{slip}",)


def spec_from_table(values: dict, base_dir) -> FourForceSpec:
    beta_deg = values["beta_deg"]
    if not 0 < beta_deg < 90:
        raise DesignError("wave_generator.beta_deg", f"must lie between 0 and 90 deg, got {beta_deg} "
                          "(beta = 0 is the two-roller generator, type = \"two-roller\")")
    return FourForceSpec(math.radians(beta_deg))
