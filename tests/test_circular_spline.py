"""The CS wall: envelope-built against brute force, and which FS part forms which CS zone."""

import numpy as np

from strainwave.meshing.swept_boundary import swept_wall


def test_envelope_wall_agrees_with_brute_force_sweep(example):
    # The sweep places the exact FS outline at 7201 positions and polishes each ray's maximum by a
    # golden-section search on exact crossings; it never uses the envelope condition.
    theta = np.linspace(0.0, example.cs_tip_theta, 90)
    brute = swept_wall(example.fs, example.motion, theta)
    built = example.wall.radius(theta)
    # The issue asks for 1e-6 mm; the two agree to ~6e-9 mm at the default grids.
    assert np.max(np.abs(built - brute)) < 2e-8


def test_cs_composition_matches_the_paper(example):
    rows = example.composition
    r_g = example.design.drive.cs_pitch_radius
    # "the CS addendum and dedendum formed by the FS addendum, the middle by the FS involute"
    addendum = [r for r in rows if r["source"] == "FS addendum"]
    assert any(r["r_min_mm"] > r_g for r in addendum)      # CS dedendum zone (R > r_G)
    assert any(r["r_max_mm"] < r_g for r in addendum)      # CS addendum zone (R < r_G)
    middle = [r for r in rows if r["source"] == "FS involute"]
    assert middle and all(abs(0.5 * (r["r_min_mm"] + r["r_max_mm"]) - r_g) < 0.1 for r in middle)
    # Rows tile the CS tooth from its tip circle to its root without gaps.
    spans = sorted((r["r_min_mm"], r["r_max_mm"]) for r in rows)
    assert spans[0][0] <= example.design.drive.cs_tip_radius + 1e-3
    for (a0, a1), (b0, b1) in zip(spans, spans[1:]):
        assert b0 <= a1 + 1e-9


def test_cs_root_is_the_fs_tip_at_the_major_axis(example):
    d = example.design.drive
    # At phi = 0 the FS tip apex is at r + w_0 + (r_aR - r) from the centre.
    assert float(example.wall.radius(0.0)) == np.float64(d.max_radial_deformation + d.fs_tip_radius)
    # Slightly off the axis the tip land, tilted by the motion at phi < 0, reaches a few nanometres
    # deeper: the CS root is the wall's deepest point, not its value on the axis.
    deepest = example.figures["cs_root_radius_mm"]
    assert 0 <= deepest - float(example.wall.radius(0.0)) < 1e-5


def test_wall_is_continuous_on_the_cs_tooth(example):
    theta = np.linspace(0.0, example.cs_tip_theta, 20001)
    R = example.wall.radius(theta)
    assert np.max(np.abs(np.diff(R))) < 1e-4           # no steps: 2.6e-5 rad steps on a ~3 rad/mm slope
    assert example.wall.largest_jump < 1e-6
    assert not example.wall.overhang
    k = int(np.argmax(R))
    assert np.all(np.diff(R[k:]) <= 0)                    # from its deepest point the wall falls to the tip


def test_hermite_set_evaluates_each_member_exactly_as_the_member_does():
    # Conjugate contact evaluates every candidate curve in one call; the values must be the members'
    # own, bit for bit, at knots, between them and beyond the ends, and for a scalar call too.
    from strainwave.meshing.hermite import Hermite, HermiteSet
    rng = np.random.default_rng(3)
    members = []
    for n in (2, 3, 17):
        x = np.sort(rng.uniform(-1.0, 1.0, n))
        members.append(Hermite(x, rng.normal(size=n), rng.normal(size=n)))
    # Members sharing knots: a t on a shared knot must find each member's own interval.
    members.append(Hermite(members[2].x, rng.normal(size=17), rng.normal(size=17)))
    hs = HermiteSet(members)
    for g, h in enumerate(members):
        t = np.concatenate([h.x, rng.uniform(-1.5, 1.5, 50)])
        np.testing.assert_array_equal(hs(t, np.full(t.size, g)), h(t))
        np.testing.assert_array_equal(hs(t, np.full(t.size, g), 1), h(t, 1))
        np.testing.assert_array_equal(hs(t, np.full(t.size, g), 2), h(t, 2))
        assert all(h(float(v)) == h(np.array([v]))[0] for v in t)
    mixed = rng.integers(0, 4, 40)
    t = rng.uniform(-1.2, 1.2, 40)
    np.testing.assert_array_equal(hs(t, mixed), [members[g](np.array([v]))[0] for g, v in zip(mixed, t)])
