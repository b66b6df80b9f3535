"""``strainwave compare``'s "checks passed" row marks the designs that pass every check, not the largest count.

The tooth families judge different checks (the involute has a minor-axis tip clearance check, an S-tooth
no double envelope to judge): before, the row starred the largest raw count, so "7 of 9" and "7 of 8"
stood above a design passing all of its 5.
"""

from dataclasses import replace
from pathlib import Path

import pytest

from strainwave.design.files import load_design
from strainwave.design.pipeline import Accuracy, evaluate
from strainwave.outputs.compare import CHECKS_LEGEND, compare_html, markdown_table, table, text_table

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.fixture(scope="module")
def evs():
    return [evaluate(load_design(EXAMPLES / f"{name}.toml"), Accuracy(), sensitivity=False)
            for name in ("paper-90", "paper-90-involute", "paper-90-s-tooth")]


def _checks_row(evs):
    return next(r for r in table(evs) if r["label"] == "checks passed")


def _passing_all(ev):
    """``ev`` with only the checks it passes: every check passes, fewer than the others count."""
    return replace(ev, checks=[c for c in ev.checks if c.passed])


def test_no_design_is_marked_where_none_passes_every_check(evs):
    row = _checks_row(evs)
    assert row["values"] == ["7 of 9", "7 of 8 (2 n/a)", "1 of 7 (2 n/a)"]
    assert row["best"] == []                              # it starred the two 7s


def test_the_design_passing_every_check_is_marked_over_larger_counts(evs):
    s_tooth = _passing_all(evs[2])
    assert all(c.passed for c in s_tooth.checks)
    row = _checks_row(evs[:2] + [s_tooth])
    assert row["values"][2] == "1 of 1 (2 n/a)"
    assert row["best"] == [2]
    # Every design passing every check: nothing stands out (as in every other row).
    assert _checks_row([_passing_all(ev) for ev in evs])["best"] == []


def test_every_table_says_what_the_mark_means(evs):
    assert text_table(evs).splitlines()[-1] == f"* best in the row; {CHECKS_LEGEND}"
    assert markdown_table(evs).splitlines()[-1] == f"Bold: best in the row; {CHECKS_LEGEND}."
    assert "passes every check that applies to it" in compare_html(evs)


def test_design_and_report_count_failures_among_the_checks_that_apply():
    """design's summary and the report count failed checks among those that apply, as compare counts
    passes: the S-curve tooth fails 3 of the 4 that apply (5 n/a); it read "3 of 9" beside compare's
    "1 of 4 (5 n/a)"."""
    from strainwave.cli.main import summary
    from strainwave.design.results import failed_checks_phrase
    ev = evaluate(load_design(EXAMPLES / "paper-90-s-tooth-curve.toml"), sensitivity=False)
    assert failed_checks_phrase(ev.checks) == "3 of the 4 checks that apply fail (5 n/a)"
    assert "  3 of the 4 checks that apply fail (5 n/a): docs/readings.md" in summary(ev)
