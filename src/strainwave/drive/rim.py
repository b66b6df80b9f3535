"""Figures of the deformed neutral curve: harmonics of w, curvature change, rim bending stress.

Curvature change of the neutral curve over the turn: Delta kappa = kappa - 1/r on the exact curve, or
-(w + w'')/r^2 in the small-displacement reading (references.md section 1.1); the cosine cam's largest
is 3 w_0 / r^2. The rim's bending stress at its surface, thin-ring theory (references.md section 3c,
the twin's ``ring.py``): sigma = E s Delta kappa / 2, with s the rim thickness and E Young's modulus
(E, not the plane-strain E / (1 - nu^2), as the issue specifies).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from strainwave.drive.generators.base import curvature_extreme, harmonics


def material_harmonics(motion, orders=(0, 2, 4, 6, 8)) -> dict:
    """{"a<k>": a_k} (mm) of w(phi) = sum a_k cos k phi in the material angle phi, the motion's reading."""
    a, _b = harmonics(lambda phi: motion.wave(phi).w)
    return {f"a{k}": float(a[k]) for k in orders}


def wave_generator_figures(motion, rim_thickness: float | None = None, youngs_modulus: float | None = None) -> dict:
    """The wave generator's figures for the summary, the report and the JSON (mm, deg, 1/mm, MPa)."""
    out = _figures(motion, rim_thickness, youngs_modulus)
    return {**out, "harmonics_mm": dict(out["harmonics_mm"])}


@functools.lru_cache(maxsize=32)
def _figures(motion, rim_thickness, youngs_modulus) -> dict:
    wg = motion.wave_generator
    r = motion.neutral_radius
    w0 = wg.max_radial_deformation
    dk_max, dk_phi = curvature_extreme(lambda phi: motion.wave(phi).curvature_change)
    quarter = motion.wave(np.array([0.0, math.pi / 2]))
    out = {
        "type": wg.name,
        "description": wg.description(),
        "kinematics": motion.kinematics,
        **wg.details(),
        "max_radial_deformation_mm": float(quarter.w[0]),
        "minor_axis_deformation_mm": float(quarter.w[1]),
        "harmonics_mm": material_harmonics(motion),
        "exact_curve_perimeter_error": wg.arc.perimeter / (2 * math.pi * r) - 1.0,
        "max_curvature_change_per_mm": dk_max,
        "max_curvature_change_phi_deg": math.degrees(dk_phi),
        "max_curvature_change_r2_per_w0": dk_max * r * r / w0,
        "rim_thickness_mm": rim_thickness,
        "youngs_modulus_mpa": youngs_modulus,
        "max_rim_bending_stress_mpa": None,
    }
    if rim_thickness is not None and youngs_modulus is not None:
        out["max_rim_bending_stress_mpa"] = youngs_modulus * rim_thickness * dk_max / 2.0
    return out
