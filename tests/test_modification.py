"""[modification] in the design itself: every figure, check and export uses the modified pair."""

import csv
import math
from dataclasses import replace

import numpy as np
import pytest

from strainwave.asbuilt.analysis import run_turn
from strainwave.asbuilt.modify import modified_pair
from strainwave.design.files import paper_example
from strainwave.design.pipeline import evaluate
from strainwave.design.results import evaluation_dict
from strainwave.outputs.exports_csv import cs_points, fs_points, write_profiles


@pytest.fixture(scope="module")
def ideal():
    d = paper_example()
    return d, evaluate(d, sensitivity=False)


def _modified(d, **mod):
    d2 = replace(d, modification=replace(d.modification, **mod))
    return d2, evaluate(d2, sensitivity=False)


def _polar(rows, name):
    p = np.concatenate([p for p, _, n in rows if n == name])
    return np.hypot(p[:, 0], p[:, 1]), np.arctan2(p[:, 0], p[:, 1])


def test_zero_modification_reproduces_the_ideal_figures_bit_for_bit(ideal):
    d, ev = ideal
    d2, ev2 = _modified(d, root_clearance=0.0, cs_thickness_allowance=0.0)
    assert ev2.ideal is None and ev2.wall is not None
    assert evaluation_dict(ev2) == evaluation_dict(ev)


def test_root_clearance_moves_the_cs_root_and_the_exported_cs(ideal, tmp_path):
    d, ev = ideal
    c = 0.01
    d2, ev2 = _modified(d, root_clearance=c)
    f, f0 = ev2.figures, ev.figures
    assert f["cs_root_radius_mm"] - f0["cs_root_radius_mm"] == pytest.approx(c, abs=1e-12)
    # The ideal CS root on the major axis is the FS tip at r_aR + w_0: the clearance there is c exactly.
    assert f["modification"]["root_clearance_um"] == pytest.approx(10.0, abs=1e-8)
    # The exported CS (CSV rows of one space): its deepest point c deeper, the flank below the ramp kept.
    rows, rows0 = cs_points(ev2), cs_points(ev)
    deepest = max(np.hypot(p[:, 0], p[:, 1]).max() for p, _, _ in rows)
    deepest0 = max(np.hypot(p[:, 0], p[:, 1]).max() for p, _, _ in rows0)
    assert deepest - deepest0 == pytest.approx(c, abs=1e-9)
    theta = np.linspace(0.0, ev.cs_tip_theta, 300)
    low = ev.wall.radius(theta) < f0["cs_root_radius_mm"] - 0.06 * d.drive.module - c
    assert np.count_nonzero(low) > 100
    assert np.max(np.abs(ev2.wall.radius(theta[low]) - ev.wall.radius(theta[low]))) < 1e-9
    # The file written by `export --format csv`-style profiles carries the same root.
    write_profiles(ev2, tmp_path)
    with (tmp_path / "cs.csv").open() as fh:
        pts = np.array([[float(r["x_mm"]), float(r["y_mm"])] for r in csv.DictReader(l for l in fh if l[0] != "#")])
    assert np.hypot(pts[:, 0], pts[:, 1]).max() == pytest.approx(deepest, abs=2e-9)
    # Clearances judge the modified pair: the FS tip no longer reaches the CS root near the major axis.
    assert f["min_clearance_mm"] >= f0["min_clearance_mm"] - 1e-6


@pytest.mark.parametrize("which", ["cs_thickness_allowance", "fs_thickness_allowance"])
def test_thickness_allowance_turns_the_flank_and_gives_play_t_over_r(ideal, which):
    d, ev = ideal
    t = 0.004
    d2, ev2 = _modified(d, **{which: t})
    dr = d.drive
    if which.startswith("cs"):
        # Every wall point turned by t / (2 r_G) away from the space axis, radius kept.
        theta = np.linspace(0.05, 0.95, 50) * ev.cs_tip_theta
        eps = t / (2 * dr.cs_pitch_radius)
        assert np.max(np.abs(ev2.wall.radius(theta + eps) - ev.wall.radius(theta))) < 1e-12
        assert ev2.cs_tip_theta - ev.cs_tip_theta == pytest.approx(eps, abs=1e-15)
    else:
        # The exported FS flank: each point turned by t / (2 r2) about the FS centre, radius kept.
        eps = t / (2 * dr.fs_pitch_radius)
        for name in ("FS involute", "FS addendum"):
            R0, a0 = _polar(fs_points(ev.fs), name)
            R1, a1 = _polar(fs_points(ev2.fs), name)
            right0, right1 = a0 > 0, a1 > 0
            assert np.max(np.abs(R1[right1] - R0[right0])) < 1e-12
            assert np.max(np.abs(a1[right1] - (a0[right0] - eps))) < 1e-12
        assert ev2.figures["fs_tip_thickness_mm"] == pytest.approx(
            ev.figures["fs_tip_thickness_mm"] - t * dr.fs_tip_radius / dr.fs_pitch_radius, abs=1e-12)
    play = ev2.figures["modification"]["angular_play_from_allowances_arcsec"]
    radius = dr.cs_pitch_radius if which.startswith("cs") else dr.fs_pitch_radius
    assert play == pytest.approx(math.degrees(t / radius) * 3600, rel=1e-12)
    # The as-built turn of the evaluated (not rebuilt) pair: backlash t / r on every tooth.
    turn = run_turn(d2, modified_pair(ev2), dr.max_radial_deformation, 1)
    tol = 0.01 if which.startswith("cs") else 0.002      # (t / r_G) / (1 - w / r) for the CS, docs/asbuilt.md
    assert turn.backlash.min() == pytest.approx(t / radius, rel=tol)
    assert turn.backlash.max() == pytest.approx(t / radius, rel=tol)


def test_tip_relief_turns_the_tip_along_the_tip_circle(ideal):
    d, ev = ideal
    relief, height = 0.005, 0.05
    d2, ev2 = _modified(d, tip_relief=relief, tip_relief_height=height)
    r, r_tip = d.drive.neutral_radius, ev.fs.tip_radius
    c0, c1 = np.array(ev.fs.corner) + [0, r], np.array(ev2.fs.corner) + [0, r]
    assert np.hypot(*c1) == pytest.approx(r_tip, abs=1e-12)       # the corner stays on the tip circle
    arc = r_tip * (math.atan2(c0[0], c0[1]) - math.atan2(c1[0], c1[1]))
    assert arc == pytest.approx(relief, abs=1e-12)
    # Below the relief zone the flank is untouched; the relief is parabolic in the radius above it.
    R0, a0 = _polar(fs_points(ev.fs), "FS involute")
    R1, a1 = _polar(fs_points(ev2.fs), "FS involute")
    right0, right1 = a0 > 0, a1 > 0
    x = np.clip((R0[right0] - (r_tip - height)) / height, 0, None)
    assert np.max(np.abs(R0[right0] * (a0[right0] - a1[right1]) - relief * x * x)) < 1e-12
    # Normals stay unit and out of the tooth; the summary's figures carry the relief.
    seg = ev2.fs.flank[-1]
    u = np.linspace(seg.u_start, seg.u_end, 9)
    n, tng = seg.normal(u), seg.tangent(u)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0) and np.allclose(np.einsum("ij,ij->i", n, tng), 0.0)
    h = 1e-6 * (seg.u_end - seg.u_start)
    fd = (seg.point(u[1:-1] + h) - seg.point(u[1:-1] - h))
    fd /= np.linalg.norm(fd, axis=1, keepdims=True)
    assert np.max(np.abs(fd - tng[1:-1])) < 1e-7                    # the exact tangent
    assert ev2.figures["modification"]["tip_relief_um"] == pytest.approx(5.0)


def test_the_tip_thickness_check_judges_the_thinned_tooth(ideal):
    d, ev = ideal
    d2, ev2 = _modified(d, fs_thickness_allowance=0.004)
    check = next(c for c in ev2.checks if c.id == "fs_tip_thickness")
    assert check.value == ev2.figures["fs_tip_thickness_mm"] < ev.figures["fs_tip_thickness_mm"]
