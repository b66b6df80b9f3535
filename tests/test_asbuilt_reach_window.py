"""The re-solve of a pair left open in its window (asbuilt.solver.reach_window): over the run of its
carrying samples, it finds what the solve over every sample finds."""

from pathlib import Path

import numpy as np
import pytest

from strainwave.asbuilt.analysis import _gear
from strainwave.asbuilt.levers import search_slope
from strainwave.asbuilt.modify import modified_pair
from strainwave.asbuilt.carrying import carrying_points
from strainwave.asbuilt.solver import closing_angles, reach_window
from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION, table_body, table_phi
from strainwave.design.files import load_design
from strainwave.design.pipeline import evaluate

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90-as-built.toml"


@pytest.fixture(scope="module")
def positions():
    """Every tooth position of the as-built example's table at 2 steps per pitch, both flanks."""
    d = load_design(EXAMPLE)
    pair = modified_pair(evaluate(d, sensitivity=False))
    gear = _gear(d, pair, d.drive.max_radial_deformation + d.errors.cam_amplitude)
    phi = table_phi(d.drive.flexspline_teeth, 2)
    body = table_body(d.drive, phi)
    zero = np.zeros(phi.size)
    min_lever = RADIAL_LEVER_FRACTION * d.drive.cs_pitch_radius
    out = {}
    for mirror in (False, True):
        at = (gear, body, body - phi, np.zeros((phi.size, 2)), mirror, zero)
        carrying = carrying_points(*at, min_lever)
        out[mirror] = (at, search_slope(*at, min_lever, carrying), carrying)
    return out


@pytest.mark.parametrize("mirror", [False, True])
def test_the_solve_over_the_reach_window_is_the_solve_over_every_sample(positions, mirror):
    """Bit for bit, closed (the table's contact zone) and open pairs alike, each pair on its own window
    (a batch's window is its widest pair's: one pair a call leaves each its own)."""
    at, slope, carrying = positions[mirror]
    gear = at[0]
    pairs = np.nonzero(carrying.any(axis=1))[0][::5]
    closed = 0
    for m in pairs:
        one = (gear,) + tuple(v[m:m + 1] for v in at[1:4]) + (at[4], at[5][m:m + 1])
        within = reach_window(gear, carrying[m:m + 1])
        assert within.shape[1] < len(gear.pair.samples.points)
        everywhere, closest = closing_angles(*one, slope[m:m + 1], carrying=carrying[m:m + 1])
        windowed, closest_w = closing_angles(*one, slope[m:m + 1], carrying=carrying[m:m + 1], within=within)
        np.testing.assert_array_equal(windowed, everywhere)
        if np.isfinite(everywhere[0]):
            closed += 1
            assert closest_w[0] == closest[0]
    assert 5 < closed < pairs.size - 5


@pytest.mark.parametrize("mirror", [False, True])
def test_the_reach_window_holds_every_carrying_sample_and_its_neighbours(positions, mirror):
    at, _, carrying = positions[mirror]
    gear = at[0]
    last = len(gear.pair.samples.points) - 1
    within = reach_window(gear, carrying)
    for row, c in zip(within, carrying):
        if not c.any():
            continue
        k = np.nonzero(c)[0]
        assert row[0] <= max(k[0] - 1, 0) and row[-1] >= min(k[-1] + 1, last)
        assert np.all(np.diff(row) == 1) and row[0] >= 0 and row[-1] <= last
    assert reach_window(gear, None) is None
