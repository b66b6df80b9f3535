"""Manufacturing and inspection data of a design: what a workshop measures and sets up.

* Tip and root diameters of the FS (undeformed) and the CS, from the computed profiles.
* Tooth thickness and space width on the reference (pitch) circles d = m z, as arcs, and the FS
  chordal thickness and height for a tooth caliper.
* The dimension over two balls (FS) and between two balls (CS) for a stated ball diameter D_M,
  computed on the actual profile: the ball centre lies on the space's (FS) or the CS space's axis
  where the ball touches both flanks, i.e. where the nearest-point distance from the centre to the
  computed profile equals D_M / 2 (solved by bracketing on a dense exact sampling of the profile).
  With an even tooth count the balls sit in opposite spaces, M = 2 R_M +- D_M; with an odd count
  M = 2 R_M cos(90 deg / z) +- D_M (+ over balls, - between balls, ISO 21771 / DIN 3960 convention).
  :func:`involute_over_balls` is the closed form for involute gears, the independent check.
* The hob (single start, lead angle lambda): module and pressure angle in the normal section (the
  basic rack), axial pitch pi m / cos lambda, axial pressure angle atan(tan alpha0 / cos lambda),
  reference diameter m / sin lambda.
* The CS shaper cutter: teeth, pitch radius, centre distance m (Z_G - z_c) / 2, and the round trip
  (the CS regenerated from the cutter against the designed one,
  :func:`strainwave.outputs.drawings.cutter.regenerate`).

Lengths in mm, angles in degrees in the returned data (the names say so).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.errors import GeometryError
from strainwave.outputs.drawings.cmm import cmm_points
from strainwave.outputs.drawings.outlines import cs_outline, fs_outline
from strainwave.outputs.spline_names import mating_names

#: Spacing (mm) of the exact profile points the ball contact is found on; the nearest-point
#: distance to such a sampling is within (spacing / 2)^2 / D_M (< 1e-9 mm) of the distance to the curve.
PROFILE_SPACING = 2e-5


def involute(a):
    return np.tan(a) - a


def _inverse_involute(value: float) -> float:
    from scipy.optimize import brentq
    return brentq(lambda a: math.tan(a) - a - value, 1e-9, math.radians(89.0), xtol=1e-15)


def involute_over_balls(teeth: int, module: float, pressure_angle: float, thickness: float,
                        ball: float, internal: bool = False) -> tuple[float, float]:
    """(ball centre radius, dimension) of a spur involute gear by the closed form.

    External: inv a_M = s / d + inv a + D_M / d_b - pi / z, M = 2 R_M + D_M (over balls). Internal:
    ``thickness`` is the space width e, inv a_M = e / d + inv a - D_M / d_b, M = 2 R_M - D_M (between
    balls). R_M = d_b / (2 cos a_M); odd z: 2 R_M cos(pi / 2z). d = m z, d_b = d cos a.
    """
    d = module * teeth
    db = d * math.cos(pressure_angle)
    if internal:
        inv_m = thickness / d + float(involute(pressure_angle)) - ball / db
    else:
        inv_m = thickness / d + float(involute(pressure_angle)) + ball / db - math.pi / teeth
    radius = db / (2.0 * math.cos(_inverse_involute(inv_m)))
    across = 2.0 * radius * (1.0 if teeth % 2 == 0 else math.cos(math.pi / (2 * teeth)))
    return radius, across - ball if internal else across + ball


@dataclass(frozen=True)
class BallMeasurement:
    """A ball of ``ball_diameter`` touching both flanks: its centre radius, the contact point's radius
    and the profile part touched there, and the dimension over / between two balls."""

    ball_diameter: float
    centre_radius: float
    contact_radius: float
    contact_part: str
    dimension: float


def ball_on_axis(points: np.ndarray, parts: np.ndarray, axis_angle: float, ball: float, r_from: float,
                 r_to: float, teeth: int, internal: bool) -> BallMeasurement:
    """The ball of diameter ``ball`` whose centre lies on the ray at ``axis_angle`` (from +y towards
    +x) and touches the profile ``points`` (named by ``parts``), pushed in from radius ``r_from``
    (outside the space, clear of the profile) towards ``r_to``: the first radius where the
    nearest-point distance to the profile falls to ball / 2."""
    from scipy.optimize import brentq
    from scipy.spatial import cKDTree
    tree = cKDTree(points)
    axis = np.array([math.sin(axis_angle), math.cos(axis_angle)])

    def gap(r):
        return tree.query(r * axis)[0] - ball / 2.0

    radii = np.linspace(r_from, r_to, 2001)
    g = tree.query(radii[:, None] * axis)[0] - ball / 2.0
    if g[0] <= 0:
        raise GeometryError(f"a ball of {ball:g} mm does not fit clear of the profile at R {r_from:.4f} mm")
    touch = np.flatnonzero(g <= 0)
    if not len(touch):
        raise GeometryError(f"a ball of {ball:g} mm falls through the space (no contact before R {r_to:.4f} mm)")
    i = int(touch[0])
    r = brentq(gap, radii[i - 1], radii[i], xtol=1e-12)
    j = int(tree.query(r * axis)[1])
    across = 2.0 * r * (1.0 if teeth % 2 == 0 else math.cos(math.pi / (2 * teeth)))
    return BallMeasurement(ball, r, float(np.linalg.norm(points[j])), str(parts[j]),
                           across - ball if internal else across + ball)


def _flank_angle(points: np.ndarray, radius: float, right: bool) -> float:
    """Polar angle (from +y towards +x) where the flank on the +x (``right``) or -x side crosses
    ``radius``; ``points`` run along the profile."""
    r = np.linalg.norm(points, axis=1)
    theta = np.arctan2(points[:, 0], points[:, 1])
    side = theta > 0 if right else theta < 0
    crossings = np.flatnonzero(side[:-1] & side[1:] & ((r[:-1] - radius) * (r[1:] - radius) <= 0))
    if not len(crossings):
        raise GeometryError(f"the profile does not cross R {radius:.4f} mm")
    k = int(crossings[0])
    t = (radius - r[k]) / (r[k + 1] - r[k])
    return float(theta[k] + t * (theta[k + 1] - theta[k]))


def ideal_ball(points: np.ndarray, axis_angle: float, radius: float, right: bool) -> float:
    """The ball diameter that touches the flank at ``radius``: twice the distance from the flank point
    there along its normal to the axis (the usual choice, contact at the reference circle)."""
    th = _flank_angle(points, radius, right)
    p = radius * np.array([math.sin(th), math.cos(th)])
    k = int(np.argmin(np.linalg.norm(points - p, axis=1)))
    t = points[min(k + 1, len(points) - 1)] - points[max(k - 1, 0)]
    n = np.array([-t[1], t[0]]) / np.linalg.norm(t)
    axis = np.array([math.sin(axis_angle), math.cos(axis_angle)])
    # p + s n lies on the axis line: cross(p + s n, axis) = 0.
    s = -(p[0] * axis[1] - p[1] * axis[0]) / (n[0] * axis[1] - n[1] * axis[0])
    return 2.0 * abs(s)


def standard_ball(diameter: float) -> float:
    """The measuring ball nearest to ``diameter`` in steps of 0.05 mm (the usual fine-pitch sets)."""
    return max(0.05, round(diameter / 0.05) * 0.05)


def _dense(outline):
    pts = cmm_points(outline, PROFILE_SPACING, "one")
    return pts.points, pts.segment


def inspection_data(ev, ball_fs: float | None = None, ball_cs: float | None = None, lead_angle_deg: float = 3.0,
                    cutter_teeth: int | None = 60) -> dict:
    """Every value of the module docstring as {section: [(label, value, unit, note)]}; balls default to
    the standard size nearest the ideal one (contact at the reference circle); ``cutter_teeth`` None
    leaves the shaper cutter out (its envelopes take seconds)."""
    d = ev.design.drive
    names = mating_names(d)
    zr, zg, m = d.flexspline_teeth, d.circular_spline_teeth, d.module
    fs_pts, fs_parts = _dense(fs_outline(ev.fs, zr))
    cs_pts, cs_parts = _dense(cs_outline(ev))
    r2, rg = d.fs_pitch_radius, d.cs_pitch_radius
    fs_root = float(np.linalg.norm(fs_pts, axis=1).min())
    cs_root = float(np.linalg.norm(cs_pts, axis=1).max())
    # FS tooth 0 is centred on +y: the flank on +x at r2 gives half the tooth thickness.
    fs_half = _flank_angle(fs_pts, r2, right=True)
    cs_half = _flank_angle(cs_pts, rg, right=True)          # CS space 0 is centred on +y
    fs_space_axis = math.pi / zr
    ball_fs = ball_fs or standard_ball(ideal_ball(fs_pts, fs_space_axis, r2, right=True))
    ball_cs = ball_cs or standard_ball(ideal_ball(cs_pts, 0.0, rg, right=True))
    over = ball_on_axis(fs_pts, fs_parts, fs_space_axis, ball_fs, d.fs_tip_radius + ball_fs, fs_root, zr, False)
    between = ball_on_axis(cs_pts, cs_parts, 0.0, ball_cs, d.cs_tip_radius - ball_cs, cs_root, zg, True)
    s_fs = 2.0 * r2 * fs_half
    e_cs = 2.0 * rg * cs_half
    out = {"FS (undeformed)": [
        ("tip diameter", 2.0 * d.fs_tip_radius, "mm", "2 r_aR"),
        ("root diameter", 2.0 * fs_root, "mm", "of the generated profile"),
        ("reference (pitch) diameter", 2.0 * r2, "mm", "m Z_R"),
        ("tooth thickness on the reference circle (arc)", s_fs, "mm", ""),
        ("space width on the reference circle (arc)", 2.0 * math.pi * r2 / zr - s_fs, "mm", ""),
        ("chordal tooth thickness", 2.0 * r2 * math.sin(fs_half), "mm", "at the reference circle"),
        ("chordal height", d.fs_tip_radius - r2 * math.cos(fs_half), "mm", "tip to the chord"),
        ("ball diameter D_M", ball_fs, "mm", "stated"),
        ("dimension over two balls M_d", over.dimension, "mm",
         f"{'opposite spaces' if zr % 2 == 0 else 'odd Z_R: spaces nearest opposite'}; contact at R "
         f"{over.contact_radius:.4f} mm ({over.contact_part})"),
    ], names.abbreviation: [
        ("tip diameter (inside)", 2.0 * d.cs_tip_radius, "mm", "2 r_aG"),
        ("root diameter", 2.0 * cs_root, "mm", f"of the {names.abbreviation} profile"),
        ("reference (pitch) diameter", 2.0 * rg, "mm", "m Z_G"),
        ("space width on the reference circle (arc)", e_cs, "mm", ""),
        ("tooth thickness on the reference circle (arc)", 2.0 * math.pi * rg / zg - e_cs, "mm", ""),
        ("ball diameter D_M", ball_cs, "mm", "stated"),
        ("dimension between two balls M_i", between.dimension, "mm",
         f"{'opposite spaces' if zg % 2 == 0 else f'odd {names.teeth_symbol}: spaces nearest opposite'}; contact at R "
         f"{between.contact_radius:.4f} mm ({between.contact_part})"),
    ]}
    lead = math.radians(lead_angle_deg)
    rack = ev.rack
    if rack is None:                        # an FS tooth given directly: no rack, no hob
        return _with_cutter(out, ev, cutter_teeth)
    # A rack with a flank line has a pressure angle; the S-tooth's flank is one curve (its drawing).
    a0 = getattr(rack.params, "pressure_angle", None)
    angle_rows = [] if a0 is None else [
        ("pressure angle (normal)", math.degrees(a0), "deg", "α0 of the flank line"),
        ("axial pressure angle", math.degrees(math.atan(math.tan(a0) / math.cos(lead))), "deg", "atan(tan α0 / cos λ)")]
    out["Hob (single start)"] = [
        ("module (normal)", m, "mm", "the basic rack"),
        *angle_rows[:1],
        ("lead angle", lead_angle_deg, "deg", "stated"),
        ("reference diameter", m / math.sin(lead), "mm", "m / sin λ for one start"),
        ("axial pitch", rack.pitch / math.cos(lead), "mm", "π m / cos λ"),
        *angle_rows[1:],
        ("tooth height", rack.params.addendum + rack.params.dedendum, "mm", "h_a + h_f of the rack"),
    ]
    return _with_cutter(out, ev, cutter_teeth)


def _with_cutter(out: dict, ev, cutter_teeth: int | None) -> dict:
    """``out`` with the CS shaper cutter's section (none when ``cutter_teeth`` is None)."""
    zg, m = ev.design.drive.circular_spline_teeth, ev.design.drive.module
    names = mating_names(ev.design.drive)
    cs = names.abbreviation
    if cutter_teeth:
        from strainwave.outputs.drawings.cutter import regenerate, shaper_cutter
        from strainwave.outputs.drawings.options import CutterOptions
        options = CutterOptions(teeth=cutter_teeth)
        cutter = shaper_cutter(ev.wall, ev.cs_tip_theta, zg, m, options, cs)
        trip = regenerate(cutter, ev.wall, ev.cs_tip_theta, options)
        out[f"{cs} shaper cutter"] = [
            ("teeth z_c", cutter.teeth, "", "stated"),
            ("pitch diameter", 2.0 * cutter.pitch_radius, "mm", "m z_c"),
            ("tip diameter", 2.0 * cutter.tip_radius, "mm", ""),
            ("root diameter", 2.0 * cutter.root_radius, "mm", ""),
            (f"centre distance to the {cs}", cutter.center_distance, "mm", f"m ({names.teeth_symbol} - z_c) / 2"),
            ("round trip on the working flank", trip.deviation * 1e3, "µm",
             f"{cs} regenerated from the cutter minus the design, R {trip.flank_range[0]:.4f}-"
             f"{trip.flank_range[1]:.4f} mm"),
            ("round trip over the whole wall", trip.wall_deviation * 1e3, "µm", "root zone included"),
        ]
    return out
