"""The Python API and the versioned JSON: load, with_values, evaluate, to_dict == design --json,
the shipped schema, ``--json -`` and ``--version``."""

import hashlib
import io
import json
import re
import subprocess
import sys
from pathlib import Path

import jsonschema
import numpy as np
import pytest

import strainwave
from strainwave.cli.main import main
from strainwave.errors import DesignError

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90.toml"
#: Suffixes that carry a figure's unit in its name.
UNIT_SUFFIXES = ("_mm", "_deg", "_percent", "_modules", "_count", "_um", "_rad")


@pytest.fixture(scope="module")
def cli_json():
    """What ``strainwave design EXAMPLE --json -`` writes to standard output."""
    import contextlib
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        assert main(["design", str(EXAMPLE), "--json", "-"]) == 0
    return json.loads(out.getvalue())


@pytest.fixture(scope="module")
def result():
    return strainwave.evaluate(strainwave.load(EXAMPLE))


def test_import_is_light():
    code = ("import sys, strainwave; heavy = [m for m in ('numpy', 'scipy', 'matplotlib', 'strainwave.api') "
            "if m in sys.modules]; print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
    assert callable(strainwave.load) and strainwave.evaluate is strainwave.api.evaluate


def test_to_dict_is_what_design_json_writes(result, cli_json):
    mine = result.to_dict()
    assert mine["command"] is None
    assert cli_json["command"] == ["strainwave", "design", str(EXAMPLE), "--json", "-"]
    assert {**mine, "command": cli_json["command"]} == cli_json
    assert result.figures == cli_json["figures"] and result.checks == cli_json["checks"]
    assert result.passed is cli_json["passed"] is False        # the paper's example fails two checks


def test_json_provenance(cli_json):
    assert cli_json["schema"] == "strainwave-design-result" and re.fullmatch(r"1\.\d+", cli_json["schema_version"])
    assert cli_json["strainwave_version"] == strainwave.__version__
    assert cli_json["input"] == {"path": str(EXAMPLE), "sha256": hashlib.sha256(EXAMPLE.read_bytes()).hexdigest(),
                                 "hashed": "file bytes"}
    assert cli_json["accuracy"]["envelope_phi_step_deg"] == 0.2 and cli_json["accuracy"]["sensitivity"] is True
    assert cli_json["analysis"]["near_contact_tolerance_mm"] == 1e-3


def test_json_validates_against_the_shipped_schema(cli_json):
    schema = strainwave.schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.validate(cli_json, schema, cls=jsonschema.Draft202012Validator)
    # The schema has teeth: a result without checks, or with a check lacking its verdict, is refused.
    for broken in ({k: v for k, v in cli_json.items() if k != "checks"},
                   {**cli_json, "checks": [{"name": "x"}]},
                   {**cli_json, "schema_version": "2.0"},
                   {**cli_json, "figures": {**cli_json["figures"], "bad": {"a": object.__name__, "b": [{}]}}}):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(broken, schema, cls=jsonschema.Draft202012Validator)


@pytest.mark.parametrize("name, section", [("paper-90-involute", "rack"), ("paper-90-s-tooth", "rack"),
                                           ("paper-90-common-tangent", "flexspline_tooth"),
                                           ("paper-90-s-tooth-curve", "flexspline_tooth"),
                                           ("liu-2025-imported-fs", "flexspline_tooth")])
def test_every_tooth_familys_json_validates_and_echoes_the_tooth_as_given(name, section, tmp_path):
    """Designs whose FS tooth is given directly write flexspline_tooth, not rack (the schema required
    rack before 1.4); the section holds the file's values as well as the derived ones."""
    import tomllib
    from strainwave.design.files import load_design
    from strainwave.design.pipeline import Accuracy, evaluate
    from strainwave.design.results import evaluation_dict
    path = EXAMPLE.parent / f"{name}.toml"
    given = tomllib.loads(path.read_text())[section]
    ev = evaluate(load_design(path), Accuracy(), sensitivity=False)
    out = evaluation_dict(ev)
    jsonschema.validate(out, strainwave.schema(), cls=jsonschema.Draft202012Validator)
    assert ("rack" in out) == (section == "rack") and ("flexspline_tooth" in out) == (section != "rack")
    for key, value in given.items():
        written = out[section][key]
        # A file the design names is written resolved against the design file's folder.
        assert (Path(written) == path.parent / value if key == "file" else written == value), key
    without = {k: v for k, v in out.items() if k != section}
    with pytest.raises(jsonschema.ValidationError):          # one of the two is required
        jsonschema.validate(without, strainwave.schema(), cls=jsonschema.Draft202012Validator)


def test_every_figure_has_its_unit(cli_json):
    """A number's unit is in its name, or the schema describes the figure."""
    described = strainwave.schema()["properties"]["figures"]["properties"]
    for name, value in cli_json["figures"].items():
        if name in described:
            continue
        assert isinstance(value, bool) or name.endswith(UNIT_SUFFIXES), f"figure {name!r} names no unit"


def test_with_values_changes_design_file_keys(result):
    base = strainwave.load(EXAMPLE)
    # The example's l_a, l_f and rounds fit its pressure angle only: changing a_0 alone is refused at once.
    with pytest.raises(DesignError, match="rack.convex_center_offset"):
        base.with_values({"rack.pressure_angle_deg": 17.0})
    derived = {k: None for k in ("rack.convex_center_offset", "rack.concave_center_offset",
                                 "rack.tip_fillet_radius", "rack.root_fillet_radius")}
    changed = base.with_values({**derived, "rack.pressure_angle_deg": 17.0, "name": "study"})
    assert changed.value("rack.pressure_angle_deg") == 17.0 and changed.name == "study"
    assert changed.spec.rack.pressure_angle == pytest.approx(np.radians(17.0), abs=1e-15)
    assert base.value("rack.pressure_angle_deg") == 16.5           # the original is unchanged
    assert changed.source.hashed == "design-file dict" and changed.source.sha256 != base.source.sha256
    # None removes an optional key (the offsets are then derived from tangency).
    derived = base.with_values({"rack.convex_center_offset": None})
    assert derived.value("rack.convex_center_offset") is None and derived.spec.rack.convex_center_offset is None
    with pytest.raises(DesignError, match="rack.pressure_angle_deg"):
        base.with_values({"rack.pressure_angle_deg": "17"})
    with pytest.raises(DesignError, match="rack.colour"):
        base.with_values({"rack.colour": 1})
    # A dict in the design-file schema loads like the file.
    import tomllib
    same = strainwave.load(tomllib.loads(EXAMPLE.read_text()))
    assert same.spec == base.spec


def test_with_values_reads_a_design_files_own_files_from_its_folder():
    # A measured wave-generator curve is named relative to its design file, wherever Python runs.
    measured = EXAMPLE.parent / "paper-90-measured.toml"
    changed = strainwave.load(measured).with_values({"name": "study"})
    assert changed.spec.wave_generator == strainwave.load(measured).spec.wave_generator


def test_profiles_figures_and_exports(result, tmp_path):
    fs = result.profile("fs")
    assert fs.points.shape == fs.normals.shape and fs.points.shape[1] == 2 and len(fs.segments) == len(fs.points)
    assert np.allclose(np.hypot(*fs.normals.T), 1.0, atol=1e-9)
    r = np.hypot(*fs.points.T)
    assert r.max() == pytest.approx(result.figures["fs_tip_radius_mm"], abs=1e-9)
    fig = result.figure("fig1_rack")
    from matplotlib.figure import Figure
    assert isinstance(fig, Figure) and "fig1_rack" in result.figure_names()
    result.export(tmp_path / "fs.svg", part="fs", format="svg")
    svg = io.BytesIO()
    result.export(svg, part="fs", format="svg")
    assert svg.getvalue() == (tmp_path / "fs.svg").read_bytes()
    text = io.StringIO()
    result.export(text, part="rack", format="csv", spacing=0.02)
    lines = text.getvalue().splitlines()
    assert lines[0].startswith("# design: ")         # the CMM header block, then the columns
    assert next(ln for ln in lines if not ln.startswith("#")).startswith("point,index,flank")
    out = io.StringIO()
    result.write_json(out)
    assert json.loads(out.getvalue()) == result.to_dict()


def test_version_and_exit_codes_in_help():
    proc = subprocess.run([sys.executable, "-m", "strainwave", "--version"], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip() == f"strainwave {strainwave.__version__}"
    proc = subprocess.run([sys.executable, "-m", "strainwave", "--help"], capture_output=True, text=True)
    assert "exit codes:" in proc.stdout and "no design that passes" in proc.stdout


def test_a_youngs_modulus_that_reads_as_gpa_is_a_warning():
    """E = 207 (steel in GPa) gave a rim stress of 0.16 MPa without a word; TPU's 10-100 MPa is possible,
    so it is a warning, not a refusal."""
    design = strainwave.load(EXAMPLE).with_values({"material.youngs_modulus": 207.0, "drive.rim_thickness": 2.865})
    (warning,) = [w for w in strainwave.evaluate(design).warnings if w.startswith("material.youngs_modulus")]
    assert "E = 207 MPa is below every metal" in warning and "207000 MPa" in warning
    steel = strainwave.load(EXAMPLE).with_values({"material.youngs_modulus": 206000.0, "drive.rim_thickness": 2.865})
    assert not [w for w in strainwave.evaluate(steel).warnings if w.startswith("material.youngs_modulus")]


def test_a_pointed_cs_tooth_from_a_short_w0_names_w0_and_says_raise_it():
    """w_0 short of m (Z_G - Z_R)/2 = 0.36 mm leaves the CS tooth pointed; the message said 'reduce h_n
    or w_0' under drive.working_depth. Far short (0.15 mm) it names w_0; 0.2 mm names h_n, both saying
    raise w_0; below 0.1 m (Z_G - Z_R)/2 the design is refused at load."""
    for w0, key in ((0.15, "drive.max_radial_deformation"), (0.2, "drive.working_depth")):
        design = strainwave.load(EXAMPLE).with_values({"drive.max_radial_deformation": w0})
        with pytest.raises(DesignError) as err:
            strainwave.evaluate(design)
        assert err.value.key == key
        assert f"w_0 = {w0:g} mm is short of m (Z_G - Z_R)/2 = 0.36 mm: raise it, or reduce h_n" in str(err.value)
    with pytest.raises(DesignError) as err:
        strainwave.load(EXAMPLE).with_values({"drive.max_radial_deformation": 0.0001})
    assert err.value.key == "drive.max_radial_deformation" and "below 0.1 m (Z_G - Z_R)/2 = 0.036 mm" in str(err.value)
