"""The clearance extremes are solved over the FS outline (meshing/contact.outline_clearance), checked
against a brute-force route: every FS curve sampled 20,000 times, each point's clearance to the CS
solid, and again 20,000 times across the two steps around its best (the clearance can jump where
the nearest CS feature changes: at -30 deg the FS dedendum's smallest clearance sits on such a jump,
which one pass of samples misses by 0.2 um), the smallest taken."""

import math
from dataclasses import replace

import numpy as np
import pytest

from strainwave.design.files import paper_example
from strainwave.design.pipeline import Accuracy, evaluate
from strainwave.drive.kinematics import MotionState, to_cs
from strainwave.meshing.contact import clearance, outline_clearance, solid_clearance

EV = evaluate(paper_example(), sensitivity=False)
HALF_PITCH = math.pi / EV.design.drive.circular_spline_teeth


def brute_force(phi: np.ndarray) -> np.ndarray:
    s, st = EV.samples, EV.motion.state(phi)
    out = np.full(phi.shape, np.inf)
    for j, seg in enumerate(s.segments):
        end = seg.u_end if j < len(s.segments) - 1 else s.u[s.part == j][-1]
        u = np.linspace(seg.u_start, end, 20_001)
        for i in range(phi.size):
            one = MotionState(st.turn[i], st.turn_rate[i], st.origin[i], st.origin_rate[i])
            c = solid_clearance(EV.wall, EV.cs_tip_theta, HALF_PITCH, to_cs(seg.point(u), one))
            k = int(np.argmin(c))
            fine = np.linspace(u[max(k - 1, 0)], u[min(k + 1, u.size - 1)], 20_001)
            c2 = solid_clearance(EV.wall, EV.cs_tip_theta, HALF_PITCH, to_cs(seg.point(fine), one))
            out[i] = min(out[i], c.min(), c2.min())
    return out


def test_outline_clearance_matches_brute_force_and_never_exceeds_the_samples():
    # Near the major axis, far from contact, flank contact, the tip corner's stretch, the left flank.
    phi = np.radians([5.0, 20.0, 40.0, 57.6, 62.0, -30.0, -57.6])
    exact = outline_clearance(EV.samples, EV.motion, EV.wall, phi, EV.cs_tip_theta, HALF_PITCH)
    sampled = clearance(EV.samples, EV.motion, EV.wall, phi, EV.cs_tip_theta, HALF_PITCH)
    brute = brute_force(phi)
    # Near contact (within 3 um) the clearance is smooth along the outline: both agree to 1e-12 mm.
    near = np.abs(brute) < 3e-3
    assert near.sum() == 5 and np.all(np.abs(exact - brute)[near] <= 1e-12)
    # Far from contact, at a jump of the clearance (-30 deg), the zoom ends within 5 nm of it.
    assert np.all(np.abs(exact - brute)[~near] <= 5e-9)
    gap = solid_clearance(EV.wall, EV.cs_tip_theta, HALF_PITCH,
                          to_cs(EV.samples.points[None], EV.motion.state(phi).per_point())).min(axis=1)
    assert np.all(exact <= gap)
    # At 20 deg the sharpened samples read 0.62 nm high; at -30 deg the samples 0.41 um high.
    assert sampled.clearance[1] - exact[1] == pytest.approx(6.2e-7, abs=0.3e-7)
    assert gap[5] - exact[5] == pytest.approx(4.13e-4, abs=0.03e-4)


def test_clearance_extremes_do_not_move_with_the_outline_spacing():
    # Halving the FS sample spacing (4 um -> 2 um) moved the largest clearance while meshing by 0.22 nm
    # and the smallest clearance by 0.24 nm before the extremes were solved over the outline.
    fine = evaluate(paper_example(), replace(Accuracy(), contact_spacing=0.002), sensitivity=False).figures
    f = EV.figures
    assert f["max_clearance_in_meshing_zone_mm"] == pytest.approx(fine["max_clearance_in_meshing_zone_mm"], abs=1e-11)
    assert f["min_clearance_mm"] == pytest.approx(fine["min_clearance_mm"], abs=1e-11)
    assert abs(f["min_clearance_mm"]) <= 1e-10          # the CS is the FS's envelope: contact at zero


@pytest.mark.parametrize("example", [None, "paper-90-cosine.toml", "liu-2025-common-tangent.toml"])
def test_the_tooth_searches_only_the_flank_that_can_be_the_smaller_and_finds_the_same(example):
    # tooth_outline_clearance leaves the flank whose best sample is 4 spacings above the other's
    # unsearched: the smaller of the two, which is the tooth's, is the same to the last bit.
    from strainwave.design.files import load_design
    from strainwave.meshing.contact import tooth_outline_clearance
    ev = EV if example is None else evaluate(load_design(f"examples/{example}"), sensitivity=False)
    half = math.pi / ev.design.drive.circular_spline_teeth
    phi = np.radians(np.linspace(0.3, 89.7, 41))
    both = outline_clearance(ev.samples, ev.motion, ev.wall, np.concatenate([phi, -phi]), ev.cs_tip_theta, half)
    tooth = tooth_outline_clearance(ev.samples, ev.motion, ev.wall, ev.cs_tip_theta, half, phi)
    assert np.array_equal(tooth, np.minimum(both[: phi.size], both[phi.size:]))
    if example is None:
        # On the example the flanks are far apart at most phi (the left flank leaves the CS flank it
        # meets at +phi), so most searches are left out.
        assert np.mean(np.abs(both[: phi.size] - both[phi.size:]) > 0.03) > 0.5


def _clearance_at_reported_angles(ev):
    from strainwave.meshing.contact import tooth_outline_clearance
    f, half = ev.figures, math.pi / ev.design.drive.circular_spline_teeth
    phi = np.radians([f["min_clearance_phi_deg"], f["max_clearance_in_meshing_zone_phi_deg"]])
    return tooth_outline_clearance(ev.samples, ev.motion, ev.wall, ev.cs_tip_theta, half, phi)


@pytest.mark.parametrize("example", [None, "paper-90-cosine.toml", "liu-2025-common-tangent.toml",
                                     "paper-90-s-tooth.toml"])
def test_the_reported_angles_reach_the_extremes(example):
    # min_clearance_phi_deg is an angle at which the smallest clearance is reached (docs/figures.md):
    # the exact clearance there is the extreme to within 1e-9 mm, whatever grid found it. On a
    # contact design the clearance is flat over the contact zone, so the angle itself may move.
    from strainwave.design.files import load_design
    design = paper_example() if example is None else load_design(f"examples/{example}")
    runs = [evaluate(design, sensitivity=False)]
    if example is None:
        runs += [evaluate(design, Accuracy().shifted(0.37), sensitivity=False),
                 evaluate(design, replace(Accuracy(), contact_phi_step_deg=0.25), sensitivity=False)]
    for ev in runs:
        f = ev.figures
        at_min, at_max = _clearance_at_reported_angles(ev)
        assert abs(at_min - f["min_clearance_mm"]) <= 1e-9
        assert abs(at_max - f["max_clearance_in_meshing_zone_mm"]) <= 1e-9
        assert f["min_clearance_mm"] <= at_min + 1e-15     # the extreme is the smallest value found
    if example is None:
        # The value is the extreme, not the grid's: the three grids agree on it to 1e-11 mm.
        values = [ev.figures["min_clearance_mm"] for ev in runs]
        assert max(values) - min(values) <= 1e-11
