"""The re-solve of a pair left open in its window (asbuilt.solver.reach_window): over the samples
that can close it, it finds what the solve over every sample finds."""

import math
from pathlib import Path

import numpy as np
import pytest

from strainwave.asbuilt.analysis import _gear, _pressure_angle
from strainwave.asbuilt.levers import lever_estimate
from strainwave.asbuilt.modify import modified_pair
from strainwave.asbuilt.solver import SEARCH_LIMIT, carrying_points, closing_angles, reach_window, sample_clearances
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
    slope = np.full(phi.size, lever_estimate(d.drive, _pressure_angle(d, pair)))
    out = {}
    for mirror in (False, True):
        at = (gear, body, body - phi, np.zeros((phi.size, 2)), mirror, zero)
        carrying = carrying_points(*at, RADIAL_LEVER_FRACTION * d.drive.cs_pitch_radius)
        out[mirror] = (at, slope, carrying)
    return out


@pytest.mark.parametrize("mirror", [False, True])
def test_the_solve_over_the_reach_window_is_the_solve_over_every_sample(positions, mirror):
    """Bit for bit, closed (the table's contact zone) and open pairs alike."""
    at, slope, carrying = positions[mirror]
    within = reach_window(*at, carrying)
    everywhere, closest = closing_angles(*at, slope, carrying=carrying)
    windowed, closest_w = closing_angles(*at, slope, carrying=carrying, within=within)
    closed = np.isfinite(everywhere)
    assert 20 < np.count_nonzero(closed) < closed.size - 20
    np.testing.assert_array_equal(windowed, everywhere)
    np.testing.assert_array_equal(closest_w[closed], closest[closed])


@pytest.mark.parametrize("mirror", [False, True])
def test_the_closest_sample_stays_inside_the_reach_window_over_the_search(positions, mirror):
    """Brute force: at 41 output turns over the whole search (+-SEARCH_LIMIT) the closest carrying
    sample of every pair lies in its window, with both neighbours there (or is an end of the outline)."""
    at, slope, carrying = positions[mirror]
    gear, body, psi, offset, _, start = at
    within = reach_window(*at, carrying)
    last = len(gear.pair.samples.points) - 1
    some = carrying.any(axis=1)
    for delta in np.linspace(-SEARCH_LIMIT, SEARCH_LIMIT, 41):
        gap = np.where(carrying, sample_clearances(gear, body, psi, offset, mirror, start + delta)[0], np.inf)
        k = np.argmin(gap, axis=1)[some]
        lo, hi = within[some, 0], within[some, -1]
        assert np.all((k > lo) | (k == 0)) and np.all((k < hi) | (k == last))
