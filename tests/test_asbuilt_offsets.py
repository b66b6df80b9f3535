"""The ring offsets over each flank's candidate contacts (asbuilt/offsets.py) and solved exactly at every
step (asbuilt/exact.py, ``strainwave analyse --offsets exact``), on the as-built example (2 um short
cam, 5 um CS runout): near the major axis its teeth touch on the FS addendum and dedendum nearly at
once, and the runout makes another FS point close first than the table's (docs/asbuilt.md)."""

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from strainwave.asbuilt.analysis import _gear, analyse, run_turn
from strainwave.asbuilt.modify import modified_pair
from strainwave.asbuilt.pose import cs_offset, ideal_output
from strainwave.asbuilt.carrying import carrying_points
from strainwave.asbuilt.solver import flank_clearance
from strainwave.asbuilt.turn import RADIAL_LEVER_FRACTION
from strainwave.design.files import load_design
from strainwave.design.pipeline import evaluate

ARCSEC = math.degrees(1.0) * 3600
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90-as-built.toml"


@pytest.fixture(scope="module")
def example():
    d = load_design(EXAMPLE)
    pair = modified_pair(evaluate(d, sensitivity=False))
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    return d, pair, w0, _gear(d, pair, w0)


def _scanned_closing(gear, d, psi, tooth, lo, hi, points=2001):
    """Brute force: the first output turn (rad) in [lo, hi] at which the tooth's right flank, with the
    ring offset at generator angle ``psi``, has a torque-carrying sample inside the CS (the carrying
    samples taken at each angle), scanned, then scanned again around it, to 1e-3 arcsec."""
    body = 2 * math.pi * tooth / d.drive.flexspline_teeth + ideal_output(psi, d.drive)
    min_lever = RADIAL_LEVER_FRACTION * d.drive.cs_pitch_radius
    for _ in range(3):
        x = np.linspace(lo, hi, points)
        n = x.size
        args = (gear, np.full(n, body), np.full(n, psi), np.broadcast_to(cs_offset(d.errors, [psi]), (n, 2)), False)
        g = flank_clearance(*args, x, carrying=carrying_points(*args, x, min_lever))[0]
        k = int(np.nonzero(g <= 0)[0][0])
        lo, hi = x[k - 1], x[k]
    return hi


def test_a_tooth_whose_contact_the_offset_moves_closes_at_the_other_point(example):
    """Tooth 116 at WG 157.3 deg (step 229 of a 2-step turn, the TE+ peak): its table contact is FS
    sample 98, but with the runout sample 199 closes first, at -16.14 arcsec (brute force); the
    model moved the table contact alone and said -11.48. Now within 0.05 arcsec."""
    d, pair, w0, gear = example
    turn = run_turn(d, pair, w0, 2)
    row, tooth = 229, 116
    assert math.degrees(turn.psi[row]) == pytest.approx(157.328, abs=1e-3)
    scanned = _scanned_closing(gear, d, turn.psi[row], tooth, -30 / ARCSEC, 0.0)
    assert scanned * ARCSEC == pytest.approx(-16.14, abs=0.01)
    assert turn.plus[row, tooth] * ARCSEC == pytest.approx(scanned * ARCSEC, abs=0.05)


def test_the_offsets_first_order_te_follows_the_exact_solves_at_every_step_near_its_extremes(example):
    """The first-order TE+ and TE- of a 1-step turn against the turn solved exactly (exact_turn, the
    --offsets exact mode) at every step within 6 of each sampled extreme (52 steps): within 0.25
    arcsec (before the candidate contacts: 4.60 at the TE+ peak), and the exact solves find every
    tooth the model closes there but the ones the check counts as jammed."""
    from strainwave.asbuilt.exact import exact_turn
    d, pair, w0, gear = example
    turn = run_turn(d, pair, w0, 1)
    ends = [np.argmax(turn.drive), np.argmin(turn.drive), np.argmax(turn.reverse), np.argmin(turn.reverse)]
    rows = np.unique(np.mod(np.array(ends)[:, None] + np.arange(-6, 7), turn.psi.size))
    part = replace(turn, psi=turn.psi[rows], plus=turn.plus[rows], minus=turn.minus[rows],
                   lever_plus=turn.lever_plus[rows], lever_minus=turn.lever_minus[rows])
    exact, jammed = exact_turn(gear, d.drive, d.errors, part)
    assert np.max(np.abs(exact.drive - turn.drive[rows])) * ARCSEC < 0.25
    assert np.max(np.abs(exact.reverse - turn.reverse[rows])) * ARCSEC < 0.25
    assert jammed < 0.01 * np.isfinite(part.plus).sum()


def test_exact_offsets_close_the_moved_tooth_where_the_brute_force_does(example):
    """exact_turn's closing of tooth 116 at WG 157.3 deg against the brute-force scan, to the search's
    1e-11 mm (about 0.002 arcsec over the sampled clearance)."""
    from strainwave.asbuilt.exact import exact_turn
    d, pair, w0, gear = example
    turn = run_turn(d, pair, w0, 2)
    row, tooth = 229, 116
    part = replace(turn, psi=turn.psi[row:row + 1], plus=turn.plus[row:row + 1], minus=turn.minus[row:row + 1],
                   lever_plus=turn.lever_plus[row:row + 1], lever_minus=turn.lever_minus[row:row + 1])
    exact = exact_turn(gear, d.drive, d.errors, part)[0]
    scanned = _scanned_closing(gear, d, turn.psi[row], tooth, -30 / ARCSEC, 0.0)
    assert exact.plus[0, tooth] * ARCSEC == pytest.approx(scanned * ARCSEC, abs=0.005)


def test_a_contact_the_offset_brings_forward_closes_the_flank_with_its_own_lever():
    """offset_closings over two contacts: the first (delta 0, lever 40) moves by G . d / L, the second
    (open by 0.4 um: delta 1e-5, lever 44, G = -1 along y) closes first under d = (0, 1 um): at
    1e-5 - 1e-3 / 44 rad, with its lever; the left flank (mirrored) likewise with the signs turned."""
    from strainwave.asbuilt.offsets import Contacts, offset_closings
    grad = np.zeros((1, 3, 2, 2))
    grad[0, 0, 1] = -0.2
    grad[0, 1, 1] = -1.0

    def unbounded(delta, lever):
        # Contacts whose regime has no bound (no FS tip corner near the CS tip circle).
        return Contacts(delta, lever, grad, np.full(delta.shape, np.inf), np.zeros(delta.shape + (2,)))

    contacts = unbounded(np.array([[0.0, 1e-5, np.nan]]), np.array([[40.0, 44.0, np.nan]]))
    d = np.array([[0.0, 1e-3]])
    delta, lever = offset_closings(contacts, np.zeros(1), d, False)
    assert delta[0] == pytest.approx(1e-5 - 1e-3 / 44, rel=1e-12) and lever[0] == 44.0
    # Without the offset the first contact closes first.
    delta, lever = offset_closings(contacts, np.zeros(1), np.zeros((1, 2)), False)
    assert delta[0] == 0.0 and lever[0] == 40.0
    mirrored = unbounded(-contacts.delta, contacts.lever)
    delta, lever = offset_closings(mirrored, np.zeros(1), d, True)
    assert delta[0] == pytest.approx(-(1e-5 - 1e-3 / 44), rel=1e-12) and lever[0] == 44.0
    # The offset turned with the tooth (turn = pi / 2): d along y of this tooth is -x of the table's,
    # where the gradients are 0: both contacts stay where they close without it.
    delta, lever = offset_closings(contacts, np.full(1, math.pi / 2), d, False)
    assert delta[0] == pytest.approx(0.0, abs=1e-15) and lever[0] == 40.0
    none = unbounded(np.full((1, 3), np.nan), np.full((1, 3), np.nan))
    assert np.isnan(offset_closings(none, np.zeros(1), d, False)[0][0])


def test_offsets_exact_on_the_command_line_records_its_mode(tmp_path, monkeypatch, capsys):
    """--offsets exact: the turn solved by exact_turn (here a stand-in that returns the model's turn,
    so that the test is quick; exact_turn itself is tested above), the TE p-p that of the samples, the
    JSON records the mode and no first-order check; a mode that is not one is refused in one line
    naming --offsets, exit code 2."""
    import strainwave.asbuilt.analysis as analysis
    from strainwave.cli.main import main
    calls = []

    def stand_in(gear, drive, errors, turn):
        calls.append(turn.psi.size)
        return turn, 3

    monkeypatch.setattr(analysis, "exact_turn", stand_in)
    out = tmp_path / "exact.json"
    args = ["analyse", str(EXAMPLE), "--steps", "1", "--torque", "0", "--sections", "1", "--json", str(out)]
    assert main(args + ["--offsets", "exact"]) == 0
    text = capsys.readouterr().out
    f = json.loads(out.read_text())["figures"]
    assert calls == [262]
    assert f["offsets_mode"] == "exact" and f["offsets_first_order"] is False and "offset_model_check" not in f
    assert f["offsets_exact_teeth_not_closing"] == 3
    assert f["transmission_error_pp_arcsec"] == pytest.approx(f["transmission_error_pp_sampled_arcsec"], abs=1e-9)
    assert "solved exactly at every generator step" in text and "at the samples (exact offsets)" in text
    assert "3 tooth closings of the first-order model not found" in text and "UNRELIABLE" not in text
    with pytest.raises(SystemExit) as stop:
        main(args + ["--offsets", "second-order"])
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--offsets" in err and "second-order" in err
    # The first-order run records its mode; a design without offsets has none.
    assert main(args[:-2] + ["--json", str(out), "--force"]) == 0
    assert json.loads(out.read_text())["figures"]["offsets_mode"] == "first-order"
    d = load_design(EXAMPLE)
    plain = analyse(replace(d, errors=replace(d.errors, cs_runout=0.0)), torque_nm=0.0, sections=1, steps=1,
                    offsets="exact").figures
    assert plain["offsets_mode"] is None and calls == [262]


def test_offsets_exact_sections_report_their_own_closings_not_found(monkeypatch, capsys):
    """--offsets exact over three face-width sections: each section's exact solve reports how many of
    its model's closings it did not find (the stand-in: 1 for the main section, solved first, then 2
    and 3), in the JSON rows and in the sections table; run_turn stays first order."""
    import strainwave.asbuilt.analysis as analysis
    from strainwave.cli.analyse import section_lines
    calls = []

    def stand_in(gear, drive, errors, turn):
        calls.append(turn.psi.size)
        return turn, len(calls)

    monkeypatch.setattr(analysis, "exact_turn", stand_in)
    result = analyse(load_design(EXAMPLE), torque_nm=0.0, sections=3, steps=1, offsets="exact")
    assert len(calls) == 3
    counts = {s["main"]: s["offsets_exact_teeth_not_closing"] for s in result.sections if s["main"]}
    assert counts == {True: 1}
    assert sorted(s["offsets_exact_teeth_not_closing"] for s in result.sections) == [1, 2, 3]
    table = "\n".join(section_lines(result, 3))
    assert "(2 exact closings not found)" in table and "(3 exact closings not found)" in table
    assert "(1 exact closing not found)" in table
    first = analyse(load_design(EXAMPLE), torque_nm=0.0, sections=3, steps=1)
    assert len(calls) == 3 and all("offsets_exact_teeth_not_closing" not in s for s in first.sections)


def test_the_table_screen_widens_by_three_offset_sizes():
    """A position open by c_f closes first under a ring offset of size s only if c_f - s < 2 (c_n + s)
    (the nearest's c_n within half the screen, levers within 2x): the screen keeps positions to
    screen + 3 s. 0.035 mm is beyond the 0.03 mm screen, within it widened by a 5 um offset; 0.05 is
    beyond both; with no offset the screen is as before."""
    from strainwave.asbuilt.turn import _screened
    c0 = np.array([0.01, 0.035, 0.05, np.inf])
    assert _screened(c0, 0.03, 0.005).tolist() == [0, 1]
    assert _screened(c0, 0.03).tolist() == [0]
    # The nearest beyond half the screen: which closes first is not known, every position is solved.
    assert _screened(c0 + 0.006, 0.03, 0.005).tolist() == [0, 1, 2]




def test_the_offset_gradients_finest_step_is_above_the_walls_noise(example, monkeypatch):
    """levers.MIN_OFFSET_STEP rests on WALL_NOISE, the CS wall's interpolation noise in a clearance.
    Measured here where it matters: at the second contacts of the load sharing whose gradient the
    example's table refines down to the finest step (near a crease or a corner of the wall), as the residual of straight lines
    fitted over 1e-6 mm of ring offset (11 points), each contact's median window (one across the
    feature is a kink, not noise). All stay within WALL_NOISE (1.6e-9 mm the largest, 1.7e-10 the
    median over the 171 such contacts of the whole analysis), so at the finest step noise alone moves
    the two steps' gradients apart by at most half of GRADIENT_AGREEMENT. (The bound first stated,
    3e-8 mm, would have read 4.8 %, and let noise pick the step.)"""
    import inspect

    from strainwave.asbuilt import levers
    from strainwave.asbuilt.contacts import table_contacts
    from strainwave.asbuilt.levers import MIN_OFFSET_STEP, OFFSET_STEP_SHRINK, WALL_NOISE

    d, pair, w0, gear = example
    finest = inspect.signature(levers.contact_rates).parameters["h_offset"].default
    while finest / OFFSET_STEP_SHRINK >= MIN_OFFSET_STEP:
        finest /= OFFSET_STEP_SHRINK
    # The schedule the noise bound allows (MIN_OFFSET_STEP is derived from WALL_NOISE and the agreement):
    # 1e-4 .. 1.6e-6 mm, the finest step the measurement below must hold at.
    assert finest == pytest.approx(1e-4 / OFFSET_STEP_SHRINK ** 3)

    seen, clearance = [], levers.local_clearance

    def spy(gear_, body, psi, offset, mirror, delta, points):
        seen.append((body, psi, offset, mirror, delta, points))
        return clearance(gear_, body, psi, offset, mirror, delta, points)

    monkeypatch.setattr(levers, "local_clearance", spy)
    table = run_turn(d, pair, w0, 4).table
    seen.clear()
    table_contacts(pair, gear, table, np.nonzero(np.isfinite(table.plus))[0])
    monkeypatch.undo()
    # The finest step's calls: their offsets lie that far from a base call's (the ring offset of the
    # table is zero), along one axis.
    finest_calls = [c for c in seen if c[2].size and np.allclose(np.abs(c[2]).sum(axis=1), finest, rtol=1e-9)]
    assert finest_calls, "the turn refined no gradient to the finest step"
    t = np.linspace(0.0, 1e-5, 101)
    windows = np.lib.stride_tricks.sliding_window_view(np.arange(t.size), 11)[::5]
    medians = []
    for body, psi, offset, mirror, delta, points in finest_calls:
        for i in range(body.size):
            shift = np.outer(t, np.sign(offset[i]))
            n = np.ones(t.size)
            c = clearance(gear, body[i] * n, psi[i] * n, shift, mirror, delta[i] * n,
                          np.broadcast_to(points[i], (t.size,) + points[i].shape))
            line = [np.polynomial.polynomial.polyfit(t[w], c[w], 1) for w in windows]
            medians.append(np.median([np.max(np.abs(c[w] - np.polynomial.polynomial.polyval(t[w], f)))
                                      for w, f in zip(windows, line)]))
    assert len(medians) >= 5
    assert max(medians) <= WALL_NOISE
