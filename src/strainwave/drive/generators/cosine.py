"""Cosine cam: w = w_0 cos 2 phi, v = -(w_0/2) sin 2 phi (the k = 2 mode alone, references.md 1.1).

Its exact curve is the paper's deformed curve made inextensible (the paper's reading keeps w and v in
the material angle; :func:`~strainwave.drive.neutral_curve.inextensible_material_curve`): the FS point
at material angle phi lies at radius rho = r + w_0 + lam w_0 (cos 2 phi - 1) and polar angle
psi = phi - lam (w_0 / 2r) sin 2 phi, with lam (1.00403 on the example, r = 45, w_0 = 0.36 mm) making
the perimeter 2 pi r. That is not the polar-angle curve rho(psi) = r + w_0 + lam' w_0 (cos 2 psi - 1)
(lam' = 1.00813 there): the two differ in radius by up to about w_0^2 / r (2.95 um there). The
elliptical cam is the other exact neighbour of the same small-displacement form.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from strainwave.drive.generators.base import GeneratorSpec, Deformation, SmallDisplacementGenerator

TYPE = "cosine"
KEYS: dict = {}
REQUIRED: set = set()
DEFAULT_KINEMATICS = "paper"


@dataclass(frozen=True)
class CosineCam(SmallDisplacementGenerator):
    """Cosine cam: w = w_0 cos 2phi."""

    max_radial_deformation: float   #: w_0 (mm)
    neutral_radius: float           #: r (mm)

    name: ClassVar[str] = "cosine"

    def description(self) -> str:
        return "cosine cam, w = w0 cos 2φ"

    def deformation(self, phi) -> Deformation:
        return _cosine(phi, self.max_radial_deformation)

    def _joint_key(self):
        """Cosine cams differ only in w_0: any share one evaluation, with w_0 per point."""
        return ()

    def _joint_parameters(self):
        return self.max_radial_deformation

    def _joint_evaluation(self, phi, per_point) -> Deformation:
        return _cosine(phi, per_point)


def _cosine(phi, w0) -> Deformation:
    """w = w_0 cos 2phi, v = -w_0 sin(2phi) / 2 and the derivatives of w (``w0`` a float or one per phi)."""
    phi = np.asarray(phi, dtype=float)
    c2, s2 = np.cos(2 * phi), np.sin(2 * phi)
    return Deformation(w0 * c2, -0.5 * w0 * s2, -2 * w0 * s2, -4 * w0 * c2)


@dataclass(frozen=True)
class CosineSpec(GeneratorSpec):
    type: ClassVar[str] = TYPE

    def build(self, neutral_radius: float, w0: float) -> CosineCam:
        return CosineCam(w0, neutral_radius)


def spec_from_table(values: dict, base_dir) -> CosineSpec:
    return CosineSpec()
