"""The export rules are one copy (strainwave.outputs.export_rules) that the API, write_part and
``strainwave export`` call, so the three refuse the same input in the same words.

Before, the API checked the format, the part, the rack, the names and kinds of options itself and
write_part checked the part and format again (a direct tooth's rack part crashed write_part, an
unknown option was a TypeError there); ``strainwave export --part rack`` on a direct tooth said it in
other words; and ``Result.profile`` refused a spacing below 1e-4 mm but took any above export's
0.1 m_n (1 mm on a 0.36 mm module: 3 points a flank).
"""

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest

import strainwave
from strainwave.outputs.export_parts import write_part
from strainwave.cli.main import main
from strainwave.errors import DesignError, OptionError
from strainwave.outputs.export_rules import MAX_COARSE_MODULES, MIN_SPACING

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
#: The example's module (mm): export's coarsest spacing is MAX_COARSE_MODULES of it, 0.036 mm.
MODULE = 0.36
#: How far past a bound a refused value lies, relative to the bound (1e-9 of 0.036 mm is 36 pm).
BEYOND = 1e-9


@pytest.fixture(scope="module")
def paper():
    return strainwave.evaluate(EXAMPLES / "paper-90.toml", sensitivity=False)


@pytest.fixture(scope="module")
def common_tangent():
    return strainwave.evaluate(EXAMPLES / "paper-90-common-tangent.toml", sensitivity=False)


def cli_error(*argv) -> str:
    """The one error line ``strainwave ARGV`` writes (it must exit 2)."""
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        assert main([str(a) for a in argv]) == 2
    return err.getvalue().strip()


BAD_CALLS = [
    ("fs", "pdf", {}),
    ("hob", "dxf", {}),
    ("fs", "dxf", {"colour": "red"}),
    ("fs", "csv", {"spacing": "0.01"}),
    ("rack", "dxf", {"pitches": 2.5}),
    ("fs", "csv", {"teeth": "some"}),
    ("fs", "csv", {"spacing": 1.0}),
    ("cutter", "dxf", {"cutter_teeth": 2}),
]


@pytest.mark.parametrize("part, format, options", BAD_CALLS)
def test_the_api_refuses_what_write_part_refuses_in_its_words(paper, tmp_path, part, format, options):
    path = tmp_path / "out"
    with pytest.raises(OptionError) as theirs:
        write_part(paper.evaluation, path, part, format, **options)
    buffer = io.BytesIO()
    with pytest.raises(DesignError) as mine:
        paper.export(buffer, part=part, format=format, **options)
    assert (mine.value.key, mine.value.rule) == (theirs.value.option, theirs.value.rule)
    assert not path.exists() and buffer.getvalue() == b""


def test_a_rack_part_of_a_direct_tooth_is_one_rule_for_the_api_write_part_and_the_command(common_tangent, tmp_path):
    rule = ("'rack' needs the generating rack, and paper-90-common-tangent's FS tooth is given directly "
            "([flexspline_tooth] type = \"double-circular-arc-common-tangent\"): no rack or hob generates it")
    with pytest.raises(OptionError) as theirs:
        write_part(common_tangent.evaluation, tmp_path / "rack.dxf", "rack", "dxf")
    assert theirs.value.rule == rule
    with pytest.raises(DesignError) as mine:
        common_tangent.export(io.BytesIO(), part="rack")
    assert str(mine.value) == f"part: {rule}"
    assert cli_error("export", EXAMPLES / "paper-90-common-tangent.toml", "--part", "rack",
                     "--out", tmp_path / "r.dxf") == f"strainwave: error: --part {rule}"
    assert not (tmp_path / "r.dxf").exists()


def test_profile_spacing_has_exports_bounds_and_words(paper, tmp_path):
    coarse = MAX_COARSE_MODULES * MODULE
    for spacing in (coarse * (1 + BEYOND), 1.0, MIN_SPACING * (1 - BEYOND), float("nan")):
        with pytest.raises(DesignError) as mine:
            paper.profile("fs", spacing=spacing)
        with pytest.raises(DesignError) as exported:
            paper.export(io.StringIO(), part="fs", format="csv", spacing=spacing)
        assert mine.value.key == "spacing" and str(mine.value) == str(exported.value)
        err = cli_error("export", "--format", "csv", "--part", "fs", "--spacing", repr(spacing),
                        "--out", tmp_path / "fs.csv")
        assert err == f"strainwave: error: --spacing {mine.value.rule}"
    # The refused value reads back as given (':g' wrote 0.036000000036 as the bound's '0.036').
    for spacing in (coarse * (1 + BEYOND), 1.0):
        with pytest.raises(DesignError) as mine:
            paper.profile("fs", spacing=spacing)
        prefix = "spacing: must lie between 0.0001 mm and 0.1 m_n = 0.036 mm, got "
        assert str(mine.value).startswith(prefix) and float(str(mine.value)[len(prefix):]) == spacing
    with pytest.raises(DesignError, match=r"^spacing: must be a number, got 'fine'$"):
        paper.profile("fs", spacing="fine")
    # At the coarse bound: taken, and every step along a segment within it (measured on the points).
    fs = paper.profile("fs", spacing=coarse)
    steps = np.hypot(*(fs.points[1:] - fs.points[:-1]).T)
    assert steps[fs.segments[1:] == fs.segments[:-1]].max() <= coarse * (1 + 1e-9)


def test_splines_is_an_export_option_as_on_the_command_line(paper, tmp_path):
    # Before, the API had no `splines` (export --splines): an unknown export option.
    import ezdxf
    mine, theirs = tmp_path / "mine.dxf", tmp_path / "theirs.dxf"
    paper.export(mine, part="fs", format="dxf", splines=True)
    with contextlib.redirect_stdout(io.StringIO()):
        assert main(["export", "--part", "fs", "--splines", "--out", str(theirs)]) == 0
    kinds = [sorted(e.dxftype() for e in ezdxf.readfile(p).modelspace()) for p in (mine, theirs)]
    assert kinds[0] == kinds[1] and "SPLINE" in kinds[0]
    paper.export(mine, part="fs", format="dxf")
    assert "SPLINE" not in {e.dxftype() for e in ezdxf.readfile(mine).modelspace()}
    with pytest.raises(DesignError, match=r"^splines: applies to the dxf format only$"):
        paper.export(io.StringIO(), part="fs", format="svg", splines=True)
    assert cli_error("export", "--format", "svg", "--splines", "--out", tmp_path / "s") == \
        "strainwave: error: --splines applies to the dxf format only"
    with pytest.raises(DesignError, match=r"^splines: must be True or False, got 'yes'$"):
        paper.export(io.StringIO(), part="fs", splines="yes")


def test_a_target_is_a_path_of_the_formats_suffix_or_a_file_object(paper, tmp_path):
    # Before, 42 as a target was an AttributeError after the drawing was made, and a DXF was written
    # into fs.csv where 'strainwave export --out fs.csv' refuses a DXF.
    for call in (lambda: paper.export(42, part="fs"), lambda: paper.write_json(42)):
        with pytest.raises(DesignError, match=r"^target: must be a path \(str or pathlib.Path\) or an open file "
                                              r"object, got 42$"):
            call()
    target = tmp_path / "fs.csv"
    with pytest.raises(DesignError) as mine:
        paper.export(target, part="fs", format="dxf")
    assert str(mine.value) == f"target: {target} does not end in .dxf" and not target.exists()
    assert cli_error("export", "--part", "fs", "--out", target) == f"strainwave: error: --out {mine.value.rule}"
    paper.export(tmp_path / "fs.DXF", part="fs", format="dxf")      # the suffix in any case, as the command's
    paper.export(tmp_path / "fs-drawing", part="fs", format="svg")  # no format's suffix: the name as given
    assert (tmp_path / "fs-drawing").read_text().startswith("<?xml")
