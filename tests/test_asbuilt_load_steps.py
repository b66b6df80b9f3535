"""The load figures' sampling of the generator's turn and their check at half the steps (asbuilt.load_steps)."""

from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest

from strainwave.asbuilt.analysis import analyse, run_turn
from strainwave.asbuilt.load_steps import STEP_CONVERGENCE_TOLERANCE
from strainwave.asbuilt.modify import modified_pair
from strainwave.asbuilt.offsets import Contacts
from strainwave.cli.analyse import summary
from strainwave.design.files import load_design
from strainwave.design.pipeline import evaluate

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90-as-built.toml"


@pytest.fixture(scope="module")
def example():
    design = load_design(EXAMPLE)
    return design, evaluate(design, sensitivity=False)


def _same(a, b) -> bool:
    return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)


def test_the_turn_at_half_the_steps_is_every_other_step_of_the_turn_bit_for_bit(example):
    """The premise of the half-step figures: the table at 4 steps per CS pitch holds the table at 2 as
    its even entries, and the turn at 2 is the even steps of the turn at 4, the ring offsets (5 um CS
    runout) included, every field bit for bit."""
    design, ev = example
    pair = modified_pair(ev)
    w0 = design.drive.max_radial_deformation + design.errors.cam_amplitude
    four, two = run_turn(design, pair, w0, 4), run_turn(design, pair, w0, 2)
    assert four.psi.size == 2 * two.psi.size
    for f in fields(four.table):
        a, b = getattr(four.table, f.name), getattr(two.table, f.name)
        if isinstance(a, Contacts):
            assert all(_same(getattr(a, g.name)[::2], getattr(b, g.name)) for g in fields(a)), f.name
        elif isinstance(a, np.ndarray):
            assert _same(a[::2], b), f.name
    for f in fields(four):
        if isinstance(getattr(four, f.name), np.ndarray):
            assert _same(getattr(four, f.name)[::2], getattr(two, f.name)), f.name


@pytest.fixture(scope="module")
def runs(example):
    """The as-built example analysed at 1, 2 and 4 steps per CS pitch (no sections)."""
    design, ev = example
    return {n: analyse(design, sections=0, steps=n, ev=ev) for n in (1, 2, 4)}


def test_the_figures_at_half_the_steps_are_a_run_at_half_the_steps(runs):
    """At 2 steps the peak tooth load is 513.42 N; every other step of that turn, the turn at 1 step,
    peaks at 496.95 N (3.2 % lower, root stress 214.0 against 210.1 MPa): beyond the tolerance, the
    summary says the peak is not converged. The half-step figures are the 1-step run's (to 1e-9; they
    come out bit for bit). At 4 steps the peak is at a step the 2-step turn shares: the two agree, and
    nothing is said beyond the sampling."""
    one, two, four = (runs[n].load for n in (1, 2, 4))
    assert two["peak_tooth_load_n"] == pytest.approx(513.42, abs=0.01)
    assert two["peak_tooth_load_at_half_steps_n"] == pytest.approx(one["peak_tooth_load_n"], rel=1e-9)
    assert two["root_stress_at_half_steps_mpa"] == pytest.approx(one["root_stress_mpa"], rel=1e-9)
    assert one["peak_tooth_load_n"] == pytest.approx(496.95, abs=0.01)
    change = 1 - one["peak_tooth_load_n"] / two["peak_tooth_load_n"]
    assert two["load_change_from_half_steps"] == pytest.approx(change, rel=1e-9)
    assert change > STEP_CONVERGENCE_TOLERANCE and two["load_peak_moves_at_half_steps"] is True
    assert two["load_step_convergence_tolerance"] == STEP_CONVERGENCE_TOLERANCE
    text = summary(runs[2])
    assert ("the load peak is not converged in the step count: at half the steps (1 per CS pitch) the peak "
            "tooth load reads 496.95 N and its root stress 214.0 MPa, 3.21 % from these, beyond the tolerance "
            "0.5 %: raise --steps") in text
    assert "peak tooth load 513.42 N normal, the largest over the 2 sampled generator steps per CS pitch" in text
    # 4 steps: the same peak as 2, nothing to say beyond the sampling.
    assert (four["load_sampled_steps_per_cs_pitch"], four["load_sampled_generator_angles"]) == (4, 4 * 262)
    assert four["peak_tooth_load_at_half_steps_n"] == four["peak_tooth_load_n"] == two["peak_tooth_load_n"]
    assert four["load_change_from_half_steps"] == 0 and four["load_peak_moves_at_half_steps"] is False
    text = summary(runs[4])
    assert "over the 1048 generator angles of the turn (4 sampled generator steps per CS pitch, --steps)" in text
    assert "(513.42 N at half the steps;" in text and "not converged" not in text
    # 1 step: no turn of half the steps, said so.
    assert one["peak_tooth_load_at_half_steps_n"] is None and one["load_peak_moves_at_half_steps"] is None
    assert "convergence in the step count is not checked: half of 1 step per CS pitch" in summary(runs[1])


def test_the_report_gives_the_load_peak_at_half_the_steps(example):
    """The HTML report's load rows: the peak is named the largest over the sampled steps, and the
    half-step row gives the same sharing's every other step (at 4 steps the peak is the 2-step turn's,
    513.42 N both, so no not-converged remark)."""
    import html
    import re
    from strainwave.outputs.asbuilt_report import asbuilt_section
    text = html.unescape(re.sub(r"<svg.*?</svg>", "", asbuilt_section(example[1]), flags=re.S))
    assert "peak tooth load at 50 N m, the largest over the 4 sampled generator steps per CS pitch" in text
    row = re.search(r"the same at half the steps</t[dh]><td[^>]*>([^<]*)<", text)
    assert row and row.group(1).startswith("513.42 N, root stress 210.1 MPa") and "not converged" not in row.group(1)


@pytest.mark.parametrize("steps, said", [
    (2, "the load peak is not converged in the step count: at half the steps (1 per CS pitch) the peak tooth "
        "load reads 496.95 N and its root stress 214.0 MPa, 3.21 % from these, beyond the tolerance 0.5 %: "
        "raise --steps"),
    (1, "the load peak's convergence in the step count is not checked: half of 1 step per CS pitch is no whole "
        "step count (an even --steps gives the check)"),
])
def test_the_report_says_what_the_summary_says_of_the_half_steps(runs, example, monkeypatch, steps, said):
    """The report's half-step row and the summary's note are one text (half_steps_note): at 2 steps the
    peak is not converged, at 1 the check is not made (the report had its own shorter wording of each)."""
    import html
    import re
    import strainwave.asbuilt.analysis
    import strainwave.outputs.asbuilt_plots
    from strainwave.outputs.asbuilt_report import asbuilt_section
    # The report analyses at the default steps: here it is handed the run at ``steps``, without its plots.
    monkeypatch.setattr(strainwave.asbuilt.analysis, "analyse", lambda design, ev: runs[steps])
    monkeypatch.setattr(strainwave.outputs.asbuilt_plots, "figures", lambda result: [])
    text = html.unescape(asbuilt_section(example[1]))
    row = re.search(r"the same at half the steps</t[dh]><td[^>]*>([^<]*)<", text)
    assert row and row.group(1) == said
    assert f"  note: {said}" in summary(runs[steps])
