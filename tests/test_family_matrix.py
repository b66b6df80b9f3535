"""Every command works with every tooth family, on the paper's drive (Z 260/262, m 0.36, four-force WG).

One evaluation per family is shared by the tests of the commands that take one (plot, report, export,
analyse: their Python routes); design and optimise run as commands. The imported FS tooth is the
DCA rack's FS as `design --out` writes it, read back. Rack and hob are exported only where a rack
generates the tooth; for the others, naming them is a usage error (exit 2).
"""

import json
from pathlib import Path

import ezdxf
import matplotlib.pyplot as plt
import numpy as np
import pytest

from strainwave.asbuilt.analysis import analyse
from strainwave.cli.export import parts_of
from strainwave.cli.main import main
from strainwave.design.files import load_design
from strainwave.design.pipeline import evaluate
from strainwave.outputs.export_parts import write_part
from strainwave.outputs.export_rules import RACK_PARTS
from strainwave.outputs.plots import figures_for
from strainwave.outputs.report import report_html

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FAMILIES = {
    "double-circular-arc rack": "paper-90.toml",
    "common-tangent FS tooth": "paper-90-common-tangent.toml",
    "S-tooth rack": "paper-90-s-tooth.toml",
    "S-tooth curve on the FS": "paper-90-s-tooth-curve.toml",
    "involute rack": "paper-90-involute.toml",
    "imported FS": None,
    "imported CS": "paper-90-imported-cs.toml",
}


@pytest.fixture(scope="module")
def paths(tmp_path_factory) -> dict:
    folder = tmp_path_factory.mktemp("families")
    assert main(["design", str(EXAMPLES / "paper-90.toml"), "--out", str(folder / "profiles")]) == 0
    text = (EXAMPLES / "paper-90.toml").read_text()
    head = text[: text.index("[rack]")]
    (folder / "imported-fs.toml").write_text(
        head.replace('name = "paper-90"', 'name = "paper-90-imported-fs"')
        + '[flexspline_tooth]\ntype = "imported"\nfile = "profiles/fs.csv"\nframe = "centre"\n')
    return {name: (EXAMPLES / f if f else folder / "imported-fs.toml") for name, f in FAMILIES.items()}


@pytest.fixture(scope="module")
def evaluations(paths) -> dict:
    return {name: evaluate(load_design(p)) for name, p in paths.items()}


@pytest.mark.parametrize("family", FAMILIES)
def test_design_command(family, paths, tmp_path, capsys):
    out = tmp_path / "figures.json"
    assert main(["design", str(paths[family]), "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert np.isfinite(data["figures"]["min_clearance_mm"]) and data["checks"]


@pytest.mark.parametrize("family", [f for f in FAMILIES if f != "double-circular-arc rack"])
def test_every_figure_and_the_report(family, evaluations, monkeypatch):
    # The DCA rack's figures and report have their own tests (tests/test_plots.py, test_report.py).
    # Here every figure function, caption and report section runs on each family's evaluation; the
    # SVG serialisation, the same for every figure whatever drew it and two thirds of the time, is
    # left out.
    # The quarter-meshing and wave-generator figures draw ev.fs and ev.wall by the drive's motion alone,
    # the same code for every family: drawn here for the common-tangent tooth only (3 s each).
    import strainwave.outputs.report as report
    ev = evaluations[family]
    drawn = figures_for(ev.rack is not None)
    assert ("fig1_rack" in dict(drawn)) == (ev.rack is not None)
    if family != "common-tangent FS tooth":
        drawn = tuple((n, f) for n, f in drawn if n not in ("fig7_quarter_meshing", "wave_generator"))
        monkeypatch.setattr(report, "figures_for", lambda has_rack: drawn)
    monkeypatch.setattr(report, "figure_svg", lambda fig, name: plt.close(fig) or f"<svg id='{name}'></svg>")
    html = report_html(ev, cutter_teeth=None)
    assert html.count("<figure id=") == len(drawn) and ev.design.name in html
    assert all(f"<svg id='{name}'>" in html for name, _f in drawn)


@pytest.mark.parametrize("family", FAMILIES)
def test_export_every_part_a_family_has(family, evaluations, tmp_path):
    # Each part's outline traced into chords within the tolerance (what the DXF and SVG writers draw,
    # tests/test_exports.py), the rack and hob written as DXF where there is a rack, the CS as CMM points.
    from strainwave.outputs import exports as X
    ev = evaluations[family]
    parts = parts_of(ev.design, "all")
    assert (set(RACK_PARTS) <= set(parts)) == (ev.rack is not None)
    for part, outline in (("fs", X.fs_outline(ev.fs, ev.design.drive.flexspline_teeth)), ("cs", X.cs_outline(ev))):
        assert part in parts and X.trace(outline).deviation <= X.DrawingOptions().chord_tolerance
    for part in set(parts) & set(RACK_PARTS):
        write_part(ev, tmp_path / f"{part}.dxf", part, "dxf")
        assert ezdxf.readfile(tmp_path / f"{part}.dxf").modelspace().query("LINE ARC")
    write_part(ev, tmp_path / "cs.csv", "cs", "csv")
    assert len((tmp_path / "cs.csv").read_text().splitlines()) > 100


@pytest.mark.parametrize("family", ["common-tangent FS tooth", "S-tooth curve on the FS", "imported FS"])
def test_no_rack_to_export_is_a_usage_error(family, paths, tmp_path, capsys):
    assert load_design(paths[family]).rack is None
    assert main(["export", str(paths[family]), "--part", "rack", "--out", str(tmp_path / "r.dxf")]) == 2
    assert "--part 'rack' needs the generating rack" in capsys.readouterr().err


@pytest.mark.parametrize("family", FAMILIES)
def test_analyse(family, evaluations):
    ev = evaluations[family]
    figures = analyse(ev.design, torque_nm=0.0, sections=1, steps=1, ev=ev).figures
    assert figures["engaged_teeth_max"] >= 1 and np.isfinite(figures["backlash_min_arcsec"])


def test_optimise_command_on_a_tooth_given_directly(paths, tmp_path, capsys):
    # The command's smallest budget on the family with the most free parameters (6): search,
    # confirmation and the robustness table (+-each parameter's tolerance).
    out = tmp_path / "optimised.toml"
    code = main(["optimise", str(paths["common-tangent FS tooth"]), "-o", str(out), "--max-evaluations", "20",
                 "--quiet"])
    text = capsys.readouterr().out
    assert code in (0, 3) and load_design(out).tooth.type == "double-circular-arc-common-tangent"
    assert "Robustness (default accuracy)" in text
    for symbol in ("r1", "c1", "e1", "r2", "c2", "e2"):
        assert f"\n  {symbol} -" in text and f"\n  {symbol} +" in text


@pytest.mark.parametrize("family", ["S-tooth rack", "S-tooth curve on the FS", "imported FS", "imported CS"])
def test_optimise_tiny_budget(family, paths):
    # The DCA rack's methods (also behind the imported CS) and the involute family have their own
    # tests (tests/test_optimise.py, test_families.py); a budget of the moves by the tolerances + 2.
    from strainwave.design.budget import Budget
    from strainwave.design.family_optimise import optimise_family
    from strainwave.design.optimise import Settings, optimise_global
    design = load_design(paths[family])
    if design.tooth.type == "double-circular-arc":
        budget = Budget(2 * len(Settings().free) + 4)
        result = optimise_global(design, Settings(progress=False, robustness_margins=False), budget)
    else:
        free = design.family.free_parameters(design.tooth, design.drive)
        budget = Budget(2 * len(free) + 3)
        result = optimise_family(design, max_evaluations=budget.limit, budget=budget, margins=False)
    assert budget.used <= budget.limit and result.confirmed.design.tooth.type == design.tooth.type
    assert len(result.robustness.margins) == 2 * len(design.family.free_parameters(design.tooth, design.drive)
                                                     if design.rack is None or design.tooth.type != "double-circular-arc"
                                                     else Settings().free)


def test_analyse_under_load_reports_a_cornered_root(evaluations):
    # Liu's tooth meets its root land in a corner at D: the root stress says its factor is optimistic.
    import dataclasses
    import tomllib
    from strainwave.design.files import design_from_dict
    data = tomllib.loads((EXAMPLES / "paper-90-common-tangent.toml").read_text())
    built = tomllib.loads((EXAMPLES / "paper-90-as-built.toml").read_text())
    for key in ("face_width", "cup_length", "main_section"):
        if key in built["drive"]:
            data["drive"][key] = built["drive"][key]
    data.update({k: built[k] for k in ("load", "material") if k in built})
    design = design_from_dict(data, "paper-90-common-tangent-loaded")
    ev = dataclasses.replace(evaluations["common-tangent FS tooth"], design=design)
    load = analyse(design, sections=1, steps=1, ev=ev).figures["load"]
    assert load["root_corner_deg"] > 30 and "optimistic" in load["root_stress_note"]
    assert load["root_round_mm"] == pytest.approx(0.56507437, abs=1e-6)        # its concave arc r2
