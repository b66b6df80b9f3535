"""The design summary writes micrometres one way: "um", as its older lines, the docs and the CLI do.

Before, the warnings of design.advice (root clearance, fragile addendum contact) wrote "µm" and "62.60°"
beside the summary's "0.573 um" and "phi 56.50 deg". Now they write "um" and "deg"; the numbers are
the same, and the root-clearance warning names the mating spline (the DS on a pancake's DS).
"""

from pathlib import Path

import pytest

from strainwave.cli.main import summary
from strainwave.design.files import load_design
from strainwave.design.pancake import dynamic_spline_design
from strainwave.design.pipeline import Accuracy, evaluate

PANCAKE = Path(__file__).resolve().parent.parent / "examples" / "paper-90-pancake.toml"


@pytest.fixture(scope="module")
def ds():
    return evaluate(dynamic_spline_design(load_design(PANCAKE)), Accuracy(), sensitivity=False)


def test_the_summary_writes_um_throughout(example):
    text = summary(example)
    assert "µ" not in text and "°" not in text.split("Warnings")[-1]
    # Both warnings are there, in um, with the summary's own figures (0.573 um outside, as in the
    # double-envelope line; the root clearance at the major axis, 0 on the envelope: test_root_clearance.py).
    assert "E_A outside E_D by up to 0.573 um" in text
    assert "hangs on E_A standing outside E_D by 0.573 um" in text and "meshing start (62.60 deg)" in text
    assert "Root clearance 0.000 um (0 m_n) at the major axis" in text


def test_the_root_clearance_warning_of_the_ds_names_the_ds(ds):
    (root,) = [w for w in ds.warnings if w.startswith("Root clearance")]
    assert "the DS root is where the FS tip reaches" in root and "CS" not in root and "µ" not in root


def test_a_run_that_loses_the_gap_makes_the_addendum_contact_fragile():
    """A +-0.1 % run whose E_A no longer reaches the zone (NaN) is the worst case of the fragile-contact
    warning; it gave no warning at all."""
    from strainwave.design.advice import fragile_addendum_contact
    runs = {"r-": {"gap_addendum_outside_mm": float("nan")}, "r+": {"gap_addendum_outside_mm": 0.00055}}
    warning, = fragile_addendum_contact(0.000573, runs, 62.6)
    assert "0.573 um" in warning and "leaves no double envelope in the addendum zone" in warning
    runs["r-"]["gap_addendum_outside_mm"] = 0.00054
    assert fragile_addendum_contact(0.000573, runs, 62.6) == []
