"""The API's Result: guarded against ``dataclasses.replace`` as Design is, and a bounded profile spacing.

Before, ``dataclasses.replace(result, design=other)`` made a Result that reported the old design's
figures under the other design's name and provenance, and ``Result.profile(part, spacing)`` took any
positive spacing (1e-9 mm asks for hundreds of millions of points per tooth).
"""

import dataclasses
from pathlib import Path

import pytest

import strainwave
from strainwave.outputs.export_rules import MIN_SPACING
from strainwave.errors import DesignError

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90.toml"


@pytest.fixture(scope="module")
def result():
    return strainwave.evaluate(strainwave.load(EXAMPLE), sensitivity=False)


def test_a_result_cannot_be_given_another_design(result):
    other = result.design.with_values({"drive.max_radial_deformation": 0.35})
    with pytest.raises(DesignError, match=r"^design: must be the design its evaluation is of \(paper-90\)"):
        dataclasses.replace(result, design=other)
    renamed = result.design.with_values({"name": "renamed"})     # the JSON would carry the wrong name
    with pytest.raises(DesignError, match=r"^design: "):
        dataclasses.replace(result, design=renamed)
    with pytest.raises(DesignError, match=r"^evaluation: must be a strainwave.design.pipeline.Evaluation"):
        dataclasses.replace(result, evaluation=None)


def test_a_result_of_the_same_design_read_again_is_allowed(result):
    # The same file loaded again is the same design: its evaluation's figures are its own.
    again = dataclasses.replace(result, design=strainwave.load(EXAMPLE))
    assert again.figures == result.figures
    # Independently: the evaluation of the other design differs where the replaced Result's would not.
    other = strainwave.evaluate(result.design.with_values({"drive.max_radial_deformation": 0.35}), sensitivity=False)
    # (63.19 against 62.60 deg, figures accurate to 1e-4 deg)
    assert abs(other.figures["meshing_start_deg"] - result.figures["meshing_start_deg"]) > 0.5


def test_profile_refuses_a_spacing_below_the_bound(result):
    with pytest.raises(DesignError, match=r"^spacing: must lie between 0.0001 mm and 0.1 m_n = 0.036 mm, got 1e-09$"):
        result.profile("fs", spacing=1e-9)
    with pytest.raises(DesignError, match=r"^spacing: must lie between"):
        result.profile("cs", spacing=0.5 * MIN_SPACING)
    # At the bound: every point within the spacing of the next, as asked (the bound is not the cap).
    fs = result.profile("fs", spacing=MIN_SPACING)
    steps = ((fs.points[1:] - fs.points[:-1]) ** 2).sum(axis=1) ** 0.5
    same_part = fs.segments[1:] == fs.segments[:-1]
    assert steps[same_part].max() <= MIN_SPACING * (1 + 1e-9)
    assert len(fs.points) > 10_000
