"""FS generation by the normal-line method (Eq. 1): closed forms and the example's tip thickness."""

import math

import numpy as np
import pytest

from strainwave.geometry.generation import generate_fs
from strainwave.geometry.rack import StraightRackParams, build_rack


def involute(a):
    return math.tan(a) - a


def test_straight_rack_generates_an_involute():
    m, z, a0 = 1.0, 30, math.radians(20)
    rack = build_rack(StraightRackParams(m, a0, 1.0, 1.25, 0.2, 0.3))
    r2 = m * z / 2
    fs = generate_fs(rack, z, 0.0, r2 + 1.0)
    seg = fs.part("FS involute")
    u = np.linspace(seg.u_start, seg.u_end, 2001)
    p = seg.point(u)
    radius = np.hypot(p[:, 0], p[:, 1])
    angle = np.arctan2(p[:, 0], p[:, 1])           # from the tooth axis towards the right flank
    rb = r2 * math.cos(a0)
    alpha = np.arccos(rb / radius)
    # Half-thickness angle of an unshifted involute tooth: psi(R) = (pi m / 4)/r2 + inv(a0) - inv(alpha_R).
    expected = (math.pi * m / 4) / r2 + involute(a0) - (np.tan(alpha) - alpha)
    assert np.max(np.abs(radius * (angle - expected))) < 1e-9
    # And the normal is the involute's: it makes the angle alpha_R with the radius vector.
    n = seg.normal(u)
    cos_to_radius = np.einsum("ij,ij->i", n, p / radius[:, None])
    assert np.max(np.abs(cos_to_radius - np.sin(alpha))) < 1e-9


def test_example_tip_thickness(example):
    # Paper: "the FS addendum tooth thickness was 0.3205 mm" (arc thickness on r_aR = r2 + h_n/2).
    assert example.fs.tip_thickness == pytest.approx(0.3205, abs=1e-4)
    assert example.fs.tip_radius == pytest.approx(0.36 * 260 / 2 + 0.576 / 2, abs=1e-12)
    assert [s.name for s in example.fs.flank][-4:] == ["FS root fillet", "FS dedendum", "FS involute", "FS addendum"]
    assert example.fs.undercut == ()


def test_generated_segments_are_tangent_continuous(example):
    flank = example.fs.flank
    for a, b in zip(flank, flank[1:]):
        pa, na = a.point_normal(np.array([a.u_end]))
        pb, nb = b.point_normal(np.array([b.u_start]))
        assert np.allclose(pa, pb, atol=1e-12) and np.allclose(na, nb, atol=1e-9)


def test_undercut_is_detected():
    # A deep straight rack on 8 teeth undercuts the flank (no profile shift).
    rack = build_rack(StraightRackParams(1.0, math.radians(14.5), 1.0, 1.5, 0.35, 0.2))
    fs = generate_fs(rack, 8, 0.0, 4.0 + 0.9)
    assert "FS root fillet" in fs.undercut or "FS involute" in fs.undercut
