"""A pancake drive's dynamic spline (DS) is named the DS in its figures and its report, not the CS.

Every stage evaluates the DS as the CS (design.pancake); before, the figures' legends, titles and axis
labels and the report's text called it "CS" throughout, with one note under each title. Now every
text of a figure of the DS names the DS; a CS evaluation keeps "CS".
"""

import html
import re
from pathlib import Path

import matplotlib.text
import pytest

from strainwave.design.files import load_design
from strainwave.design.pancake import dynamic_spline_design
from strainwave.design.pipeline import Accuracy, evaluate
from strainwave.outputs.plots import FIGURES, NO_MATING_SPLINE, draw
from strainwave.outputs.report import report_html

PANCAKE = Path(__file__).resolve().parent.parent / "examples" / "paper-90-pancake.toml"
CS_WORD = re.compile(r"\bCS\b")


@pytest.fixture(scope="module")
def ds():
    return evaluate(dynamic_spline_design(load_design(PANCAKE)), Accuracy(), sensitivity=False)


def _texts(fig) -> list[str]:
    """Every text the figure shows: titles, axis labels, legends, annotations."""
    return [t.get_text() for t in fig.findobj(matplotlib.text.Text) if t.get_text()]


@pytest.mark.parametrize("name", [n for n, _f in FIGURES if n not in NO_MATING_SPLINE])
def test_figures_of_the_dynamic_spline_name_the_ds(ds, name):
    fig = draw(name, dict(FIGURES)[name], ds)
    texts = _texts(fig)
    assert [t for t in texts if CS_WORD.search(t)] == []
    title, note = fig.get_suptitle().split("\n")
    assert note.startswith("(this is the DS, the pancake drive's dynamic spline")
    # Named in the figure itself, not only in the note under its title.
    assert any(re.search(r"\bDS\b", t) for t in [title] + [t for t in texts if t != fig.get_suptitle()])


def test_the_legends_name_the_ds_profile_and_tip_land(ds):
    labels = {t.get_text() for t in draw("fig5_envelopes", dict(FIGURES)["fig5_envelopes"], ds).legends[0].get_texts()}
    assert "DS profile (outer boundary)" in labels
    composition = dict(FIGURES)["cs_composition"](ds)
    assert "DS tip land" in {t.get_text() for t in composition.axes[0].get_legend().get_texts()}


def test_figures_of_a_circular_spline_keep_cs(example):
    fig = dict(FIGURES)["fig5_envelopes"](example)
    assert "CS profile (outer boundary)" in {t.get_text() for t in fig.legends[0].get_texts()}
    assert not any(re.search(r"\bDS\b", t) for t in _texts(fig))


def test_the_report_of_the_dynamic_spline_names_the_ds(ds):
    text = html.unescape(re.sub(r"<svg.*?</svg>", "", report_html(ds, cutter_teeth=None), flags=re.S))
    for phrase in ("DS teeth Z_D", "CS teeth Z_G", "DS reference radius r_G", "DS tip radius r_aG", "DS root radius",
                   "DS tooth: which FS part forms which zone", "<h3>DS</h3>", "the dynamic spline (DS) of this "
                   "pancake drive", "the dynamic spline (DS) of this pancake drive as the envelope of the moving FS tooth",
                   "One FS tooth in its DS space", "DS, dynamic spline"):
        assert phrase in text, phrase
    # The CS is named only where the text means the drive's circular spline itself (the design's
    # warnings, written by design.advice, are checked in test_polish_units).
    cs_mentions = [m.group(0) for m in re.finditer(r".{0,30}\bCS\b.{0,30}", text.split("Warnings that matter")[0])]
    cs_mentions += [m.group(0) for m in re.finditer(r".{0,30}\bCS\b.{0,30}", text.split("Key figures")[1])]
    assert all(("CS teeth Z_G" in m or "CS, circular spline" in m or "the CS's" in m or "as the CS" in m
                or "CS wall (" in m) for m in cs_mentions), cs_mentions


def test_the_report_scope_names_the_spline_once_in_full(example, ds):
    """The report's scope line names the mating spline in full, once (it read "the CS" for a CS and
    "the DS (the pancake drive's dynamic spline)" for a DS, a second spelling of the introduction's)."""
    from strainwave.outputs.report_sections import scope
    cs_text, ds_text = (html.unescape(scope(ev.design.drive)) for ev in (example, ds))
    assert "the circular spline (CS) as the envelope" in cs_text and "the the" not in cs_text
    assert "the dynamic spline (DS) of this pancake drive as the envelope" in ds_text and "the the" not in ds_text
