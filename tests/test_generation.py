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


def test_segment_set_evaluates_every_member_bit_for_bit():
    # The solvers evaluate points of many segments in one call; the values must be each member's own:
    # rolled rack arcs and lines (one FS and two FS with different radii in one set), plain arcs, an
    # S-curve rack, a spline-fitted FS and a modified (thinned) flank, members mixed in any order.
    from pathlib import Path

    from strainwave.design.files import load_design
    from strainwave.design.pipeline import build_tooth
    from strainwave.geometry.modification import modified_fs
    from strainwave.geometry.segment_set import SegmentSet

    root = Path(__file__).resolve().parents[1] / "examples"
    members = []
    for name in ("paper-90.toml", "paper-90-s-tooth.toml", "liu-2025-imported-fs.toml", "paper-90-involute.toml"):
        fs = build_tooth(load_design(root / name)).fs
        members += list(fs.segments)
    example = build_tooth(load_design(root / "paper-90.toml")).fs
    members += list(modified_fs(example, 2e-4, 0.003).segments)
    members += list(build_tooth(load_design(root / "paper-90.toml"), neutral_radius=45.05).fs.flank)
    rng = np.random.default_rng(5)
    for subset in (members, members[:6], [members[2]], members[-5:]):
        hs = SegmentSet(subset)
        member = rng.integers(0, len(subset), 400)
        t = rng.uniform(0.0, 1.0, member.size)
        u = np.array([subset[g].u_start + f * (subset[g].u_end - subset[g].u_start) for g, f in zip(member, t)])
        p, n = hs.point_normal(u, member)
        for g, seg in enumerate(subset):
            sel = member == g
            if sel.any():
                p_own, n_own = seg.point_normal(u[sel])
                np.testing.assert_array_equal(p[sel], p_own)
                np.testing.assert_array_equal(n[sel], n_own)


def test_a_pointed_s_tooth_names_a_key_of_its_own_family():
    """The double-arc rack's e_f thins the FS tip; the S-tooth rack has no e_f, so its pointed tooth
    names the working depth that sets the tip circle (it named rack.concave_center_shift, a key an
    S-tooth file cannot have)."""
    import tomllib
    from pathlib import Path
    from strainwave.design.files import design_from_dict
    from strainwave.design.pipeline import build_tooth
    from strainwave.errors import DesignError
    examples = Path(__file__).resolve().parents[1] / "examples"
    data = tomllib.loads((examples / "paper-90-s-tooth.toml").read_text())
    data["rack"]["shape_factor"] = 5.0
    with pytest.raises(DesignError) as err:
        build_tooth(design_from_dict(data))
    assert err.value.key == "drive.working_depth"
    assert "pointed below its tip circle r_aR = 47.088 mm" in str(err.value)
