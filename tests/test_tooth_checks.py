"""The involute designer's checks (design/tooth_checks.py) against closed forms (references 2.1)."""

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from strainwave.design.files import design_from_dict
from strainwave.design.pipeline import wave_generator_of
from strainwave.design.tooth_checks import minor_axis_tip_clearance, rigid_limit_margins, tooth_checks

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
M = 0.36


def involute(wave_generator=None, **drive):
    data = tomllib.loads((EXAMPLES / "paper-90-involute.toml").read_text())
    data["drive"].update(drive)
    if wave_generator is not None:
        data["wave_generator"] = wave_generator
    return design_from_dict(data)


@pytest.mark.parametrize("kappa", [0.9, 1.0, 1.25])
def test_minor_axis_tip_clearance_of_a_full_depth_cosine_pair_is_kappa_minus_one_modules(kappa):
    # Cosine WG w(90 deg) = -w0, Delta z = 2 and h_a = m on both gears (h_n = 2 m): (kappa - 1) m.
    d = involute({"type": "cosine"}, max_radial_deformation=kappa * M, working_depth=2 * M)
    assert minor_axis_tip_clearance(d, wave_generator_of(d)) == pytest.approx((kappa - 1) * M, abs=1e-12)


def test_resal_ring_loses_its_minor_axis_share_of_the_tip_clearance():
    # Two opposite forces on a thin inextensible ring (Resal): w(90)/w0 = -2 (4 - pi) / (pi^2 - 8), so
    # the clearance is (kappa - 1) m - (pi^2 + 2 pi - 16) / (pi^2 - 8) w0 = ... - 0.0817 w0.
    d = involute({"type": "two-roller"}, max_radial_deformation=M, working_depth=2 * M)
    loss = (math.pi**2 + 2 * math.pi - 16) / (math.pi**2 - 8)
    assert loss == pytest.approx(0.0817, abs=1e-4)
    assert minor_axis_tip_clearance(d, wave_generator_of(d)) == pytest.approx(-loss * M, abs=1e-6)


def test_rigid_involute_interference_limit_is_the_cs_tip_circle_through_the_pinions_tangent_point():
    # KHK's z1/z2 >= 1 - tan a_a2 / tan a_wt says: the CS tip circle must not pass inside T1, where the
    # line of action touches the FS base circle; O2 T1 = sqrt(r_b2^2 + (a sin a_0)^2). Put r_aG there.
    d0 = involute()
    a0, dr = d0.rack.pressure_angle, d0.drive
    rb2 = dr.cs_pitch_radius * math.cos(a0)
    o2t1 = math.hypot(rb2, dr.nominal_deformation * math.sin(a0))
    for shift, sign in ((0.0, 0), (-0.01, 1), (0.01, -1)):          # h_n smaller: r_aG larger: clear
        d = involute(working_depth=2 * (dr.cs_pitch_radius - o2t1) + shift)
        margin = rigid_limit_margins(d)["rigid_involute_interference_margin"]
        assert margin == pytest.approx(0.0, abs=1e-12) if sign == 0 else math.copysign(1, margin) == sign


def test_rigid_limits_warn_but_never_fail_and_apply_to_involutes_only():
    # At Delta z = 2 a full-depth pair's tips interfere as a rigid pair by construction (r_a1 + a > r_a2,
    # references 2.1): the trochoid limit fails, the involute one (the CS tip circle outside T1) holds.
    d = involute({"type": "cosine"}, working_depth=2 * M)
    figures, checks, warnings = tooth_checks(d, wave_generator_of(d))
    assert d.drive.fs_tip_radius + d.drive.nominal_deformation > d.drive.cs_tip_radius
    assert figures["rigid_trochoid_interference_margin"] < 0 < figures["rigid_involute_interference_margin"]
    assert [c.name for c in checks] == ["minor-axis tip clearance"] and len(warnings) == 1
    assert "trochoid" in warnings[0]
    dca = design_from_dict(tomllib.loads((EXAMPLES / "paper-90.toml").read_text()))
    figures, checks, warnings = tooth_checks(dca, wave_generator_of(dca))
    assert "rigid_involute_interference_margin" not in figures and not checks and not warnings
    assert "minor_axis_tip_clearance_mm" in figures


def _tip_corner_enters_a_cs_tooth(design) -> float:
    """Deepest (mm, beyond r_aG) the FS tip corner runs into a CS tooth when the pair turns as rigid
    involute gears (GearPairMotion at a = m (Z_G - Z_R) / 2), over half a turn each way: a second route
    to the trochoid limit, by simulation."""
    from strainwave.drive.kinematics import GearPairMotion, to_cs
    d, a0 = design.drive, design.rack.pressure_angle
    z1, z2 = d.flexspline_teeth, d.circular_spline_teeth

    def inv(a):
        return np.tan(a) - a
    half_thickness = math.pi / (2 * z1) + inv(a0) - inv(math.acos(d.fs_pitch_radius * math.cos(a0) / d.fs_tip_radius))
    corner = np.array([d.fs_tip_radius * math.sin(half_thickness), d.fs_tip_radius * math.cos(half_thickness)])
    phi = np.linspace(-math.pi, math.pi, 400001)
    p = to_cs(np.broadcast_to(corner, (phi.size, 2)), GearPairMotion(d.nominal_deformation, z1 / z2).state(phi))
    R, theta = np.hypot(p[:, 0], p[:, 1]), np.arctan2(p[:, 0], p[:, 1])
    pitch = 2 * math.pi / z2
    from_space_axis = np.abs((theta + pitch / 2) % pitch - pitch / 2)
    rb2 = d.cs_pitch_radius * math.cos(a0)
    space_half_width = math.pi / (2 * z2) + inv(a0) - inv(np.arccos(np.minimum(1.0, rb2 / R)))
    inside = (R > d.cs_tip_radius) & (from_space_axis > space_half_width)
    return float(np.where(inside, R - d.cs_tip_radius, 0.0).max())


def test_rigid_trochoid_limit_is_where_the_rigid_pairs_tip_corner_first_enters_a_cs_tooth():
    # KHK's trochoid margin changes sign at the working depth where a simulated rigid pair's FS tip
    # corner starts to cut into the CS teeth: h_n 0.1813557 mm by the formula, 0.1813571 mm by
    # bisecting the simulation (the paper's drive at 20 deg); 0.1 um of h_n either side decides.
    from strainwave.geometry.brent import brent_root

    def margin(h_n):
        return rigid_limit_margins(involute(working_depth=h_n))["rigid_trochoid_interference_margin"]
    limit = brent_root(margin, 0.1, 0.3, xtol=1e-9)
    assert 0.15 < limit < 0.22
    assert _tip_corner_enters_a_cs_tooth(involute(working_depth=limit - 1e-4)) == 0.0
    assert _tip_corner_enters_a_cs_tooth(involute(working_depth=limit + 1e-4)) > 0.0
