"""The transmission error's extremes refined between the generator's samples (asbuilt.extremes)."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from strainwave.asbuilt.analysis import _gear, run_turn
from strainwave.asbuilt.extremes import _curve, extremes
from strainwave.asbuilt.modify import modified_pair
from strainwave.design.files import load_design
from strainwave.design.pipeline import evaluate

ARCSEC = math.degrees(1.0) * 3600
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90-as-built.toml"


def _drive(**errors):
    d = load_design(EXAMPLE)          # its 10 um root clearance kept, its errors replaced
    d = replace(d, errors=replace(d.errors, cam_amplitude=0.0, cs_runout=0.0, **errors))
    pair = modified_pair(replace(evaluate(d, sensitivity=False), design=d))
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    return d, pair, w0, _gear(d, pair, w0)


@pytest.fixture(scope="module")
def wg_runout():
    """5 um of WG runout alone: a TE that is smooth at its extremes (a peak where the first contact
    passes from one tooth to the next, a smooth valley)."""
    d, pair, w0, gear = _drive(wg_runout=0.005)
    out = {}
    for steps in (2, 4, 8):
        turn = run_turn(d, pair, w0, steps)
        out[steps] = (turn, extremes(gear, d.drive, d.errors, turn, False))
    return d, pair, gear, out


def test_refined_te_pp_does_not_move_with_the_step_count(wg_runout):
    """The sampled p-p read 0.1890 / 0.1890 / 0.3286 arcsec at 2 / 4 / 8 steps; refined between the
    samples it is 0.51786 / 0.51782 / 0.51796 (the zoom's bracket at 2 steps is twice as wide)."""
    _, _, _, out = wg_runout
    pp = {steps: (top.value - bottom.value) * ARCSEC for steps, (_, (top, bottom)) in out.items()}
    sampled = {steps: float(np.ptp(turn.drive)) * ARCSEC for steps, (turn, _) in out.items()}
    assert max(pp.values()) - min(pp.values()) < 0.001
    assert max(sampled.values()) - min(sampled.values()) > 0.1        # what the figure was
    for steps, (turn, (top, bottom)) in out.items():
        assert top.refined and bottom.refined
        assert top.value >= turn.drive.max() and bottom.value <= turn.drive.min()


def test_refined_te_peak_is_the_peak_of_a_dense_scan(wg_runout):
    """Brute force: TE+ on 201 generator angles across the refined peak's bracket at 4 steps, over every
    tooth within 2 um of closing first at its samples (not only the solver's candidates), peaks
    within the scan's resolution (spacing times the TE's slope there, under 0.003 arcsec) of the
    refined value, never above it."""
    d, pair, gear, out = wg_runout
    turn, (top, _) = out[4]
    h = 2 * math.pi / turn.psi.size
    k = int(np.argmin(np.abs(turn.psi - top.psi)))
    rows = np.mod(k + np.arange(-2, 3), turn.psi.size)
    near = (turn.plus[rows] - turn.drive[rows, None]) * turn.lever_plus[rows] <= 0.002
    teeth = np.nonzero(near.any(axis=0))[0]
    psi = np.linspace(top.psi - h, top.psi + h, 201)
    scan = _curve(gear, d.drive, d.errors, False, psi[None, :], teeth[None, :])[0]
    assert teeth.size > 6
    assert scan.max() <= top.value + 1e-12
    assert (top.value - scan.max()) * ARCSEC < 0.003


def test_an_extreme_at_a_jump_of_the_te_is_the_tes_limit_there(monkeypatch):
    """On the as-built example the smallest TE+ lies where a tooth's closing jumps. The jump is the one of
    a tooth entering the mesh: the right flank closes by its FS tip corner on the CS flank beside the
    CS tip corner (lever 34.7 mm/rad) while the corner lies radially beyond the CS tip circle, and not
    at all once it passes under it (the FS tip clears the CS tip: a radial touch at most). The
    smallest TE+ is the limit of the curve at that end of tooth 96's branch, -37.7236 arcsec at WG
    69.675 deg, at 1, 2, 4 and 8 steps alike; the sampled extreme stood there before (-37.3568 at 1 and
    2 steps, -37.6696 at 4 and 8: the p-p 24.9153 / 24.9154 / 25.2282 / 25.2282, now 25.2821 / 25.2822 /
    25.2822 / 25.2822). Brute force: a scan of 2001 generator angles over +-1e-5 rad comes within
    1e-4 arcsec of it, never more than that below it, and steps by more than 1 arcsec across the jump.

    The largest is refined on a smooth rise (it was not before the corner's margin beyond the CS tip
    circle bounded the contact, offsets.offset_closings): there the runout pulls the corner inside the
    circle, and tooth 38's branch ends at WG 168.89 deg (phi 62.43 deg), where the exact solve ends it
    (open at 168.875, -12.856 arcsec at 168.90), not at the ideal pose's phi 62.71 deg (WG 168.61, where
    the model read -12.89 arcsec and the exact solve no closing). So tooth 124 still closes first at
    WG 168.66 deg, and the largest, -12.441 arcsec at WG 168.80 deg, lies on its smooth rise."""
    from strainwave.asbuilt import extremes as ex

    d = load_design(EXAMPLE)
    pair = modified_pair(evaluate(d, sensitivity=False))
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    gear = _gear(d, pair, w0)
    turn = run_turn(d, pair, w0, 4)
    calls = []
    solve = ex.solve_positions
    monkeypatch.setattr(ex, "solve_positions", lambda *a: calls.append(a[2].size) or solve(*a))
    top, bottom = extremes(gear, d.drive, d.errors, turn, False)
    # Two zooms (the sampled extremes, then every bracket within reach), each its rounds' solves and
    # the jump test.
    assert len(calls) == 2 * (ex.ZOOM_ROUNDS + 1)
    assert top.refined and not top.at_jump
    assert top.value * ARCSEC == pytest.approx(-12.441, abs=0.005)
    assert math.degrees(top.psi) == pytest.approx(168.80, abs=0.01)
    after = int(np.argmin(np.abs(turn.psi - math.radians(168.66))))
    assert np.isnan(turn.plus[after, 38]) and int(np.nanargmin(turn.plus[after])) == 124
    # Tooth 38's branch ends between WG 168.88 and 168.90 deg, as the exact solve's does.
    ends = _curve(gear, d.drive, d.errors, False, np.radians([[168.88, 168.90]]),
                  np.array([[38]]))[0]
    assert np.isnan(ends[0]) and ends[1] * ARCSEC == pytest.approx(-12.93, abs=0.02)
    assert bottom.refined and bottom.at_jump
    assert bottom.value * ARCSEC == pytest.approx(-37.7236, abs=1e-4)
    assert math.degrees(bottom.psi) == pytest.approx(69.675, abs=1e-3)
    assert (turn.drive.min() - bottom.value) * ARCSEC > 0.05        # below every sample
    k = int(np.argmin(np.abs(turn.psi - bottom.psi)))
    teeth = np.nonzero(((turn.plus[k - 1:k + 2] - turn.drive[k - 1:k + 2, None]) <= 5e-6).any(axis=0))[0]
    psi = np.linspace(bottom.psi - 1e-5, bottom.psi + 1e-5, 2001)
    scan = _curve(gear, d.drive, d.errors, False, psi[None, :], teeth[None, :])[0]
    assert abs(np.nanmin(scan) - bottom.value) * ARCSEC < 1e-4
    assert np.nanmax(np.abs(np.diff(scan))) * ARCSEC > 1.0       # a jump, not a slope


def test_brackets_zoomed_together_are_the_zooms_one_by_one(wg_runout, monkeypatch):
    """The searches' brackets are zoomed together (asbuilt.extremes._zoom), one solve a round, each
    tooth position solved once: the extreme, its angle and the jump test come out bit for bit as a
    zoom of that bracket alone over every one of its samples (maximise_zoom on _curve, as the extremes
    were refined one bracket at a time before), and the rounds after the first solve 7 of their 9
    samples or fewer (a round's ends are the last round's samples beside its best), each on the
    bracket's own teeth (not the padded ones)."""
    from strainwave.asbuilt import extremes as ex
    from strainwave.meshing.roots import maximise_zoom

    d, pair, gear, out = wg_runout
    turn = out[4][0]
    k_top, k_low = int(np.argmax(turn.drive)), int(np.argmin(turn.drive))
    brackets = [(1.0, k_top), (-1.0, k_low), (1.0, (k_top + 7) % turn.psi.size)]
    sizes = []
    solve = ex.solve_positions
    monkeypatch.setattr(ex, "solve_positions", lambda *a: sizes.append(a[2].size) or solve(*a))
    together = ex._zoom(gear, d.drive, d.errors, turn, turn.plus, False, brackets)
    monkeypatch.setattr(ex, "solve_positions", solve)
    h = 2 * math.pi / turn.psi.size
    own = 0
    for sense, k in brackets:
        rows = np.mod(k + np.arange(-1, 2), turn.psi.size)
        first = np.nanargmin(turn.plus[rows], axis=1)
        teeth = np.unique(np.mod(first[:, None] + np.arange(-1, 2), d.drive.flexspline_teeth))[None, :]
        own += teeth.size

        def value(x, sel):
            return sense * _curve(gear, d.drive, d.errors, False, x, teeth)

        x, fx = maximise_zoom(value, turn.psi[k] - h, turn.psi[k] + h, points=ex.ZOOM_POINTS, rounds=ex.ZOOM_ROUNDS)
        probe = 2 * h / ((ex.ZOOM_POINTS - 1) / 2) ** ex.ZOOM_ROUNDS
        side = value(np.array([[x[0] - probe, x[0] + probe]]), None)
        assert together[sense, k] == (fx[0], x[0], bool(np.max(fx[0] - side) <= ex.JUMP_RAD))
    assert len(sizes) == ex.ZOOM_ROUNDS + 1                     # one solve a round, and the jump test
    assert sizes[0] <= own * ex.ZOOM_POINTS
    assert all(n <= own * 7 for n in sizes[1:ex.ZOOM_ROUNDS])
    assert sizes[-1] <= own * 2


def test_a_search_asks_for_every_batch_that_may_reach_past_its_extreme_at_once():
    """A refined first extreme with 36 other candidates, 20 of which may reach past it (the S-tooth with
    the as-built errors had 32 such before the offsets followed the contacts): after the first zoom the
    search asks for all their batches at once (3 batches of 8: 24 brackets), and for nothing new as it
    takes them in turn; the best of them is the extreme, at a jump too (its limit there: it is
    refined, and says where the TE jumps)."""
    from strainwave.asbuilt import extremes as ex

    psi = np.linspace(0.0, 1.0, 100, endpoint=False)
    curve = np.zeros(100)
    curve[0] = 0.5
    k = np.arange(37)
    reach = np.concatenate([[0.5], np.where(np.arange(36) < 20, 0.9, 0.1)])
    search = ex._search(curve, psi, 1.0, k, reach)
    first, floor = next(search)
    assert first == [(1.0, 0)] and floor == -math.inf  # 36 > BATCH: the others are not asked for with it
    zoomed = {(1.0, 0): (0.6, 0.001, True)}
    zoomed.update({(1.0, int(kk)): (0.55 + 0.001 * kk + 0.1 * (kk == 5), float(psi[kk]) + 0.001, kk != 5)
                   for kk in range(1, 37)})
    ahead, floor = search.send(zoomed)
    assert floor == 0.6                            # they need not be zoomed to the end below it
    assert len(ahead) == 3 * ex.BATCH and {kk for _, kk in ahead} == set(range(1, 25))
    asked = []
    try:
        while True:
            asked += search.send(zoomed)[0]
    except StopIteration as done:
        top = done.value
    assert set(asked) <= set(ahead)
    # Of the 20 that may reach past 0.6 (1-20), 5 rises to 0.655 at a jump: the extreme, refined.
    assert top.value == pytest.approx(0.655) and top.refined
    assert top.at_jump and top.psi == pytest.approx(psi[5] + 0.001)


def test_a_search_with_more_brackets_within_reach_than_it_zooms_says_so():
    """MAX_BRACKETS + 6 candidates may reach past the first extreme: the search zooms MAX_BRACKETS of
    them, the most reaching first, and says which bracket it left (the extreme is not refined)."""
    from strainwave.asbuilt import extremes as ex

    n = ex.MAX_BRACKETS + 7
    psi = np.linspace(0.0, 1.0, n, endpoint=False)
    curve = np.zeros(n)
    k = np.arange(n)
    reach = np.concatenate([[0.5], 0.9 - 0.001 * np.arange(n - 1)])
    search = ex._search(curve, psi, 1.0, k, reach)
    zoomed = {(1.0, int(kk)): (0.55 - 0.0001 * kk, float(psi[kk]), True) for kk in range(n)}
    next(search)
    try:
        while True:
            search.send(zoomed)
    except StopIteration as done:
        top = done.value
    assert top.value == pytest.approx(0.55) and not top.refined
    assert top.open_psi == pytest.approx(psi[ex.MAX_BRACKETS + 1])


def test_tooth_96_closes_smoothly_to_its_branch_end_as_the_exact_solve():
    """Tooth 96 of the as-built example near phi 62.705 deg (1 step, WG 69.68 deg): its FS tip corner
    lies under 0.1 um from the CS tip corner, and the offset gradient's 0.1 um step read the distance
    to that corner (x gradient -0.91 beside -0.75): the first-order closing ran -27.4 .. -45.9 arcsec
    over phi 62.704 .. 62.712 beside -37.7 before it, where the exact solve reads -37.62 smoothly.
    levers.contact_rates now takes such a gradient again on a finer step: within 0.01 arcsec a
    0.001 deg of phi, and within 0.12 arcsec of the exact solve (offset_check.exact_closings; 0.097 measured)."""
    from strainwave.asbuilt.offset_check import exact_closings
    from strainwave.asbuilt.offsets import offset_closings, offset_size
    from strainwave.asbuilt.pose import cs_offset, ideal_output
    from strainwave.asbuilt.turn import solve_positions, table_body

    d = load_design(EXAMPLE)
    pair = modified_pair(evaluate(d, sensitivity=False))
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    gear = _gear(d, pair, w0)
    zr = d.drive.flexspline_teeth
    psi = np.radians(np.linspace(69.6751, 69.6850, 11))        # phi 62.712 .. 62.702 deg
    body = 2 * math.pi * 96 / zr + ideal_output(psi, d.drive)
    phi = body - psi
    assert math.degrees(phi[0]) == pytest.approx(62.712, abs=1e-3)
    contacts = solve_positions(gear, d.drive, phi, False, math.inf,
                               offset_size(d.errors))[4]
    offset = cs_offset(d.errors, psi)
    model, lever = offset_closings(contacts, body - table_body(d.drive, phi), offset, False)
    assert np.all(np.isfinite(model))
    assert np.max(np.abs(np.diff(model))) * ARCSEC < 0.01
    full = np.full((psi.size, zr), np.nan)
    levers = full.copy()
    full[:, 96], levers[:, 96] = model, lever
    exact = exact_closings(gear, d.drive, psi, offset, False, full, levers)[0][:, 96]
    assert np.max(np.abs(model - exact)) * ARCSEC < 0.12


def test_the_examples_te_pp_does_not_move_with_the_step_count():
    """The as-built example (2 um short cam, 5 um CS runout) at 1, 2 and 4 steps: its smallest TE+ lies at
    a jump (tooth 96's branch end, above), its largest on a smooth rise; refined, the p-p is 25.2821 /
    25.2822 / 25.2822 arcsec (8 steps: 25.2822), where the samples' moves by 0.56 (24.5229 / 24.5528 /
    25.0855) and the sampled extreme at the jump read 24.9153 / 24.9154 / 25.2282."""
    d = load_design(EXAMPLE)
    pair = modified_pair(evaluate(d, sensitivity=False))
    w0 = d.drive.max_radial_deformation + d.errors.cam_amplitude
    gear = _gear(d, pair, w0)
    pp, sampled = {}, {}
    for steps in (1, 2, 4):
        turn = run_turn(d, pair, w0, steps)
        top, bottom = extremes(gear, d.drive, d.errors, turn, False)
        assert top.refined and bottom.refined and bottom.at_jump
        pp[steps], sampled[steps] = (top.value - bottom.value) * ARCSEC, float(np.ptp(turn.drive)) * ARCSEC
    assert max(pp.values()) - min(pp.values()) < 1e-3
    assert pp[4] == pytest.approx(25.2822, abs=1e-3)
    assert max(sampled.values()) - min(sampled.values()) > 0.5          # what the samples alone read
