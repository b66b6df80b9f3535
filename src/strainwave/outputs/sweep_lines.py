"""A sweep over one varied input (``strainwave sweep-plot``), drawn as curves over it: the maps of
:mod:`strainwave.outputs.sweep_plots` need two inputs.

* ``feasible_<x>``: the meshing area and the contact share over x, their cliffs (a step more than
  :data:`~strainwave.outputs.sweep_grid.CLIFF_FACTOR` times the steps beside it) marked, and below
  them each design's outcome (passes every check, which checks fail, cannot be built) with the
  feasible boundary midway between a passing and a failing neighbour;
* ``checks_<x>``: one panel per check, its margin (value where it has none) over x, passing designs
  green and failing red, its verdict flips marked midway between neighbours.

Grid and sampled sweeps alike: the designs are taken in the order of x. An unfinished grid sweep is
drawn over its whole grid: the values not evaluated yet are gaps (no curve, outcome cell, cliff or
boundary across them). No equations of the paper here.
"""

from __future__ import annotations

import numpy as np

from strainwave.outputs.sweep_grid import CLIFF_FACTOR, CLIFF_FIGURES, SweepData, cell_edges, cliffs, line_of, on_line
from strainwave.outputs.sweep_style import (BOUNDARY_COLOUR, amount, figure, is_flat, outcome_cells, shown,
                                            symlog_axis)

PASS_COLOUR, FAIL_COLOUR = "#2a9d3a", "#c0392b"


def _between(x: np.ndarray, flips: np.ndarray) -> np.ndarray:
    """Midpoints of the neighbour pairs (x[k], x[k + 1]) that ``flips[k]`` marks."""
    return (x[:-1][flips] + x[1:][flips]) / 2


def feasible_line(data: SweepData, a: str, label: str) -> tuple[object, int]:
    """The figures that jump and each design's outcome over ``a``; also the cliff count."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    fig = figure(8.0, 6.0)
    top, strip = fig.subplots(2, 1, sharex=True, height_ratios=(3, 1))
    x, design = line_of(data, a)
    n_cliffs = 0
    for key, colour in zip(CLIFF_FIGURES, ("black", "#7b3294")):
        values = on_line(np.where(data.ok, data.figures[key], np.nan), design)
        top.plot(x, values, ".-", color=colour, lw=1, ms=4, label=key.replace("_", " "))
        jumps = cliffs(values[:, None])[0][:, 0] if x.size > 1 else np.zeros(0, bool)
        n_cliffs += int(jumps.sum())
        for at in _between(x, jumps):
            top.axvline(at, color=colour, ls=(0, (2, 1)), lw=1)
    top.set_ylabel("%")
    top.legend(fontsize=7, title=f"dashed: a cliff (a step > {CLIFF_FACTOR:g}x the steps beside it)",
               title_fontsize=7)
    outcome, labels, colours, present = outcome_cells(data, np.arange(data.n), np.zeros(data.n, int), (data.n, 1))
    outcome = on_line(outcome[:, 0], design)
    edges = cell_edges(x) if x.size > 1 else np.array([x[0] - 0.5, x[0] + 0.5])
    strip.pcolormesh(edges, [0, 1], np.ma.masked_invalid(outcome[None, :]), shading="flat",
                     cmap=ListedColormap(colours), vmin=-0.5, vmax=len(colours) - 0.5, rasterized=True)
    feasible = outcome == 1
    evaluated = design >= 0
    flips = (feasible[1:] != feasible[:-1]) & evaluated[1:] & evaluated[:-1]
    for at in _between(x, flips):
        strip.axvline(at, color=BOUNDARY_COLOUR, lw=2)
    strip.set_yticks([])
    strip.set_xlabel(label)
    handles = [Patch(color=c, label=t) for c, t, shown_ in zip(colours, labels, present) if shown_]
    if not evaluated.all():
        handles.append(Patch(facecolor="white", edgecolor="#888888",
                             label=f"not evaluated (unfinished sweep: {int((~evaluated).sum())} of {x.size})"))
    strip.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.45), ncol=2)
    top.set_title(f"{int(data.passed.sum())} of {data.n} designs pass every check; "
                  f"{int(flips.sum())} feasible boundaries (dark green)", fontsize=9)
    return fig, n_cliffs


def check_lines(data: SweepData, a: str, label: str):
    """One panel per check: its margin (or value) over ``a``, coloured by its verdict."""
    cols = min(3, len(data.checks))
    rows = -(-len(data.checks) // cols)
    fig = figure(4.4 * cols, 3.0 * rows)
    x, design = line_of(data, a)
    ok = on_line(data.ok, design, False)
    for n, c in enumerate(data.checks):
        ax = fig.add_subplot(rows, cols, n + 1)
        unit = data.check_unit[c]
        passed = on_line(data.check_pass[c], design, False)
        margin = data.check_margin.get(c)
        has_margin = margin is not None and np.isfinite(margin).any()
        own = on_line(margin if has_margin else data.check_value[c], design)
        if not np.isfinite(own[ok]).any():          # a yes/no check: its verdict is the curve
            own, unit = passed.astype(float), ""
        y, unit_shown = shown(np.where(ok, own, np.nan), unit)
        quantity = "margin" if has_margin else "value"
        ax.plot(x, y, "-", color="#999999", lw=0.8)
        ax.scatter(x[ok], y[ok], c=np.where(passed[ok], PASS_COLOUR, FAIL_COLOUR), s=12, zorder=3)
        finite = y[np.isfinite(y)]
        note = ""
        if has_margin:
            ax.axhline(0.0, color="black", lw=0.6)
            symlog_axis(ax, y)
        if finite.size and is_flat(np.where(ok, own, np.nan), unit):
            note = f"; {amount(finite.mean(), unit_shown)} everywhere"
        flips = passed[1:] != passed[:-1]
        flips &= ok[1:] & ok[:-1]
        for at in _between(x, flips):
            ax.axvline(at, color="black", ls=(0, (2, 1)), lw=0.8)
        built = passed[ok]
        where = ("passes everywhere" if built.all() else "fails everywhere" if not built.any()
                 else f"passes at {int(built.sum())} of {built.size}; dashed: verdict flips")
        ax.set_title(f"{c}\n{where}{note}", fontsize=8)
        ax.set_ylabel(f"{quantity} ({unit_shown})" if unit_shown else quantity, fontsize=8)
        ax.set_xlabel(label, fontsize=8)
    return fig
