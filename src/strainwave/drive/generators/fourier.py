"""A user's deformation as a modal series: w(phi) = sum a_k cos k phi over even k >= 2.

The modal form of an inextensible thin ring (references.md section 1.1): v = -sum a_k sin(k phi)/k, so
dv/dphi = -w exactly; w_0 = w(0) = sum a_k; curvature change Delta kappa = sum (k^2 - 1) a_k cos(k phi)
/ r^2. Modes 0 and 1 carry no bending and would break inextensibility or move the ring rigidly, and
odd modes break the two-wave symmetry, so only even k >= 2 are taken. ``coefficients`` in the design
file lists a_2, a_4, a_6, ... (mm), a zero for a mode left out; w must be largest on the major axis
and negative on the minor axis, w(90 deg) = a_2 - a_4 + a_6 - ... < 0 (the minor axis drawn in).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np

from strainwave.drive.generators.base import GeneratorSpec, Deformation, SmallDisplacementGenerator, modal_deformation
from strainwave.errors import DesignError

TYPE = "fourier"
KEYS = {"coefficients": list}
REQUIRED = {"coefficients"}
DEFAULT_KINEMATICS = "paper"


@dataclass(frozen=True)
class FourierDeformation(SmallDisplacementGenerator):
    """w = sum a_k cos k phi, k = 2, 4, ...; ``coefficients`` are a_2, a_4, ... scaled to w(0) = w_0."""

    coefficients: tuple             #: a_2, a_4, ... as given (mm)
    max_radial_deformation: float   #: w_0 (mm); the coefficients are scaled to sum to it
    neutral_radius: float           #: r (mm)

    name: ClassVar[str] = "fourier"

    @cached_property
    def terms(self) -> dict:
        scale = self.max_radial_deformation / sum(self.coefficients)
        return {2 * (i + 1): a * scale for i, a in enumerate(self.coefficients) if a != 0.0}

    def description(self) -> str:
        return "fourier, w = Σ a_k cos kφ (" + ", ".join(
            f"a{k} = {a:.4g}" for k, a in self.terms.items()) + " mm)"

    def deformation(self, phi) -> Deformation:
        return modal_deformation(phi, self.terms)

    def _joint_key(self):
        """Series of the same orders (the coefficients scaled to each w_0) share one evaluation, with
        each a_k per point (modal_deformation's arithmetic is elementwise in a_k)."""
        return tuple(self.terms)

    def _joint_parameters(self):
        return tuple(self.terms.values())

    def _joint_evaluation(self, phi, per_point) -> Deformation:
        return modal_deformation(phi, dict(zip(self._joint_key(), per_point)))


@dataclass(frozen=True)
class FourierSpec(GeneratorSpec):
    coefficients: tuple                 #: a_2, a_4, ... (mm)

    type: ClassVar[str] = TYPE

    deformation_key = "wave_generator.coefficients"

    def deformation_of(self, neutral_radius: float) -> float:
        """w_0 = sum a_k (mm): the coefficients set it, not [drive]."""
        return float(sum(self.coefficients))

    def file_keys(self) -> dict:
        return {"coefficients": list(self.coefficients)}

    def build(self, neutral_radius: float, w0: float) -> FourierDeformation:
        return FourierDeformation(self.coefficients, w0, neutral_radius)

    def validate(self, neutral_radius: float, w0: float) -> None:
        phi = np.linspace(0.0, math.pi, 4001)
        w = self.build(neutral_radius, w0).deformation(phi).w
        k = int(np.argmax(w))
        if w[k] > w0 * (1 + 1e-9):
            raise DesignError("wave_generator.coefficients",
                              f"w peaks at phi = {math.degrees(phi[k]):.1f} deg ({w[k]:.6g} mm), not on the "
                              f"major axis (w_0 = sum a_k = {w0:.6g} mm): the major axis must carry the "
                              "largest radial deformation")
        minor = float(w[phi.size // 2])             # phi = 90 deg: the minor axis
        if minor >= 0:
            raise DesignError("wave_generator.coefficients",
                              f"w(90 deg) = a_2 - a_4 + a_6 - ... = {minor:.6g} mm must be negative: a two-wave "
                              "generator draws the minor axis in, so that the FS teeth there come out of the CS")


def spec_from_table(values: dict, base_dir) -> FourierSpec:
    coefficients = values["coefficients"]
    key = "wave_generator.coefficients"
    if not coefficients:
        raise DesignError(key, "give a_2, a_4, ... (mm): at least one coefficient")
    for i, a in enumerate(coefficients):
        if isinstance(a, bool) or not isinstance(a, (int, float)) or not math.isfinite(a):
            raise DesignError(key, f"a_{2 * (i + 1)} must be a finite number (mm), got {a!r}")
    total = float(sum(coefficients))
    if not total > 0:
        raise DesignError(key, f"w_0 = sum a_k = {total:.6g} mm must be positive (w_0 is on the major axis)")
    return FourierSpec(tuple(float(a) for a in coefficients))
