"""The radial-contact rule (asbuilt.carrying): a sample inside the CS counts by the lever with which it
entered it, so a closing does not jump where a sample passes a kink of its clearance at delta = 0."""

import math
from pathlib import Path

import numpy as np
import pytest

from strainwave.asbuilt.analysis import SCREEN_MM, _gear
from strainwave.asbuilt.carrying import carrying_points, entry_levers
from strainwave.asbuilt.modify import modified_pair
from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION, solve_positions, table_body
from strainwave.design.files import load_design
from strainwave.design.pipeline import evaluate

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90-as-built.toml"
ARCSEC = math.degrees(1.0) * 3600.0
#: The as-built example's tooth position where the FS tip corner (sample 206 of the right flank),
#: 2 um radially beyond the CS tip circle, passes the CS tip corner at delta = 0.
CORNER_PHI = math.radians(62.5225)
TIP_CORNER = 206


@pytest.fixture(scope="module")
def example():
    d = load_design(EXAMPLE)
    pair = modified_pair(evaluate(d, sensitivity=False))
    return d, pair, _gear(d, pair, d.drive.max_radial_deformation + d.errors.cam_amplitude)


def test_the_closing_is_continuous_where_the_tip_corner_passes_the_cs_tip_corner(example):
    """Either side of phi 62.5225 deg the right flank closes at -7.90 arcsec, the FS tip corner on the
    CS flank beside its tip corner (lever 34.8 mm/rad). With the lever taken at delta = 0 the flank
    closed there on one side only (the sample then under the CS tip land, radial) and was open (or
    +9.23 arcsec on the search's sampled lever) on the other: a jump of 17 arcsec or more."""
    d, pair, gear = example
    phi = CORNER_PHI + np.linspace(-2e-6, 2e-6, 9)
    delta, lever = solve_positions(gear, d.drive, phi, False, SCREEN_MM)[:2]
    assert np.all(np.isfinite(delta))
    assert np.ptp(delta) * ARCSEC < 1e-3             # 4e-6 rad of phi moves it by 2e-5 arcsec
    assert delta.mean() * ARCSEC == pytest.approx(-7.899, abs=0.01)
    assert np.all(np.abs(lever - 34.78) < 0.05)


def test_an_overlapping_sample_carries_by_its_entry_lever(example):
    """The tip corner under the CS tip land (just past the corner, phi + 1e-6 rad) is radial there
    (its lever -0.6 mm/rad) but entered the CS over the CS flank at -7.90 arcsec with 34.8 mm/rad."""
    d, pair, gear = example
    phi = np.array([CORNER_PHI + 1e-6])
    body = table_body(d.drive, phi)
    at = (gear, body, body - phi, np.zeros((1, 2)), False, np.zeros(1))
    assert entry_levers(*at, np.array([TIP_CORNER]))[0] == pytest.approx(34.78, abs=0.05)
    assert carrying_points(*at, RADIAL_LEVER_FRACTION * d.drive.cs_pitch_radius)[0, TIP_CORNER]



def test_an_entry_is_sought_only_as_far_back_as_the_closing_solve_looks(monkeypatch):
    """A sample inside the CS that entered it with lever 40 mm/rad, 0.5 SEARCH_LIMIT back, carries by
    that lever (found to 1e-9 relative); one that entered 1.2 SEARCH_LIMIT back has no entry within the
    solve's reach (it reached 1.31 SEARCH_LIMIT before, marking carrying a sample whose closing the
    solve could not find); one inside at every turn back neither."""
    import strainwave.asbuilt.carrying as carrying
    from strainwave.asbuilt.solver import SEARCH_LIMIT
    entry = np.array([-0.5, -1.2, -np.inf]) * SEARCH_LIMIT

    def clearance(gear, body, psi, offset, mirror, x, window):
        # Row r's sample opens as the output turns back past entry[r] (body carries r here).
        rows = body.astype(int)
        return (40.0 * (entry[rows] - x))[:, None], window

    monkeypatch.setattr(carrying, "sample_clearances", clearance)
    zeros = np.zeros(3)
    lever = entry_levers(None, np.arange(3.0), zeros, np.zeros((3, 2)), False, zeros, np.zeros(3, dtype=int))
    assert lever[0] == pytest.approx(40.0, rel=1e-9) and lever[1] == 0.0 and lever[2] == 0.0
