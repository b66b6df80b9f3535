"""The design procedure: suggest, the paper's loop, the global optimiser (issue 4).

Drives other than the paper's keep its kinematic ratio (r2 - r)/r = 1.8/45 = 0.04, i.e. r = r2/1.04
(the issue's own example, 200/202 m 0.5 with r = 48.08 mm, does the same): the contact depends on
that ratio (paper-notes), so this keeps the drives comparable; r2 - r is then 1.9-6.2 m.
"""

import math

import pytest

from strainwave.cli.main import main
from strainwave.design.files import load_design, paper_example
from strainwave.design.optimise import Settings, assess, optimise_global, paper_loop
from strainwave.design.pipeline import evaluate
from strainwave.design.suggest import suggest_design, write_design

PAPER = paper_example()
PAPER_FIGURES = evaluate(PAPER, sensitivity=False).figures


def drive(zr, zg, m):
    return suggest_design(zr, zg, m, neutral_radius=m * zr / 2 / 1.04).design


def test_suggest_follows_the_rules_and_round_trips(tmp_path):
    s = suggest_design(260, 262, 0.36, neutral_radius=45.0)
    r, m = s.design.rack, 0.36
    assert math.degrees(r.pressure_angle) == 16.0           # ratio 130: middle of 15-17 deg
    assert r.convex_radius == pytest.approx(1.5 * m)
    assert r.concave_radius / r.convex_radius == pytest.approx(1.025, abs=1e-6)
    assert 0.1 <= r.convex_center_shift / m <= 0.3 and 0.1 <= r.concave_center_shift / m <= 0.3
    assert s.design.drive.working_depth == pytest.approx(1.6 * m)
    path = write_design(s.design, tmp_path / "s.toml", s.comments)
    assert load_design(path) == s.design
    text = path.read_text()
    assert "# rho_a = 1.5 m" in text and "middle of the paper's 15-17 deg" in text
    assert load_design(write_design(PAPER, tmp_path / "p.toml")) == PAPER


def test_suggest_cli_refuses_overwrite_and_takes_rim_thickness(tmp_path, capsys):
    out = tmp_path / "start.toml"
    args = ["suggest", "--flexspline-teeth", "200", "--circular-spline-teeth", "202", "--module", "0.5",
            "--rim-thickness", "1.0", "--wave-generator", "cosine", "-o", str(out)]
    assert main(args) == 0
    d = load_design(out)
    assert d.wave_generator.type == "cosine"
    assert d.drive.neutral_radius == pytest.approx(50 - d.rack.addendum - 0.5)
    assert main(args) == 2 and "--force" in capsys.readouterr().err
    assert main(args + ["--force"]) == 0


def test_unbuildable_candidate_is_a_failed_outcome():
    o = assess(PAPER.with_rack(convex_center_shift=0.5, convex_center_offset=None))
    assert not o.built and not o.passed and "DesignError" in o.reason and o.violation == math.inf


def test_paper_loop_from_suggest_passes_every_check(tmp_path):
    start = suggest_design(260, 262, 0.36, neutral_radius=45.0).design
    result = paper_loop(start, progress=False)
    assert result.confirmed.passed, [c for c in result.confirmed.checks if not c.passed]
    assert [s.iteration for s in result.steps] == list(range(1, len(result.steps) + 1))
    assert result.steps[-1].action.startswith("all checks pass")


@pytest.mark.parametrize("start", [PAPER, suggest_design(260, 262, 0.36, neutral_radius=45.0).design],
                         ids=["from-example", "from-suggest"])
def test_global_on_the_paper_drive_beats_the_example(start):
    """At the default budget and seed: a passing design with the example's meshing area and contact or more."""
    result = optimise_global(start, Settings(progress=False))
    f = result.confirmed.figures
    assert result.confirmed.passed, [(c.name, c.value) for c in result.confirmed.checks if not c.passed]
    assert f["meshing_area_percent"] >= PAPER_FIGURES["meshing_area_percent"]
    assert f["contact_percent"] >= PAPER_FIGURES["contact_percent"]
    assert len(result.margins) == 10


def test_global_is_seeded_and_confirms_what_it_returns():
    start = suggest_design(260, 262, 0.36, neutral_radius=45.0).design
    first = optimise_global(start, Settings(max_evaluations=400, progress=False))
    again = optimise_global(start, Settings(max_evaluations=400, progress=False))
    assert again.best.design == first.best.design
    assert first.confirmed.design == first.best.design


@pytest.mark.parametrize("zr, zg, m, budget", [(100, 102, 0.5, 800), (160, 162, 0.4, 1000), (320, 322, 0.25, 400),
                                                (200, 202, 0.5, 2000)])   # the last: the README's workflow
def test_global_on_other_drives_passes_every_check(zr, zg, m, budget):
    result = optimise_global(drive(zr, zg, m), Settings(max_evaluations=budget, progress=False))
    assert result.confirmed.passed, [(c.name, c.value) for c in result.confirmed.checks if not c.passed]


def test_optimise_cli_writes_a_passing_design(tmp_path, capsys):
    start = tmp_path / "start.toml"
    s = suggest_design(260, 262, 0.36, neutral_radius=45.0)
    write_design(s.design, start, s.comments)
    out = tmp_path / "out.toml"
    assert main(["optimise", str(start), "-o", str(out), "--method", "paper", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "before" in text and "after" in text and "no edge contact" in text
    written = load_design(out)
    assert evaluate(written, sensitivity=False).passed
    # A new name, and the file says where it came from.
    assert written.name == f"{s.design.name}-optimised"
    assert f"Derived from design {s.design.name!r}: {start}, SHA-256 " in out.read_text(encoding="utf-8")
    assert main(["optimise", str(start), "-o", str(out), "--method", "paper", "--quiet"]) == 2
