"""``strainwave compare`` shows a pancake drive's dynamic spline (DS) beside its CS.

Before, compare evaluated each file once, as its CS, and left the DS (which ``design`` prints) out
without a word. Now a pancake drive gives two columns, the CS and the DS, each with its figures,
checks and JSON evaluation; rows and figures that name the mating spline say "CS / DS".
"""

import json
from pathlib import Path

import pytest

from strainwave.cli.main import main
from strainwave.design.files import load_design
from strainwave.design.pancake import dynamic_spline_design
from strainwave.design.pipeline import evaluate
from strainwave.outputs.compare import profiles_figure, table

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
PANCAKE = EXAMPLES / "paper-90-pancake.toml"
DS_NAME = "paper-90-pancake dynamic spline (Z_D = Z_R = 260)"


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    js = tmp_path_factory.mktemp("compare") / "c.json"
    assert main(["compare", str(EXAMPLES / "paper-90.toml"), str(PANCAKE), "--json", str(js)]) == 0
    return json.loads(js.read_text(encoding="utf-8"))


def test_a_pancake_drive_gives_a_cs_and_a_ds_column(compared):
    assert compared["designs"] == ["paper-90", "paper-90-pancake", DS_NAME]
    cs, ds = compared["evaluations"][1:]
    assert cs["input"]["path"] == ds["input"]["path"] == str(PANCAKE)       # both from the one file
    assert ds["drive"]["circular_spline_teeth"] == 260                      # Z_D = Z_R, the CS's Z_G 262
    assert cs["drive"]["circular_spline_teeth"] == 262


def test_the_ds_column_holds_the_ds_figures(compared):
    # Independently: the DS evaluated by itself (as `design` and `--spline dynamic` do). Its meshing
    # starts at 28.19 deg, the CS's at 62.60: the columns are not copies.
    ds = evaluate(dynamic_spline_design(load_design(PANCAKE)))
    row = next(r for r in compared["table"] if r["label"] == "meshing start")
    assert row["values"][2] == pytest.approx(ds.figures["meshing_start_deg"], abs=1e-9)
    assert row["values"][2] == pytest.approx(28.1861, abs=1e-4)
    assert row["values"][1] == pytest.approx(62.5978, abs=1e-4)
    checks = next(r for r in compared["table"] if r["label"] == "checks passed")
    assert checks["values"][2] == f"{sum(c.passed for c in ds.checks)} of {len(ds.checks)}"


def test_rows_and_profiles_name_the_ds(compared, example):
    labels = [r["label"] for r in compared["table"]]
    assert "CS / DS flank formed by the FS tip corner" in labels
    # A comparison of circular splines only keeps its row as it was (README's table).
    assert "CS flank formed by the FS tip corner" in [r["label"] for r in table([example, example])]
    ds = evaluate(dynamic_spline_design(load_design(PANCAKE)))
    fig = profiles_figure([example, ds])
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert f"{DS_NAME}: DS space" in legend and "paper-90: CS space" in legend
    assert fig.axes[0].get_title().startswith("FS teeth (solid) and CS / DS spaces")
