"""The CS wall composition writes an angle within rounding of zero as 0.0, not -9.1e-15 deg.

Before, the pancake's dynamic spline gave its FS tip land phi_max_deg = -9.0996e-15 in the JSON (the
land is formed at the major axis; the solve leaves 3e-16 rad of rounding) and the paper's example
3.5e-15. Now angles within COMPOSITION_ZERO_DEG (1e-12 deg) of zero are 0.0; the others are untouched.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from strainwave.design.files import load_design
from strainwave.design.pancake import dynamic_spline_design
from strainwave.design.pipeline import Accuracy, evaluate
from strainwave.design.results import evaluation_dict
from strainwave.meshing.circular_spline import COMPOSITION_ZERO_DEG

PANCAKE = Path(__file__).resolve().parent.parent / "examples" / "paper-90-pancake.toml"


@pytest.fixture(scope="module")
def ds():
    return evaluate(dynamic_spline_design(load_design(PANCAKE)), Accuracy(), sensitivity=False)


def _raw_rows(ev):
    """The composition's angles recomputed from the wall pieces, unrounded (as the old code wrote them)."""
    rows = []
    for p in ev.wall.pieces:
        a, b = p.theta_start, min(p.theta_end, ev.cs_tip_theta)
        if b > a:
            ph = np.degrees(p.phi(np.linspace(a, b, 33)))
            rows.append((math.degrees(a), math.degrees(b), float(ph.min()), float(ph.max())))
    return rows


@pytest.mark.parametrize("which", ["ds", "example"])
def test_angles_within_rounding_of_zero_are_zero(which, ds, example):
    ev = ds if which == "ds" else example
    land = next(r for r in ev.composition if r["source"] == "FS tip land")
    assert land["phi_max_deg"] == 0.0 and math.copysign(1.0, land["phi_max_deg"]) == 1.0     # not -0.0
    raw = _raw_rows(ev)
    assert len(raw) == len(ev.composition)
    rounded = 0
    for row, angles in zip(ev.composition, raw):
        for key, value in zip(("theta_min_deg", "theta_max_deg", "phi_min_deg", "phi_max_deg"), angles):
            if abs(value) < COMPOSITION_ZERO_DEG:
                assert row[key] == 0.0
                rounded += value != 0.0
            else:
                assert row[key] == value                   # everything else exactly as computed
    assert rounded >= 1                                    # the tip land's -9.1e-15 / 3.5e-15 was there


def test_the_json_has_no_rounding_residue(ds):
    text = json.dumps(evaluation_dict(ds)["cs_composition"])
    assert "e-15" not in text and "e-14" not in text
