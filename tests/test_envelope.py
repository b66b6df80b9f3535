"""The envelope solver against closed forms: involute gear pairs."""

import math

import numpy as np
import pytest

from strainwave.meshing.envelope import envelope
from strainwave.geometry.generation import generate_fs
from strainwave.drive.kinematics import GearPairMotion
from strainwave.geometry.rack import StraightRackParams, build_rack


def involute(a):
    return np.tan(a) - a


@pytest.mark.parametrize("z1, z2", [(30, 32), (40, 100), (259, 262)])
def test_involute_moved_as_an_internal_pair_envelopes_the_internal_involute(z1, z2):
    m, a0 = 1.0, math.radians(20)
    rack = build_rack(StraightRackParams(m, a0, 0.9, 1.25, 0.2, 0.3))
    r1, r2 = m * z1 / 2, m * z2 / 2
    pinion = generate_fs(rack, z1, 0.0, r1 + 0.9)      # tooth frame = pinion frame (centre at origin)
    seg = pinion.part("FS involute")
    motion = GearPairMotion(center_distance=r2 - r1, ratio=z1 / z2)
    phi = np.linspace(-0.6, 0.6, 2401) * 30 / z1
    branches = envelope(seg, motion, phi, 120)
    # The conjugate branch passes the pitch point at phi = 0; an internal pair has a second solution of
    # the envelope condition as well (the secondary envelope), which is not the mating flank.
    branches = [b for b in branches if np.min(np.abs(b.phi)) < 1e-9 or np.any(np.diff(np.sign(b.phi)) != 0)]
    assert len(branches) == 1
    pts = np.concatenate([b.point for b in branches])
    R = np.hypot(pts[:, 0], pts[:, 1])
    th = np.arctan2(pts[:, 0], pts[:, 1])
    # Internal involute of base radius r2 cos a0, space half-width pi m / 4 on the pitch circle. The
    # internal gear's space has the shape of an external tooth (it narrows outwards):
    # theta(R) = (pi m / 4) / r2 + inv(a0) - inv(alpha_R).
    alpha = np.arccos(r2 * math.cos(a0) / R)
    expected = (math.pi * m / 4) / r2 + involute(a0) - involute(alpha)
    assert np.max(np.abs(R * (th - expected))) < 1e-9
    # The envelope normals are the involute's too (at alpha_R to the radius vector).
    nrm = np.concatenate([b.normal for b in branches])
    cos_r = np.einsum("ij,ij->i", nrm, pts / R[:, None])
    assert np.max(np.abs(np.abs(cos_r) - np.sin(alpha))) < 1e-9
    # The flank the pinion's involute spans is covered: from near its base to the pinion tip.
    assert R.max() - R.min() > 1.0


def test_external_pair_envelopes_the_mating_involute():
    m, a0, z1, z2 = 1.0, math.radians(20), 20, 35
    rack = build_rack(StraightRackParams(m, a0, 1.0, 1.25, 0.2, 0.3))
    r1, r2 = m * z1 / 2, m * z2 / 2
    seg = generate_fs(rack, z1, 0.0, r1 + 1.0).part("FS involute")
    motion = GearPairMotion(center_distance=r1 + r2, ratio=z1 / z2, external=True)
    branches = envelope(seg, motion, np.linspace(-0.5, 0.5, 2001), 120)
    branches = [b for b in branches if np.min(np.abs(b.phi)) < 1e-9 or np.any(np.diff(np.sign(b.phi)) != 0)]
    assert len(branches) == 1
    pts = np.concatenate([b.point for b in branches])
    # In the gear's frame the pinion sits at -y: the mating tooth space opens towards -y.
    R = np.hypot(pts[:, 0], pts[:, 1])
    th = np.arctan2(pts[:, 0], -pts[:, 1])
    alpha = np.arccos(r2 * math.cos(a0) / R)
    # Space half-width on the gear's pitch circle is pi m / 4; it widens outwards for an external gear.
    expected = (math.pi * m / 4) / r2 - involute(a0) + involute(alpha)
    assert np.max(np.abs(R * (np.abs(th) - expected))) < 1e-9


def test_batched_envelopes_equal_the_envelopes_solved_one_by_one():
    # The evaluation solves every segment, and the four gap-sensitivity runs, in one batch: mixed
    # segments and motions (one segment under two motions, two segments under one) must give exactly
    # the branches each job gives alone.
    from strainwave.meshing.envelope import envelope_batch
    m, a0 = 1.0, math.radians(20)
    rack = build_rack(StraightRackParams(m, a0, 0.9, 1.25, 0.2, 0.3))
    tooth = generate_fs(rack, 30, 0.0, 15.9)
    segs = [tooth.part("FS involute"), tooth.flank[0]]
    motions = [GearPairMotion(center_distance=1.0, ratio=30 / 32), GearPairMotion(center_distance=1.0005, ratio=30 / 32)]
    phi = np.linspace(-0.6, 0.6, 801)
    jobs = [(segs[0], motions[0], 60), (segs[0], motions[1], 60), (segs[1], motions[0], 40)]
    batched = envelope_batch(jobs, phi, 0.1)
    assert sum(len(b) for b in batched) >= 3
    for job, got in zip(jobs, batched):
        alone = envelope(job[0], job[1], phi, job[2], 0.1)
        assert len(got) == len(alone)
        for a, b in zip(got, alone):
            assert a.source == b.source
            for field in ("u", "phi", "point", "tangent", "normal"):
                np.testing.assert_array_equal(getattr(a, field), getattr(b, field))


def test_zero_lines_traced_in_windows_equal_contourpys_on_the_whole_grid():
    # Lines, their order, direction and every vertex must be those of contourpy on the full grid:
    # separate loops (several windows, masked cuts), saddles, exact zeros at nodes, lines on the edges.
    import contourpy
    from strainwave.meshing.envelope import _zero_lines

    rng = np.random.default_rng(3)
    lines = 0
    for trial in range(120):
        rows, cols = int(rng.integers(2, 30)), int(rng.integers(2, 260))
        u, p = np.linspace(0, 1, rows)[:, None], np.linspace(-1, 1, cols)[None, :]
        kind = trial % 4
        if kind == 0:
            g = np.sin(rng.uniform(1, 30) * p + rng.uniform(0, 6)) * np.cos(rng.uniform(1, 10) * u) - rng.uniform(-.5, .5)
        elif kind == 1:
            g = np.prod([(p - c) ** 2 + (u - d) ** 2 - rng.uniform(0, 0.05) for c, d in ((0.8, 0.5), (-0.7, 0.3), (0.1, 0.6))],
                        axis=0)
        elif kind == 2:
            g = np.round(np.sin(7 * p) * np.cos(5 * u) * 4) / 4
        else:
            g = np.sin(40 * p * (1 + u)) * np.exp(-((p - 0.5) * 5) ** 2) - 0.05
        g = np.ascontiguousarray(g * np.ones((rows, cols)))
        whole = contourpy.contour_generator(np.arange(cols, dtype=float), np.arange(rows, dtype=float), g,
                                            name="serial", line_type="Separate").lines(0.0)
        windowed = _zero_lines(g, float(np.max(np.abs(g))))
        assert len(windowed) == len(whole)
        assert all(np.array_equal(a, b) for a, b in zip(windowed, whole))
        lines += len(whole)
    assert lines > 500
