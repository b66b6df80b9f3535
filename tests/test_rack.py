"""The basic rack (Fig. 1): tangency, rounds, derived values and the errors a user can act on."""

import math

import numpy as np
import pytest

from strainwave.errors import DesignError
from strainwave.geometry.rack import DoubleArcRackParams, StraightRackParams, build_rack

PAPER = dict(module=0.36, pressure_angle=math.radians(16.5), addendum=0.3675, dedendum=0.3925,
             convex_radius=0.5426, concave_radius=0.5555, convex_center_shift=0.0747,
             concave_center_shift=0.0470, convex_center_offset=0.2610, concave_center_offset=0.8482,
             tip_fillet_radius=0.153, root_fillet_radius=0.153)


def ends(seg):
    u = np.array([seg.u_start, seg.u_end])
    return seg.point(u), seg.normal(u)


def test_profile_is_tangent_continuous_and_spans_the_tooth():
    rack = build_rack(DoubleArcRackParams(**PAPER))
    names = [s.name for s in rack.segments]
    assert names[1:6] == ["tip round", "convex arc", "flank line", "concave arc", "root round"]
    for a, b in zip(rack.segments, rack.segments[1:]):
        pa, na = ends(a)
        pb, nb = ends(b)
        assert np.allclose(pa[1], pb[0], atol=1e-12), (a.name, b.name)
        assert np.allclose(na[1], nb[0], atol=1e-9), (a.name, b.name)
    first, _ = ends(rack.segments[0])
    last, _ = ends(rack.segments[-1])
    assert first[0] == pytest.approx([0.0, 0.3675], abs=1e-12)              # tooth axis, tip line
    assert last[1] == pytest.approx([math.pi * 0.36 / 2, -0.3925], abs=1e-12)  # space axis, root line


def test_flank_line_passes_the_pitch_point_at_the_pressure_angle():
    rack = build_rack(DoubleArcRackParams(**PAPER))
    line = rack.segment("flank line")
    p, n = ends(line)
    # Distance of the pitch point (S_a/2, 0) from the line, and the normal's angle to the X axis.
    pitch = np.array([math.pi * 0.36 / 4, 0.0])
    assert abs(np.dot(pitch - p[0], n[0])) < 1e-14
    assert math.atan2(n[0][1], n[0][0]) == pytest.approx(math.radians(16.5), abs=1e-14)


def test_derived_values_of_the_example():
    d = build_rack(DoubleArcRackParams(**PAPER)).derived
    # Tangency: l_a = (rho_a - e_a sin a0)/cos a0 - S_a/2 and l_f likewise (docs/readings.md, "The rack").
    assert d["convex_center_offset_exact_mm"] == pytest.approx(0.261034, abs=1e-6)
    assert d["concave_center_offset_exact_mm"] == pytest.approx(0.848179, abs=1e-6)
    assert d["tip_full_round_mm"] == pytest.approx(0.153065, abs=1e-6)
    assert d["root_full_round_mm"] == pytest.approx(0.153038, abs=1e-6)
    assert d["arc_span_height_mm"] == pytest.approx(0.676, abs=5e-4)


def test_full_round_is_centred_on_the_axis():
    rack = build_rack(DoubleArcRackParams(**{**PAPER, "tip_fillet_radius": None, "root_fillet_radius": None}))
    assert rack.segments[0].name == "tip round"
    assert rack.segment("tip round").center[0] == pytest.approx(0.0, abs=1e-12)
    assert rack.segment("root round").center[0] == pytest.approx(math.pi * 0.36 / 2, abs=1e-12)


@pytest.mark.parametrize("change, key", [
    ({"convex_center_offset": 0.27}, "rack.convex_center_offset"),
    ({"concave_center_offset": 0.80}, "rack.concave_center_offset"),
    ({"tip_fillet_radius": 0.16}, "rack.tip_fillet_radius"),
    ({"root_fillet_radius": 0.2}, "rack.root_fillet_radius"),
    ({"convex_radius": -0.5}, "rack.convex_radius"),
    ({"concave_radius": 0.0}, "rack.concave_radius"),
    ({"pressure_angle": math.radians(60)}, "rack.pressure_angle_deg"),
    ({"convex_center_shift": -0.3, "convex_center_offset": None}, "rack.convex_center_shift"),
])
def test_impossible_racks_name_the_parameter(change, key):
    with pytest.raises(DesignError) as err:
        build_rack(DoubleArcRackParams(**{**PAPER, **change}))
    assert err.value.key == key


@pytest.mark.parametrize("typed, rule", [
    (0.288, "must lie between 1 and 45 deg, got 0.288; angles are given in degrees (0.288 rad would be 16.5 deg)"),
    # Read as radians 0.9 is 51.6 deg, no pressure angle either: no slip is suggested.
    (0.9, "must lie between 1 and 45 deg, got 0.9"),
    (60.0, "must lie between 1 and 45 deg, got 60"),
    (0.0, "must lie between 1 and 45 deg, got 0"),
])
def test_a_pressure_angle_that_looks_typed_in_radians_is_said_to(typed, rule):
    """The rack and the four-force ring share the wording of an angle typed in radians (radians_slip):
    said only below 1 deg, above 0, and where the value in radians would lie in the key's range."""
    with pytest.raises(DesignError) as err:
        build_rack(DoubleArcRackParams(**{**PAPER, "pressure_angle": math.radians(typed)}))
    assert err.value.rule == rule


def test_straight_rack_rounds_are_tangent():
    rack = build_rack(StraightRackParams(1.0, math.radians(20), 1.0, 1.25, 0.2, 0.3))
    for a, b in zip(rack.segments, rack.segments[1:]):
        pa, na = ends(a)
        pb, nb = ends(b)
        assert np.allclose(pa[1], pb[0], atol=1e-12) and np.allclose(na[1], nb[0], atol=1e-12)


@pytest.mark.parametrize("addendum, dedendum, key, limit", [
    # m = 1, a_0 = 20 deg: a tooth's flanks meet at h_a = (pi/4) / tan a_0 = 2.1579 mm, a space's at
    # h_f = (pi/4) / tan a_0 too (S_a = t/2). Beyond, the full round went negative and the message
    # named a round the user never set ("-0.116 mm is larger than the full round -0.116 mm").
    (1.0, 2.5, "rack.dedendum", "2.15786"), (2.5, 1.25, "rack.addendum", "2.15786")])
def test_straight_rack_pointed_tooth_or_space_names_the_height(addendum, dedendum, key, limit):
    with pytest.raises(DesignError) as err:
        build_rack(StraightRackParams(1.0, math.radians(20), addendum, dedendum))
    assert err.value.key == key and f"must stay below {limit} mm at a_0 = 20 deg" in str(err.value)


def test_straight_rack_builds_just_below_the_pointed_height():
    # The limit is where the flanks meet: (pi/4) / tan a_0 = 2.15786 mm (m = 1, a_0 = 20 deg): 1 um
    # below it the rack builds, 1 um above it is refused naming the height.
    limit = math.pi / 4 / math.tan(math.radians(20))
    for addendum, dedendum in ((limit - 1e-3, 1.25), (1.0, limit - 1e-3)):
        build_rack(StraightRackParams(1.0, math.radians(20), addendum, dedendum))
    for addendum, dedendum, key in ((limit + 1e-3, 1.25, "rack.addendum"), (1.0, limit + 1e-3, "rack.dedendum")):
        with pytest.raises(DesignError) as err:
            build_rack(StraightRackParams(1.0, math.radians(20), addendum, dedendum))
        assert err.value.key == key
