"""The drive as built: which closings the turn counts, its TE extremes, how often the turn repeats."""

import math

import pytest

from strainwave.asbuilt.analysis import wg_turns_per_output_turn
from strainwave.asbuilt.solver import ideal_output
from strainwave.cli.main import main
from strainwave.design.files import load_design
from strainwave.design.pancake import dynamic_spline_design


def test_the_dynamic_spline_turn_repeats_once_more_per_output_turn_than_the_cs_turn(capsys):
    """A pancake drive's output is its DS, turning with the FS: the generator turns Z_G / (Z_G - Z_R) =
    131 times against it per output turn, not the ratio 130 (its turns against the fixed CS). The
    second route: the CS stage's own kinematics (solver.ideal_output, CS fixed) turned into the DS's
    frame, which turns with the FS."""
    d = load_design("examples/paper-90-pancake.toml")
    ds = dynamic_spline_design(d)
    psi = 2 * math.pi * d.drive.ratio                       # generator turns (CS fixed) for one output turn
    output = float(ideal_output(psi, d.drive))
    assert output == pytest.approx(-2 * math.pi, rel=1e-12)
    against_ds = (psi - output) / (2 * math.pi)            # the DS (the output) turns with the FS
    assert against_ds == pytest.approx(131.0, rel=1e-12)
    assert wg_turns_per_output_turn(ds.drive) == pytest.approx(against_ds, rel=1e-12)
    assert wg_turns_per_output_turn(d.drive) == pytest.approx(psi / (2 * math.pi), rel=1e-12) == 130.0
    assert main(["analyse", "examples/paper-90-pancake.toml", "--spline", "dynamic", "--steps", "1",
                 "--torque", "0"]) == 0
    assert "turn against the DS (1 steps per DS pitch; it repeats 131 times per output turn)" in capsys.readouterr().out
