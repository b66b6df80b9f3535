"""Figures and animation: every figure renders without a warning, and draws the computed profiles.

The data tests compare the lines a figure carries (found by their ``gid``) with the arrays of the
evaluation and of the CSV export, so a figure cannot drift from what the numbers say.
"""

import dataclasses
import io
import logging
import math
import warnings

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from strainwave.outputs import figure_common, figures_tooth, plots
from strainwave.cli.main import main
from strainwave.design.files import paper_example
from strainwave.outputs.exports_csv import cs_points, fs_points, rack_points
from strainwave.drive.kinematics import to_cs
from strainwave.design.pipeline import evaluate
from strainwave.drive.generators.cosine import CosineSpec


@pytest.fixture(scope="module")
def evaluations():
    design = paper_example()
    cosine = dataclasses.replace(design, name="paper-90 cosine", wave_generator=CosineSpec())
    return {"four-force": evaluate(design), "cosine": evaluate(cosine, sensitivity=False)}


@pytest.fixture(scope="module")
def ev(evaluations):
    return evaluations["four-force"]


def lines(fig, gid):
    return [ln for ln in fig.findobj(Line2D) if ln.get_gid() == gid]


def drawn(fig, gid):
    return [np.asarray(ln.get_xydata()) for ln in lines(fig, gid)]


def assert_rows_drawn(fig, rows, prefix):
    """Every (points, normals, name) row is one line of the figure, with exactly its points."""
    for points, _n, name in rows:
        candidates = [xy for xy in drawn(fig, f"{prefix}:{name}") if xy.shape == points.shape]
        assert any(np.array_equal(xy, points) for xy in candidates), f"{prefix}:{name} not drawn as computed"


@pytest.mark.parametrize("kind", ["four-force", "cosine"])
@pytest.mark.parametrize("name, function", plots.FIGURES, ids=[n for n, _f in plots.FIGURES])
def test_figure_renders_without_warnings(evaluations, kind, name, function, caplog):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with caplog.at_level(logging.WARNING, logger="matplotlib"):
            fig = function(evaluations[kind])
            assert isinstance(fig, Figure)
            fig.savefig(io.BytesIO(), format="png", dpi=60)
    assert not caplog.records, [r.getMessage() for r in caplog.records]
    assert fig.axes and all(ax.get_xlabel() or ax.get_ylabel() for ax in fig.axes if ax.axison)
    assert any(ax.get_legend() for ax in fig.axes) or fig.legends


def test_rack_figure_draws_the_rack(ev):
    assert_rows_drawn(plots.rack_figure(ev), rack_points(ev.rack), "rack")


def test_generation_figure_draws_the_fs_and_a_rack_that_touches_it(ev):
    assert_rows_drawn(plots.generation_figure(ev), fs_points(ev.fs), "fs")
    # The rack placed by Eq. 1 at a point's roll angle touches the FS tooth at that point.
    for seg in ev.fs.flank:
        u = np.linspace(seg.u_start, seg.u_end, 7)[1:-1]
        for ui in u:
            roll = float(seg.roll_angle(np.array([ui]))[0])
            rack_point = figures_tooth.rack_in_fs_frame(seg.rack_segment.point(np.array([ui])), roll, seg.half_pitch,
                                                seg.pitch_radius)
            fs_point = seg.point(np.array([ui])) + [0.0, seg.neutral_radius]
            np.testing.assert_allclose(rack_point, fs_point, atol=1e-9)


def test_envelope_figure_draws_every_branch_and_the_cs(ev):
    fig = plots.envelope_figure(ev)
    for b in ev.branches:
        assert any(np.array_equal(xy, b.point) for xy in drawn(fig, f"branch:{b.source}"))
    assert_rows_drawn(fig, cs_points(ev), "cs")


def test_double_envelope_figure_draws_the_gap_arrays(ev):
    fig = plots.double_envelope_figure(ev)
    g = ev.gap
    (e_a,) = drawn(fig, "E_A")
    np.testing.assert_array_equal(e_a, np.stack([g.radius_a * np.sin(g.theta), g.radius_a * np.cos(g.theta)], -1))
    (e_d,) = drawn(fig, "E_D")
    np.testing.assert_array_equal(e_d, np.stack([g.radius_d * np.sin(g.theta), g.radius_d * np.cos(g.theta)], -1))
    (gap,) = drawn(fig, "gap")
    np.testing.assert_array_equal(gap[:, 1], g.distance * 1e3)
    titles = [a.get_title() for a in fig.axes]
    assert "$E_A$ and $E_D$ within 1.31 µm (nearest points)" in titles and lines(fig, "gap limit")


def test_double_envelope_figure_says_what_holds_for_other_families():
    """Fig. 6's captions come from the figures: the S-tooth's envelopes are 66 um apart (not 'coincide
    to micrometres'), its +-0.1 % runs move them by 2 % (not ill-conditioned, as the paper's 0.57 um
    moved by 80 %), and its checks are n/a, so no limit or violation is drawn."""
    from pathlib import Path
    from strainwave.design.files import load_design
    from strainwave.outputs.figures_envelope import sensitivity_heading
    s_tooth = evaluate(load_design(Path(__file__).resolve().parents[1] / "examples" / "paper-90-s-tooth.toml"))
    fig = plots.double_envelope_figure(s_tooth)
    assert "$E_A$ and $E_D$ within 66 µm (nearest points)" in [a.get_title() for a in fig.axes]
    assert not lines(fig, "gap limit") and not lines(fig, "containment limit")
    assert sensitivity_heading(s_tooth.gap, s_tooth.gap_sensitivity).startswith("well-conditioned (moved by up to 2 %)")
    paper = evaluate(paper_example())
    assert sensitivity_heading(paper.gap, paper.gap_sensitivity).startswith("ill-conditioned (moved by up to 80 %)")


def test_relative_position_figure_places_the_fs_tooth_by_the_motion(ev):
    fig = plots.relative_position_figure(ev)
    assert_rows_drawn(fig, cs_points(ev), "cs")
    tooth = figure_common.tooth_frame_rows(fs_points(ev.fs), ev.fs.neutral_radius)
    for phi in (0.0, ev.meshing.meshing_start):
        state = figure_common.states_at(ev.motion, [phi])[0]
        placed = [(to_cs(p, state), None, name) for p, _n, name in tooth]
        for (p, _n, name) in placed:
            assert any(np.allclose(xy, p, atol=1e-12) for xy in drawn(fig, f"fs:{name}") if xy.shape == p.shape)


def test_quarter_figure_places_tooth_k_at_its_space(ev):
    fig = plots.quarter_meshing_figure(ev)
    d = ev.design.drive
    tooth = figure_common.tooth_frame_rows(fs_points(ev.fs), ev.fs.neutral_radius)
    k = 10
    state = figure_common.states_at(ev.motion, [2 * math.pi * k / d.flexspline_teeth])[0]
    outline = figure_common.chain_outline([(to_cs(p, state), None, n) for p, _n, n in tooth])
    from strainwave.geometry.curves import rotate
    outline = rotate(outline, 2 * math.pi * k / d.circular_spline_teeth)
    (xy,) = drawn(fig, f"fs tooth {k}")
    np.testing.assert_allclose(xy[:, 0], np.degrees(np.arctan2(outline[:, 0], outline[:, 1])), atol=1e-12)
    np.testing.assert_allclose(xy[:, 1], np.hypot(outline[:, 0], outline[:, 1]), atol=1e-12)


def test_every_zoom_panel_has_its_legend_naming_what_it_draws(ev):
    # Fig. 5's zoom, Fig. 7's three tooth zooms and the clearance zoom each say what their lines are.
    zooms = [plots.envelope_figure(ev).axes[1], *plots.quarter_meshing_figure(ev).axes[1:],
             plots.clearance_figure(ev).axes[1]]
    assert len(zooms) == 5
    for ax in zooms:
        legend = ax.get_legend()
        assert legend is not None, ax.get_title()
        names = {t.get_text() for t in legend.get_texts()}
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()

        def in_view(xy):
            return np.any((xy[:, 0] > x0) & (xy[:, 0] < x1) & (xy[:, 1] > y0) & (xy[:, 1] < y1))

        drawn_colours = {line.get_color() for line in ax.get_lines() if line.get_xydata().size and in_view(line.get_xydata())}
        legend_colours = {h.get_color() for h in legend.legend_handles if hasattr(h, "get_color")}
        assert names and drawn_colours - {"0.75", "#b0b0b0", "0.4", "k"} <= legend_colours | {"#ffd27f"}, ax.get_title()


def test_clearance_and_composition_figures_draw_the_computed_arrays(ev):
    fig = plots.clearance_figure(ev)
    curves = drawn(fig, "clearance")
    assert len(curves) == 2   # mm and micrometre panels
    np.testing.assert_array_equal(curves[0][:, 0], np.degrees(ev.meshing.phi))
    tooth = np.minimum(*ev.nearest_clearance())           # the nearest-point clearance, not first order
    np.testing.assert_array_equal(curves[0][:, 1], tooth)
    np.testing.assert_array_equal(curves[1][:, 1], tooth * 1e3)
    # Near contact the sampled first-order curve agrees, reading up to ~15 nm high between FS samples.
    near = np.abs(ev.meshing.clearance) < 1e-4
    assert np.max(np.abs(tooth[near] - ev.meshing.clearance[near])) < 3e-5
    assert_rows_drawn(plots.composition_figure(ev), cs_points(ev), "cs")


def test_wave_generator_figure_draws_w_v_mu(evaluations):
    for ev in evaluations.values():
        fig = plots.wave_generator_figure(ev)
        (w,) = drawn(fig, "w")
        d = ev.motion.wave_generator.deformation(np.radians(w[:, 0]))
        np.testing.assert_allclose(w[:, 1], d.w, atol=1e-15)
        (v,) = drawn(fig, "v")
        np.testing.assert_allclose(v[:, 1], d.v, atol=1e-15)


def test_chained_outline_has_no_chords(ev):
    outline = figure_common.chain_outline(fs_points(ev.fs))
    assert np.hypot(*np.diff(outline, axis=0).T).max() < 0.01
    assert outline[0][0] * outline[-1][0] < 0   # runs root to root, across the tooth


def test_animation_writes_a_gif(ev, tmp_path):
    from PIL import Image
    from strainwave.outputs.animation import meshing_animation
    seen = []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        path = meshing_animation(ev, tmp_path / "mesh.gif", frames=3, dpi=40, progress=lambda i, n: seen.append(i))
    with Image.open(path) as im:
        assert im.format == "GIF" and im.n_frames == 3
    assert seen == [1, 2, 3]


def test_animation_draws_every_fs_tooth_in_view_over_the_turn(ev):
    """The FS drifts by Z_G - Z_R pitches a turn: at every turn of the wave generator the window
    (3 CS pitches either side of space 0) is covered by FS teeth, none missing at either edge."""
    from strainwave.outputs.animation import drawn_teeth, fs_outlines
    d = ev.design.drive
    pitch = 2 * math.pi / d.circular_spline_teeth * float(ev.wall.radius(0.0))
    half_window = 2.4 * pitch
    fs_tooth = figure_common.tooth_frame_rows(fs_points(ev.fs), ev.fs.neutral_radius)
    for psi in np.radians([0.0, 45.0, 90.0, 135.0, 180.0, 270.0, 359.0]):
        centres = sorted(float(np.mean(o[:, 0])) for o in fs_outlines(ev, psi, drawn_teeth(ev, 3), fs_tooth))
        inside = [c for c in centres if abs(c) <= half_window + pitch]
        assert min(centres) < -half_window and max(centres) > half_window, math.degrees(psi)
        assert np.max(np.diff(inside)) < 1.2 * pitch, math.degrees(psi)       # no tooth missing


def test_deviation_view_draws_e_d_off_e_a_by_the_stated_factor(ev):
    from strainwave.outputs.deviation_figure import deviation_figure, nice_factor
    fig = deviation_figure(ev)
    (e_a,), (e_d,) = drawn(fig, "E_A"), drawn(fig, "E_D exaggerated")
    gap = ev.gap
    k = nice_factor(float(np.ptp(gap.radius_a)), float(np.max(np.abs(gap.distance))))
    assert f"× {k:g}" in fig.axes[0].get_title()
    assert np.allclose(np.linalg.norm(e_d - e_a, axis=1), k * np.abs(gap.distance), rtol=1e-9, atol=1e-12)
    # Fig. 6 draws both limits.
    fig6 = plots.double_envelope_figure(ev)
    limit = ev.design.analysis.gap_limit_modules * ev.design.drive.module * 1e3
    assert np.allclose(drawn(fig6, "gap limit")[0][:, 1], limit)
    assert np.allclose(drawn(fig6, "containment limit")[0][:, 1], -ev.design.analysis.containment_tolerance * 1e3)


def test_plot_command_writes_png_and_svg_and_never_overwrites(tmp_path, capsys):
    out = tmp_path / "figs"
    assert main(["plot", "--out", str(out), "--dpi", "40"]) == 0
    for name, _f in plots.FIGURES:
        assert (out / f"{name}.png").stat().st_size > 1000
        assert (out / f"{name}.svg").read_text(encoding="utf-8").lstrip().startswith("<?xml")
    err = capsys.readouterr().err
    assert f"figure {len(plots.FIGURES)}/{len(plots.FIGURES)}" in err
    assert main(["plot", "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["paper-90-elliptical-cam", "paper-90-measured", "paper-90-two-roller",
                                  "paper-90-fourier", "paper-90"])
def test_wave_generator_title_fits_and_has_no_nested_parentheses(name):
    """The elliptical cam's, measured and two-roller titles ran off both edges of wave_generator.png."""
    from pathlib import Path
    import strainwave
    fig = strainwave.evaluate(strainwave.load(Path(__file__).resolve().parents[1] / "examples" / f"{name}.toml")).figure("wave_generator")
    fig.canvas.draw()
    box = fig._suptitle.get_window_extent(fig.canvas.get_renderer())
    assert 0 <= box.x0 and box.x1 <= fig.bbox.width, (box, fig.bbox)
    depth = deepest = 0
    for c in fig._suptitle.get_text():
        depth += (c == "(") - (c == ")")
        deepest = max(deepest, depth)
    assert deepest <= 1, fig._suptitle.get_text()


def test_plots_of_a_dynamic_spline_say_the_cs_is_the_ds(tmp_path, capsys):
    from pathlib import Path
    pancake = Path(__file__).resolve().parents[1] / "examples" / "paper-90-pancake.toml"
    assert main(["plot", str(pancake), "--spline", "dynamic", "--out", str(tmp_path)]) == 0
    assert "is the DS" in (tmp_path / "fig5_envelopes.svg").read_text()
    assert "is the DS" not in (tmp_path / "fig1_rack.svg").read_text()        # no mating spline drawn there


def test_a_sensitivity_run_that_finds_no_gap_is_ill_conditioned():
    """A +-0.1 % run whose gap is NaN (E_A or E_D out of the zone) was dropped by max() and the heading
    could read "well-conditioned (moved by up to 0 %)"; it is the worst case."""
    from types import SimpleNamespace
    from strainwave.outputs.figures_envelope import sensitivity_heading
    gap = SimpleNamespace(addendum_outside=0.0005, dedendum_outside=0.0002)
    runs = {"r-": {"gap_addendum_outside_mm": float("nan"), "gap_dedendum_outside_mm": 0.0002},
            "r+": {"gap_addendum_outside_mm": 0.00051, "gap_dedendum_outside_mm": 0.0002}}
    assert sensitivity_heading(gap, runs).startswith("ill-conditioned (a ±0.1 % run finds no gap)")
    runs["r-"]["gap_addendum_outside_mm"] = 0.00049
    assert sensitivity_heading(gap, runs).startswith("well-conditioned (moved by up to 2 %)")
