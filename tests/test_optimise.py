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
from strainwave.design.optimise.candidates import closeness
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


def test_a_suggested_root_round_does_not_pass_on_a_knife_edge(tmp_path):
    """The root round suggest chooses e_f for keeps more over R_f > 0.4 m than the knife-edge share the
    design warns under (its comment said 10 %, exactly that share, and the file written, lengths rounded,
    was warned of: R_f 0.219999 mm over 0.2 on the 200/202 drive of m = 0.5)."""
    from strainwave.design.advice import KNIFE_EDGE_SHARE
    s = suggest_design(200, 202, 0.5, neutral_radius=48.08)
    ev = evaluate(load_design(write_design(s.design, tmp_path / "s.toml", s.comments)), sensitivity=False)
    (root,) = [c for c in ev.checks if c.name == "root round R_f"]
    assert root.passed and root.value - 0.2 > 1.4 * KNIFE_EDGE_SHARE * 0.2
    assert not [w for w in ev.warnings if "knife edge" in w and "R_f" in w]
    assert "keeps 15 % over the rule R_f > 0.4 m" in (tmp_path / "s.toml").read_text()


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


def test_suggest_writes_only_a_design_that_can_be_built(tmp_path, capsys):
    # w_0 = 0.6 mm on a drive whose m (Z_G - Z_R)/2 is 0.3 mm: the CS wall jumps past r_aG, so the
    # pipeline cannot build it. One line naming the option the user typed, exit 2, nothing written.
    out = tmp_path / "s.toml"
    assert main(["suggest", "--flexspline-teeth", "200", "--circular-spline-teeth", "202", "--module", "0.3",
                 "--neutral-radius", "29.3", "--max-radial-deformation", "0.6", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("strainwave: error: --max-radial-deformation (drive.max_radial_deformation)")
    assert not out.exists()
    assert main(["suggest", "--flexspline-teeth", "200", "--circular-spline-teeth", "202", "--module", "0.5",
                 "--neutral-radius", "50", "-o", str(out)]) == 2
    assert "--neutral-radius or --rim-thickness (drive.neutral_radius)" in capsys.readouterr().err


def test_unbuildable_candidate_is_a_failed_outcome():
    o = assess(PAPER.with_rack(convex_center_shift=0.5, convex_center_offset=None))
    assert not o.built and not o.passed and "DesignError" in o.reason and o.violation == math.inf


def test_paper_loop_reports_every_iteration_and_never_ends_worse():
    # With the exact checks (issue 8: containment to 5e-5 mm, exact edge contact) the passing band of
    # the paper's loop at a_0 = 16 deg is narrower than its e_a resolution; the loop must still end on
    # the least violating design it saw, with every iteration reported.
    start = suggest_design(260, 262, 0.36, neutral_radius=45.0).design
    result = paper_loop(start, progress=False, max_iterations=40)
    assert [s.iteration for s in result.steps] == list(range(1, len(result.steps) + 1))
    assert closeness(result.best) <= closeness(result.start)
    assert result.confirmed.design == result.best.design


def test_global_is_seeded_confirms_and_reports_robustness():
    start = suggest_design(260, 262, 0.36, neutral_radius=45.0).design
    settings = Settings(max_evaluations=30, progress=False, confirm=1, polish=0, robustness_margins=False)
    first = optimise_global(start, settings)
    again = optimise_global(start, settings)
    assert again.best.design == first.best.design
    assert first.confirmed.design == first.best.design
    # Each free parameter moved alone by +-its tolerance (1 um, 0.01 deg), at the default accuracy.
    rob = first.robustness
    assert len(rob.margins) == 10 and {m.tolerance for m in rob.margins} == {1e-3, 0.01}
    assert ("NOT robust" in rob.summary()) == (not rob.robust)


def test_robustness_margins_bracket_the_flip():
    from strainwave.design.optimise.robustness import _failing, _moved, robustness
    from strainwave.design.pipeline import Accuracy
    # The example fails containment and edge contact at every small move: no margin in any direction.
    rob = robustness(PAPER, ("convex_center_shift",), margins=True, accuracy=Accuracy().refined(0.5))
    assert not rob.robust and all(m.margin == 0.0 and m.failing for m in rob.margins)
    assert _failing(_moved(PAPER, "convex_center_shift", 1e-3), Accuracy().refined(0.5))


def test_optimise_cli_says_whether_and_how_robustly_it_passes(tmp_path, capsys):
    start = tmp_path / "start.toml"
    s = suggest_design(260, 262, 0.36, neutral_radius=45.0)
    write_design(s.design, start, s.comments)
    out = tmp_path / "out.toml"
    code = main(["optimise", str(start), "-o", str(out), "--max-evaluations", "20", "--quiet"])
    text = capsys.readouterr().out
    passed = evaluate(load_design(out), sensitivity=False).passed
    assert code == (0 if passed else 3)
    assert "before" in text and "after" in text and "no edge contact" in text and "Robustness" in text
    assert ("all checks pass" if passed else "NOT all checks pass") in out.read_text()
    # A new name, and the file says where it came from.
    assert load_design(out).name == f"{s.design.name}-optimised"
    assert f"Derived from design {s.design.name!r}: {start}, SHA-256 " in out.read_text(encoding="utf-8")
    # ... and records it as data: the report's provenance prints it.
    from strainwave.outputs.report import report_html
    origin = load_design(out).origin
    assert origin.startswith(f"{s.design.name} (start.toml, SHA-256 ") and "strainwave optimise --method global" in origin
    assert "<th>derived from</th><td>" + origin.replace("'", "&#x27;") in report_html(
        evaluate(load_design(out), sensitivity=False))
    capsys.readouterr()
    main(["design", str(out), "--json", str(tmp_path / "out.json")])
    assert f"  derived from {origin}" in capsys.readouterr().out.splitlines()[1]
    import json
    assert json.loads((tmp_path / "out.json").read_text(encoding="utf-8"))["derived_from"] == origin
    assert main(["optimise", str(start), "-o", str(out), "--method", "paper", "--quiet"]) == 2


def test_max_evaluations_is_a_hard_cap_and_the_counts_agree(tmp_path, capsys, monkeypatch):
    # Issue 13: a budget of 20 ran 240 evaluations. Count every evaluation the command makes, at
    # every accuracy, by wrapping the pipeline's evaluate wherever the optimiser imported it.
    import importlib
    import re
    import strainwave.design.pipeline as pipeline
    modules = [importlib.import_module(f"strainwave.design.optimise.{name}")
               for name in ("candidates", "global_search", "paper", "robustness")]
    calls = []
    real = pipeline.evaluate

    def counted(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)
    for module in modules + [pipeline]:
        monkeypatch.setattr(module, "evaluate", counted)
    start = tmp_path / "start.toml"
    write_design(suggest_design(260, 262, 0.36, neutral_radius=45.0).design, start)
    for method in ("global", "paper"):
        calls.clear()
        code = main(["optimise", str(start), "-o", str(tmp_path / f"{method}.toml"), "--max-evaluations", "20",
                     "--method", method])
        captured = capsys.readouterr()
        assert code in (0, 3)
        reported = int(re.search(r"(\d+) evaluations \(at most 20", captured.out).group(1))
        assert len(calls) == reported <= 20
        counts = [int(c) for c in re.findall(r"^\[ *(\d+)/20 ", captured.err, re.M)]
        assert counts and counts == sorted(counts) and max(counts) <= reported
        if method == "global":
            assert counts[-1] == reported           # the last progress line is the final count
        assert f"{reported} evaluations)." in (tmp_path / f"{method}.toml").read_text()
        lines = (captured.out + captured.err).splitlines()
        assert max(len(line) for line in lines) <= 100
        # Lengths in modules read "0.295 m_n", never a bare "m" that reads as metres.
        assert not [line for line in lines if re.search(r"\d m\b(?!_)", line)]


def test_robustness_measures_margins_far_below_the_tolerance():
    # A fake judge: the design fails once e_a has moved by more than 0.03 um up or 0.2 um down, or
    # a_0 by more than 0.05 deg; the margins must bracket those flips even though the first (1 um)
    # fails at the tolerance already.
    from strainwave.design.optimise.robustness import Tolerances, robustness
    e0, a0 = PAPER.rack.convex_center_shift, PAPER.rack.pressure_angle

    def judge(d):
        de = d.rack.convex_center_shift - e0
        da = math.degrees(d.rack.pressure_angle - a0)
        return "E_A contains E_D" if de > 3e-5 or de < -2e-4 or abs(da) > 0.05 else ""
    rob = robustness(PAPER, ("convex_center_shift", "pressure_angle"), Tolerances(), failing=judge)
    got = {(m.symbol, m.sign): m for m in rob.margins}
    assert not rob.robust and not got["e_a", 1].passes_at_tolerance and got["a_0", 1].passes_at_tolerance
    # Halving from 1 um finds 0.0156-0.0313 um passing, three bisections bracket 0.03 um to 2 nm.
    assert 3e-5 - 2.1e-6 <= got["e_a", 1].margin <= 3e-5
    assert 2e-4 - 1.6e-5 <= got["e_a", -1].margin <= 2e-4
    # Doubling: 0.04 deg passes, 0.08 fails; three bisections: to 0.005 deg.
    assert 0.05 - 0.005 - 1e-9 <= got["a_0", 1].margin <= 0.05 and got["a_0", 1].failing == "E_A contains E_D"
    assert "weakest direction is e_a +" in rob.summary()


def test_robustness_table_writes_a_margin_below_the_smallest_move_as_such():
    """A margin of 0 meant "the smallest move tried (0.0156 um) already fails"; the table printed 0."""
    from strainwave.cli.optimise import robustness_table
    from strainwave.design.optimise.robustness import Margin, Robustness, Tolerances
    failing = Margin("convex_center_shift", "e_a", -1, "mm", 1e-3, False, 0.0, "no edge contact",
                     smallest_failing=1.5625e-5)
    passing = Margin("convex_radius", "rho_a", +1, "mm", 1e-3, False, 1.95e-5, "no edge contact")
    table = robustness_table(Robustness((failing, passing), Tolerances()))
    assert "e_a -             1 um   NO < 0.0156 um   no edge contact" in table
    assert "rho_a +           1 um   NO   0.0195 um   no edge contact" in table
