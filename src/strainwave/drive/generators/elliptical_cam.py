"""Elliptical cam: the FS neutral curve is the cam ellipse offset outward by ``offset`` = d.

The model of simeonwolf/harmonic-drive (``HarmonicDrive.update``, ``Wavegenerator.aequidistant``; d =
ball diameter + half the FS rim there) and, with d = 0, of the twin's ``flex_common/ellipse.py`` (the
neutral curve is the ellipse itself), references.md section 1.3:

    a_c = r + w_0 - d           cam semi-major axis: the neutral curve's major vertex at r + w_0
    L(a_c, b_c) + 2 pi d = 2 pi r,   L(a, b) = 4 a E(1 - b^2/a^2)   (E: scipy.special.ellipe)

so the offset curve, whose perimeter is exactly L + 2 pi d, is inextensible. b_c exists only while
4 a_c < 2 pi (r - d) (a flat ellipse's perimeter tends to 4 a), that is d < r - 2 w_0/(pi - 2). With
E(t) = a_c cos t + i b_c sin t (y + i x, t the ellipse's parameter), q = |E'|, the ellipse's curvature
k_E = a_c b_c / q^3 and its outward normal n = -i E'/q, the neutral curve is z = E + d n with
dz/dt = E' (1 + d k_E) exactly.

Its exact reading is the default (``[analysis] kinematics = "exact"``); its small-displacement form
is the modal series of its w(phi) in the material angle, k >= 2 (base.ExactCurveGenerator).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np

from strainwave.geometry.brent import brent_root
from strainwave.drive.generators.base import GeneratorSpec, ExactCurveGenerator
from strainwave.drive.neutral_curve import CurvePoints
from strainwave.errors import DesignError

TYPE = "elliptical-cam"
KEYS = {"offset": float}
REQUIRED: set = set()
DEFAULT_KINEMATICS = "exact"


def ellipse_perimeter(a: float, b: float) -> float:
    """Perimeter of the ellipse with semi-axes a >= b (mm): 4 a E(1 - b^2/a^2)."""
    from scipy.special import ellipe      # here, not at import: `strainwave --help` loads no SciPy
    return 4.0 * a * float(ellipe(1.0 - (b / a) ** 2))


def cam_semi_axes(neutral_radius: float, w0: float, offset: float) -> tuple[float, float]:
    """(a_c, b_c) of the cam whose outward offset by ``offset`` has its major vertex at r + w_0 and
    perimeter 2 pi r; DesignError naming ``wave_generator.offset`` when no b_c gives that perimeter."""
    r, d = neutral_radius, offset
    # 0 < 4 a_c < 2 pi (r - d) with a_c = r + w_0 - d is d < r - 2 w_0/(pi - 2), which also keeps a_c > 0.
    largest = r - 2 * w0 / (math.pi - 2)
    if not d < largest:
        raise DesignError("wave_generator.offset",
                          f"d = {d:g} mm must be below r - 2 w_0/(pi - 2) = {largest:.6g} mm (r = {r:g} mm, "
                          f"w_0 = {w0:.6g} mm): the neutral curve is inextensible only if the cam ellipse, "
                          "a_c = r + w_0 - d, has perimeter 2 pi (r - d), and an ellipse's perimeter is more than "
                          "4 a_c")
    a = r + w0 - d
    target = 2 * math.pi * (r - d)
    b = brent_root(lambda b: ellipse_perimeter(a, b) - target, 1e-9 * a, a, xtol=1e-13, rtol=4 * np.finfo(float).eps)
    return a, b


@dataclass(frozen=True)
class EllipticalCam(ExactCurveGenerator):
    """Neutral curve = cam ellipse (a_c, b_c) offset outward by d (module doc)."""

    max_radial_deformation: float   #: w_0 (mm)
    offset: float                   #: d (mm)
    neutral_radius: float           #: r (mm)

    name: ClassVar[str] = "elliptical-cam"

    @cached_property
    def semi_axes(self) -> tuple[float, float]:
        return cam_semi_axes(self.neutral_radius, self.max_radial_deformation, self.offset)

    def description(self) -> str:
        a, b = self.semi_axes
        return f"elliptical cam a_c = {a:.6f}, b_c = {b:.6f} mm, offset d = {self.offset:g} mm"

    def curve(self, t):
        a, b = self.semi_axes
        d = self.offset
        t = np.asarray(t, dtype=float)
        c, s = np.cos(t), np.sin(t)
        e = a * c + 1j * b * s
        de = -a * s + 1j * b * c
        q = np.abs(de)
        k = a * b / q**3
        dq = (a * a - b * b) * s * c / q
        dk = -3.0 * k * dq / q
        return CurvePoints(e - 1j * d * de / q, de * (1 + d * k), -e * (1 + d * k) + de * d * dk)

    def details(self) -> dict:
        a, b = self.semi_axes
        return {"cam_semi_major_mm": a, "cam_semi_minor_mm": b, "offset_mm": self.offset,
                "neutral_semi_major_mm": a + self.offset, "neutral_semi_minor_mm": b + self.offset}


@dataclass(frozen=True)
class EllipticalCamSpec(GeneratorSpec):
    offset: float = 0.0                 #: d (mm)

    type: ClassVar[str] = TYPE

    def file_keys(self) -> dict:
        return {"offset": self.offset}

    def build(self, neutral_radius: float, w0: float) -> EllipticalCam:
        return EllipticalCam(w0, self.offset, neutral_radius)

    def validate(self, neutral_radius: float, w0: float) -> None:
        cam_semi_axes(neutral_radius, w0, self.offset)


def spec_from_table(values: dict, base_dir) -> EllipticalCamSpec:
    offset = values.get("offset", 0.0)
    if offset < 0:
        raise DesignError("wave_generator.offset", f"must be zero or positive (mm, outward from the cam to "
                          f"the neutral curve), got {offset}")
    return EllipticalCamSpec(offset)
