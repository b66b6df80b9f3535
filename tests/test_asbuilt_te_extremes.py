"""The transmission error's extremes refined between the generator's samples (asbuilt.extremes)."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from strainwave.asbuilt.analysis import _gear, _pressure_angle, run_turn
from strainwave.asbuilt.extremes import _curve, extremes
from strainwave.asbuilt.modify import modified_pair
from strainwave.design.files import load_design
from strainwave.design.pipeline import evaluate

ARCSEC = math.degrees(1.0) * 3600
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90-as-built.toml"


def _drive(**errors):
    d = load_design(EXAMPLE)          # its 10 um root clearance kept, its errors replaced
    d = replace(d, errors=replace(d.errors, cam_amplitude=0.0, cs_runout=0.0, **errors))
    pair = modified_pair(replace(evaluate(d, sensitivity=False), design=d))
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    return d, pair, w0, _gear(d, pair, w0)


@pytest.fixture(scope="module")
def wg_runout():
    """5 um of WG runout alone: a TE that is smooth at its extremes (a peak where the first contact
    passes from one tooth to the next, a smooth valley)."""
    d, pair, w0, gear = _drive(wg_runout=0.005)
    out = {}
    for steps in (2, 4, 8):
        turn = run_turn(d, pair, w0, steps)
        out[steps] = (turn, extremes(gear, d.drive, d.errors, _pressure_angle(d, pair), turn, False))
    return d, pair, gear, out


def test_refined_te_pp_does_not_move_with_the_step_count(wg_runout):
    """The sampled p-p read 0.1890 / 0.1890 / 0.3286 arcsec at 2 / 4 / 8 steps; refined between the
    samples it is 0.51786 / 0.51782 / 0.51796 (the zoom's bracket at 2 steps is twice as wide)."""
    _, _, _, out = wg_runout
    pp = {steps: (top.value - bottom.value) * ARCSEC for steps, (_, (top, bottom)) in out.items()}
    sampled = {steps: float(np.ptp(turn.drive)) * ARCSEC for steps, (turn, _) in out.items()}
    assert max(pp.values()) - min(pp.values()) < 0.001
    assert max(sampled.values()) - min(sampled.values()) > 0.1        # what the figure was
    for steps, (turn, (top, bottom)) in out.items():
        assert top.refined and bottom.refined
        assert top.value >= turn.drive.max() and bottom.value <= turn.drive.min()


def test_refined_te_peak_is_the_peak_of_a_dense_scan(wg_runout):
    """Brute force: TE+ on 201 generator angles across the refined peak's bracket at 4 steps, over every
    tooth within 2 um of closing first at its samples (not only the solver's candidates), peaks
    within the scan's resolution (spacing times the TE's slope there, under 0.003 arcsec) of the
    refined value, never above it."""
    d, pair, gear, out = wg_runout
    turn, (top, _) = out[4]
    h = 2 * math.pi / turn.psi.size
    k = int(np.argmin(np.abs(turn.psi - top.psi)))
    rows = np.mod(k + np.arange(-2, 3), turn.psi.size)
    near = (turn.plus[rows] - turn.drive[rows, None]) * turn.lever_plus[rows] <= 0.002
    teeth = np.nonzero(near.any(axis=0))[0]
    psi = np.linspace(top.psi - h, top.psi + h, 201)
    scan = _curve(gear, d.drive, d.errors, _pressure_angle(d, pair), False, psi[None, :], teeth[None, :])[0]
    assert teeth.size > 6
    assert scan.max() <= top.value + 1e-12
    assert (top.value - scan.max()) * ARCSEC < 0.003


def test_an_extreme_on_a_jump_of_the_te_is_said_not_to_be_refined():
    """On the as-built example the smallest TE+ lies where a tooth's closing jumps (TE+ drops by 1.16
    arcsec between two angles 0.03 deg apart next to WG 68.5 deg): there the sampled extreme stands,
    and the extreme says where it could not be refined. Since the ring offset follows each flank's
    candidate contacts (asbuilt/offsets.py), its largest TE+ lies on a jump too (a tooth at phi 62 deg
    entering the mesh below the closings of the teeth at the major axis, next to WG 168.7 deg); with
    one contact a flank it was refined."""
    d = load_design(EXAMPLE)
    pair = modified_pair(evaluate(d, sensitivity=False))
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    gear = _gear(d, pair, w0)
    turn = run_turn(d, pair, w0, 4)
    top, bottom = extremes(gear, d.drive, d.errors, _pressure_angle(d, pair), turn, False)
    assert not top.refined and not bottom.refined
    assert math.degrees(top.jump_psi) == pytest.approx(168.66, abs=0.01)
    assert bottom.value == turn.drive.min()
    k = int(np.argmin(np.abs(turn.psi - bottom.jump_psi)))
    h = 2 * math.pi / turn.psi.size
    teeth = np.nonzero(((turn.plus[k - 1:k + 2] - turn.drive[k - 1:k + 2, None]) <= 5e-6).any(axis=0))[0]
    psi = np.linspace(turn.psi[k] - h, turn.psi[k] + h, 41)
    scan = _curve(gear, d.drive, d.errors, _pressure_angle(d, pair), False, psi[None, :], teeth[None, :])[0]
    assert np.max(np.abs(np.diff(scan))) * ARCSEC > 1.0       # a jump, not a slope (0.03 arcsec a step)
