"""Checks an involute designer makes besides the meshing analysis (references, section 2.1).

* Minor-axis tip clearance, arithmetic and valid for every family:
  ``c_tip = r_aG - (r_aR + w(90 deg))``, the radial gap between the CS tip circle and the FS tip
  circle carried by the neutral curve's radial displacement at the minor axis (the tooth axis is
  radial there: v and mu vanish by symmetry). With a cosine generator, Delta z = 2 and h_a = m on both
  gears it is (kappa - 1) m (tritao/materia ``gearkit/TOOTH_DESIGN_PLAN.md``).
* The rigid limit (w_0 -> 0, the FS a rigid involute pinion at centre distance
  a = m (Z_G - Z_R) / 2 inside the CS) of an involute pair, KHK *Gear technical data* p. 19:
  involute interference unless ``Z_R / Z_G >= 1 - tan alpha_a2 / tan alpha_wt``; trochoid (tip-tip)
  interference unless ``Z_R / Z_G >= theta_2 / theta_1`` with
  ``theta_1 = acos((r_a2^2 - r_a1^2 - a^2) / (2 a r_a1)) + inv alpha_a1 - inv alpha_wt`` and
  ``theta_2 = acos((r_a2^2 - r_a1^2 + a^2) / (2 a r_a2)) + inv alpha_a2 - inv alpha_wt``, where
  r_a1 = r_aR, r_a2 = r_aG, alpha_a = acos(r_b / r_a) and, unshifted, alpha_wt = a_0. A harmonic drive
  is not a rigid pair (at Delta z = 2 full-depth pairs fail these by construction), so the margins
  (left side minus right side) are figures and warnings, never a verdict on the design.
"""

from __future__ import annotations

import math

from strainwave.meshing.checks import Check, at_least


def minor_axis_tip_clearance(design, wave_generator) -> float:
    """c_tip (mm) of the module doc: positive when the tip circles clear at the minor axis."""
    d = design.drive
    w90 = float(wave_generator.deformation(math.pi / 2).w)
    return d.cs_tip_radius - (d.fs_tip_radius + w90)


def _inv(angle: float) -> float:
    return math.tan(angle) - angle


def rigid_limit_margins(design) -> dict:
    """Involute and trochoid interference margins of the rigid involute pair (module doc), or {}."""
    rack = design.rack
    if rack is None or rack.type != "involute":
        return {}
    d = design.drive
    a0 = rack.pressure_angle
    z1, z2 = d.flexspline_teeth, d.circular_spline_teeth
    a = d.nominal_deformation
    ra1, ra2 = d.fs_tip_radius, d.cs_tip_radius
    aa1 = math.acos(d.fs_pitch_radius * math.cos(a0) / ra1)
    aa2 = math.acos(min(1.0, d.cs_pitch_radius * math.cos(a0) / ra2))
    theta1 = math.acos(max(-1.0, min(1.0, (ra2**2 - ra1**2 - a**2) / (2 * a * ra1)))) + _inv(aa1) - _inv(a0)
    theta2 = math.acos(max(-1.0, min(1.0, (ra2**2 - ra1**2 + a**2) / (2 * a * ra2)))) + _inv(aa2) - _inv(a0)
    return {"rigid_involute_interference_margin": z1 / z2 - (1 - math.tan(aa2) / math.tan(a0)),
            "rigid_trochoid_interference_margin": z1 / z2 - theta2 / theta1}


def tooth_checks(design, wave_generator) -> tuple[dict, list[Check], list[str]]:
    """(figures, checks, warnings) of the module doc for ``design``; the check is the involute family's."""
    c_tip = minor_axis_tip_clearance(design, wave_generator)
    figures = {"minor_axis_tip_clearance_mm": c_tip, **rigid_limit_margins(design)}
    checks, warnings = [], []
    if design.rack is not None and design.rack.type == "involute":
        checks.append(at_least("minor_axis_tip_clearance", "minor-axis tip clearance", c_tip, 0.0, "mm",
                               ">= 0 mm (r_aG - r_aR - w(90 deg))"))
        for key, what in (("rigid_involute_interference_margin", "involute"),
                          ("rigid_trochoid_interference_margin", "trochoid (tip-tip)")):
            if figures[key] < 0:
                warnings.append(f"as a rigid pair (w_0 -> 0) these gears would have {what} interference "
                                f"(dimensionless margin {figures[key]:+.4g}); a flexspline is not rigid, the meshing analysis decides")
    return figures, checks, warnings
