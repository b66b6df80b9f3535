"""The Python API on every tooth family, and its refusals: the families other than the double-arc and
involute racks load, change and evaluate as ``strainwave design`` does; rack-only outputs of an FS
tooth given directly, bad arguments and bad export options are one DesignError naming the argument
and the rule; ``dataclasses.replace`` on a Design re-derives its parsed design."""

import contextlib
import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

import strainwave
from strainwave.cli.main import main
from strainwave.errors import DesignError

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EXAMPLE = EXAMPLES / "paper-90.toml"
#: Every example of a family other than the double-circular-arc rack: (file stem, family type).
FAMILY_EXAMPLES = [
    ("paper-90-s-tooth", "s-tooth"),
    ("paper-90-s-tooth-curve", "s-tooth-curve"),
    ("paper-90-common-tangent", "double-circular-arc-common-tangent"),
    ("liu-2025-common-tangent", "double-circular-arc-common-tangent"),
    ("liu-2025-imported-fs", "imported"),
    ("paper-90-involute", "involute"),
]


def cli(*argv):
    """(exit code, standard output, standard error) of ``strainwave ARGV`` run here."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


def assert_close(mine, theirs, where="figures"):
    """Equal plain data, numbers to 1e-12 (relative and absolute), NaN where NaN."""
    if isinstance(theirs, dict):
        assert mine.keys() == theirs.keys(), where
        for key in theirs:
            assert_close(mine[key], theirs[key], f"{where}.{key}")
    elif isinstance(theirs, list):
        assert len(mine) == len(theirs), where
        for k, (a, b) in enumerate(zip(mine, theirs)):
            assert_close(a, b, f"{where}[{k}]")
    elif isinstance(theirs, float) and math.isnan(theirs):
        assert isinstance(mine, float) and math.isnan(mine), where
    elif isinstance(theirs, float):
        assert mine == pytest.approx(theirs, rel=1e-12, abs=1e-12), where
    else:
        assert mine == theirs, where


@pytest.fixture(scope="module")
def paper():
    return strainwave.evaluate(EXAMPLE, sensitivity=False)


@pytest.fixture(scope="module")
def common_tangent():
    return strainwave.evaluate(EXAMPLES / "paper-90-common-tangent.toml", sensitivity=False)


@pytest.mark.parametrize("stem, family", FAMILY_EXAMPLES, ids=[s for s, _ in FAMILY_EXAMPLES])
def test_every_family_loads_changes_and_evaluates_as_design_does(stem, family):
    path = EXAMPLES / f"{stem}.toml"
    design = strainwave.load(path)
    assert design.spec.family.type == family and design.source.hashed == "file bytes"
    renamed = design.with_values({"name": "x"})
    assert renamed.name == "x" and renamed.spec == dataclasses.replace(design.spec, name="x")
    code, out, _ = cli("design", path, "--json", "-")
    assert code == 0
    theirs = json.loads(out)
    result = strainwave.evaluate(renamed)
    assert_close(result.figures, theirs["figures"])
    assert_close(result.checks, theirs["checks"], "checks")
    assert result.passed is theirs["passed"]
    # The data round-trips through JSON (a dict reads its files from the working folder: here none).
    if stem != "liu-2025-imported-fs":
        assert strainwave.load(json.loads(json.dumps(design.data))).spec == design.spec


def test_an_imported_tooth_given_as_a_dict_reads_its_file_from_the_working_folder(monkeypatch, tmp_path):
    design = strainwave.load(EXAMPLES / "liu-2025-imported-fs.toml")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(DesignError, match=r"^flexspline_tooth\.file: the profile file liu-2025-fs\.csv does not exist$"):
        strainwave.load(json.loads(json.dumps(design.data)))
    monkeypatch.chdir(EXAMPLES)
    again = strainwave.load(json.loads(json.dumps(design.data)))
    assert np.array_equal(again.spec.tooth.profile.arrays()[0], design.spec.tooth.profile.arrays()[0])


@pytest.mark.parametrize("stem, rule", [
    ("paper-90-common-tangent", "drive.working_depth: the FS tip circle r2 + h_n/2 = 47.1500 mm lies beyond the top "
                                "of the FS tooth that the flexspline_tooth table's arcs make (at 47.0880 mm): reduce h_n"),
    ("paper-90-s-tooth", "drive.working_depth: the FS tooth is pointed below its tip circle r_aR = 47.15 mm: no tip "
                         "land is left (a thicker tooth or a lower tip circle, h_n, is needed)"),
])
def test_a_familys_build_rules_are_checked_at_load_and_with_values(tmp_path, stem, rule):
    # h_n = 0.7 mm puts the FS tip circle where the family's tooth has no tip land: a rule its build
    # checks, which the API applies before evaluate(), in the words of strainwave design.
    path = EXAMPLES / f"{stem}.toml"
    with pytest.raises(DesignError) as caught:
        strainwave.load(path).with_values({"drive.working_depth": 0.7})
    assert str(caught.value) == rule and caught.value.key == "drive.working_depth"
    bad = tmp_path / "bad.toml"
    bad.write_text(path.read_text().replace("working_depth = 0.576", "working_depth = 0.7"))
    with pytest.raises(DesignError) as caught:
        strainwave.load(bad)
    assert str(caught.value) == rule
    code, _, err = cli("design", bad)
    assert code == 2 and err == f"strainwave: error: {rule}\n"


def test_rack_outputs_of_a_tooth_given_directly_are_refused(common_tangent, paper):
    rack_figures = ["fig1_rack", "fig4_generation"]
    names = paper.figure_names()
    assert names[:2] == rack_figures and len(names) == 10
    assert common_tangent.figure_names() == names[2:]
    why = ("needs the generating rack, and paper-90-common-tangent's FS tooth is given directly ([flexspline_tooth] "
           "type = \"double-circular-arc-common-tangent\"): no rack or hob generates it")
    for name in rack_figures:
        with pytest.raises(DesignError) as caught:
            common_tangent.figure(name)
        assert str(caught.value) == f"figure: {name!r} {why}"
    with pytest.raises(DesignError) as caught:
        common_tangent.profile("rack")
    assert str(caught.value) == f"part: 'rack' {why}"
    for part, format in (("rack", "dxf"), ("rack", "csv"), ("hob-axial", "svg")):
        buffer = io.BytesIO()
        with pytest.raises(DesignError) as caught:
            common_tangent.export(buffer, part=part, format=format)
        assert str(caught.value) == f"part: {part!r} {why}" and buffer.getvalue() == b""
    # What it has it draws; a rack family has the rack's too.
    assert type(common_tangent.figure("fig5_envelopes")).__name__ == "Figure"
    assert common_tangent.profile("fs").points.shape[1] == 2
    with pytest.raises(DesignError, match=r"^figure: must be one of fig5_envelopes, .*, got 'fig1'$"):
        common_tangent.figure("fig1")


def test_an_s_tooth_racks_outputs_are_drawn(tmp_path):
    design = strainwave.load(EXAMPLES / "paper-90-s-tooth.toml").with_values({"name": "s"})
    result = strainwave.evaluate(design, sensitivity=False)
    assert result.figure_names()[:2] == ["fig1_rack", "fig4_generation"]
    rack = result.profile("rack")
    # One rack tooth, space axis to space axis: x spans one pitch pi m = 1.13097 mm.
    assert np.ptp(rack.points[:, 0]) == pytest.approx(math.pi * 0.36, abs=1e-9)
    result.export(tmp_path / "rack.svg", part="rack", format="svg")
    assert (tmp_path / "rack.svg").read_text().startswith("<?xml")


def test_replace_on_a_design_rederives_its_spec():
    derived = {k: None for k in ("rack.convex_center_offset", "rack.concave_center_offset",
                                 "rack.tip_fillet_radius", "rack.root_fillet_radius")}
    base = strainwave.load(EXAMPLE).with_values(derived)
    data = {**base.data, "rack": {**base.data["rack"], "pressure_angle_deg": 17.0}}
    replaced = dataclasses.replace(base, data=data)
    assert replaced.spec.rack.pressure_angle == pytest.approx(math.radians(17.0), abs=1e-15)
    assert replaced == base.with_values({"rack.pressure_angle_deg": 17.0})
    assert replaced.spec == base.with_values({"rack.pressure_angle_deg": 17.0}).spec
    assert replaced.source.hashed == "design-file dict" and replaced.source.sha256 != base.source.sha256
    # docs/api.md: 17 deg gives an FS tip 0.3183 mm thick (16.5 deg: 0.3205).
    tip = strainwave.evaluate(replaced, sensitivity=False).figures["fs_tip_thickness_mm"]
    assert round(tip, 4) == 0.3183
    # The example's pinned offsets fit 16.5 deg only: the replaced design is validated like a file.
    paper = strainwave.load(EXAMPLE)
    with pytest.raises(DesignError, match=r"^rack\.convex_center_offset: 0\.261 mm does not let the arc share"):
        dataclasses.replace(paper, data={**paper.data, "rack": {**paper.data["rack"], "pressure_angle_deg": 30.0}})
    with pytest.raises(ValueError, match="spec"):
        dataclasses.replace(paper, spec=replaced.spec)
    # The data unchanged is the file's bytes again; a caller's dict changed later changes no design.
    assert dataclasses.replace(paper, data=dict(paper.data)).source == paper.source
    mine = json.loads(json.dumps(paper.data))
    design = strainwave.api.Design(mine)
    mine["rack"]["pressure_angle_deg"] = 30.0
    assert design.value("rack.pressure_angle_deg") == 16.5


def test_bad_export_options_name_the_argument(paper):
    cases = [
        ({"spacing": 1.0, "format": "csv"}, "spacing: must lie between 0.0001 mm and 0.1 m_n = 0.036 mm, got 1"),
        ({"chord_tolerance": 0.0}, "chord_tolerance: must lie between 1e-05 mm and 0.1 m_n = 0.036 mm, got 0"),
        ({"lead_angle_deg": 45.0, "part": "hob-axial"}, "lead_angle_deg: must lie between 0 and 30 deg, got 45"),
        ({"cutter_teeth": 2, "part": "cutter"}, "cutter_teeth: must lie between 3 and Z_G - 1 = 261, got 2"),
        ({"pitches": 0, "part": "rack"}, "pitches: must lie between 1 and 500, got 0"),
        ({"teeth": "some", "format": "csv"}, "teeth: must be one of one, all, got 'some'"),
        ({"spacing": 1e-4, "teeth": "all", "part": "cs", "format": "csv"},
         "spacing: 0.0001 mm would give about 1.09e+07 CMM points for cs (teeth all), more than 2e+06: "
         "use a larger spacing"),
        ({"colour": "red"}, "colour: unknown export option; export takes chord_tolerance, spacing, teeth, pitches, "
                            "lead_angle_deg, cutter_teeth, splines"),
        ({"spacing": "0.01", "format": "csv"}, "spacing: must be a number, got '0.01'"),
        ({"pitches": 2.5, "part": "rack"}, "pitches: must be an integer, got 2.5"),
        ({"part": "hob"}, "part: must be one of fs, cs, rack, hob-axial, cutter, got 'hob'"),
    ]
    for options, message in cases:
        buffer = io.BytesIO()
        with pytest.raises(DesignError) as caught:
            paper.export(buffer, **options)
        assert str(caught.value) == message and buffer.getvalue() == b""


def test_bad_arguments_name_the_argument(paper):
    design = paper.design
    cases = [
        (lambda: strainwave.evaluate(design, accuracy="fine"),
         "accuracy: must be a strainwave.design.pipeline.Accuracy: None or Accuracy() the default grids, "
         "Accuracy().refined(2) every grid twice as fine; got 'fine'"),
        (lambda: strainwave.evaluate(design, sensitivity="no"), "sensitivity: must be True or False, got 'no'"),
        (lambda: strainwave.load(42), "path_or_dict: must be a design file's path (str or pathlib.Path) or a dict "
                                      "in the design-file schema, got 42"),
        (lambda: strainwave.evaluate(42), "path_or_dict: must be a design file's path (str or pathlib.Path) or a "
                                          "dict in the design-file schema, got 42"),
        (lambda: design.with_values([("name", "x")]),
         "values: must be a dict of design-file keys to values, got [('name', 'x')]"),
        (lambda: paper.profile("fs", spacing="fine"), "spacing: must be a number, got 'fine'"),
        (lambda: strainwave.api.Design([]), "data: must be a dict in the design-file schema, got []"),
    ]
    for call, message in cases:
        with pytest.raises(DesignError) as caught:
            call()
        assert str(caught.value) == message


def test_a_pancake_drives_dynamic_spline_through_the_api_is_the_commands(tmp_path, capsys):
    path = EXAMPLES / "paper-90-pancake.toml"
    design = strainwave.load(path)
    ds = design.dynamic_spline()
    assert ds.spline == "dynamic" and ds.spec.drive.mating_spline == "DS" and design.spec.drive.mating_spline == "CS"
    assert ds.with_values({"drive.max_radial_deformation": 0.361}).spline == "dynamic"
    result = strainwave.evaluate(ds, sensitivity=True)
    assert main(["design", str(path), "--spline", "dynamic", "--json", str(tmp_path / "ds.json")]) == 0
    capsys.readouterr()
    command = json.loads((tmp_path / "ds.json").read_text())
    ours = result.to_dict()
    assert ours["figures"] == command["figures"] and ours["checks"] == command["checks"]
    assert ours["input"]["sha256"] == command["input"]["sha256"]
    # Its CS evaluation differs (Z_G = 262 against Z_D = 260).
    assert strainwave.evaluate(design).figures["meshing_start_deg"] != ours["figures"]["meshing_start_deg"]
    profile = result.profile("cs")
    assert "DS tip land" in set(profile.segments)


@pytest.mark.parametrize("spline, rule", [("dynamic", "needs a pancake drive"), ("ds", "must be one of circular, dynamic")])
def test_the_api_refuses_a_spline_the_design_has_not(spline, rule):
    with pytest.raises(DesignError) as err:
        strainwave.Design(strainwave.load(strainwave.example_path()).data, spline=spline)
    assert err.value.key == "spline" and rule in str(err.value)
