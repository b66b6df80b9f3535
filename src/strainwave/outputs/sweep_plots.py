"""Maps of a design-space sweep (``strainwave sweep-plot``): where each check passes, the feasible
region and its cliffs, and the Pareto front of the figures a designer trades.

For each pair of varied inputs:

* ``feasible_<x>__<y>``: each design's outcome (passes every check; which checks fail, the most
  frequent combinations coloured apart; cannot be built), the **feasible boundary** on the cell edges
  between a passing and a failing design, and the **cliffs**: cell edges across which the meshing
  area or the contact share jumps by more than :data:`CLIFF_FACTOR` times the steps beside it on the
  same grid line (a contact branch appearing, the meshing start switching FS part);
* ``band_<x>__<y>``: where every check passes along y at each grid value of x, and the width of
  that stretch as the grid brackets it (between (cells - 1) and (cells + 1) steps): a thin band's
  width is a finding, and the grid's step says how well it is known;
* ``checks_<x>__<y>``: one panel per check, coloured by its margin where the check has one (else its
  value; margins in mm shown in um, :mod:`strainwave.outputs.sweep_style`), with its verdict flips
  drawn on the cell edges.

With one varied input the same figures are curves over it (:mod:`strainwave.outputs.sweep_lines`).

Boundaries are drawn on cell edges (not contoured), so a region one cell wide keeps its outline and
a line's width scales with the cell.

``pareto``: meshing area against contact share (both to maximise) for the designs that pass every
check, the non-dominated ones joined, coloured by the smallest margin of the checks on lengths (the
robustness margin, in um: how far the nearest of them is from flipping). Over a grid with more than
two varied inputs a map cell shows the share of the other inputs' combinations that pass, and the
best margin among them. Sampled sweeps
(Sobol, random) are drawn as scattered points. ``sweep.html`` holds every figure (inline SVG) and the
tables; it needs no other file. No equations of the paper here.
"""

from __future__ import annotations

import html
import io
import itertools
import re
from pathlib import Path

import numpy as np

from strainwave.outputs.paths import check_writable
from strainwave.outputs.sweep_grid import (CLIFF_FACTOR, CLIFF_FIGURES, SweepData, cell_edges, cells, cliffs,
                                           edge_segments, feasible_stretches, grid_of, line_of,
                                           on_line, verdict_flips)
from strainwave.outputs.sweep_style import (BOUNDARY_COLOUR, amount, colour_bar, colour_scale, figure, is_flat,
                                            outcome_cells, shown)

#: Pairs of varied inputs mapped at most (the first inputs given).
MAX_PAIRS = 6


def _line_width(axes_inches: tuple[float, float], xs, ys) -> float:
    """A boundary line about a third of a cell wide (0.5-2.5 pt), so a region a cell or two wide stays
    visible under its own boundary; ``axes_inches``: the plot area's approximate size."""
    cell_pt = 72 * min(axes_inches[0] / xs.size, axes_inches[1] / ys.size)
    return float(np.clip(cell_pt / 3, 0.5, 2.5))


def _draw_edges(ax, segments, colour, width, style="solid") -> None:
    from matplotlib.collections import LineCollection
    if segments:
        ax.add_collection(LineCollection(segments, colors=colour, linewidths=width, linestyles=style,
                                         capstyle="butt"))


def check_map(data: SweepData, a: str, b: str, axis_labels: dict):
    """One panel per check over inputs a (x) and b (y): its margin (or value), and a black line on the
    cell edges where its verdict flips between neighbouring designs."""
    cols = min(3, len(data.checks))
    rows = -(-len(data.checks) // cols)
    fig = figure(4.4 * cols, 3.6 * rows)
    grid = grid_of(data, a, b)
    for n, c in enumerate(data.checks):
        ax = fig.add_subplot(rows, cols, n + 1)
        has_margin = c in data.check_margin
        unit = data.check_unit[c]
        own = data.check_margin[c] if has_margin else data.check_value[c]
        colour, unit_shown = shown(own, unit)
        quantity = "margin" if has_margin else "value"
        label = f"{quantity} ({unit_shown})" if unit_shown else quantity
        share = np.where(data.ok, data.check_pass[c].astype(float), np.nan)
        if grid is not None:
            xs, ys, i, j = grid
            shape = (xs.size, ys.size)
            z = cells(np.where(data.ok, colour, np.nan), i, j, shape, "max")
            p = cells(share, i, j, shape, "mean")
            ex, ey = cell_edges(xs), cell_edges(ys)
            finite = z[np.isfinite(z)]
            if finite.size and is_flat(cells(np.where(data.ok, own, np.nan), i, j, shape, "max"), unit):
                # A margin the same everywhere within the figures' accuracy (the interference check on
                # enveloped designs, 0.1 um) has no map to show: its ticks would all read the same number.
                ax.pcolormesh(ex, ey, np.where(np.isfinite(z), 0.5, np.nan).T, shading="flat", cmap="Greys",
                              vmin=0, vmax=1, rasterized=True)
                label = f"{quantity} {amount(finite.mean(), unit_shown)} everywhere"
            elif finite.size:
                kw = colour_scale(z) if has_margin else {"cmap": "viridis"}
                mesh = ax.pcolormesh(ex, ey, z.T, shading="flat", rasterized=True, **kw)
                colour_bar(fig, mesh, ax, label)
            else:                                   # a yes/no check: show the pass share itself
                mesh = ax.pcolormesh(ex, ey, p.T, shading="flat", cmap="RdYlGn", vmin=0, vmax=1, rasterized=True)
                fig.colorbar(mesh, ax=ax, label="share passing")
                label = "share passing"
            verdict = np.where(np.isnan(p), np.nan, (p > 0.5).astype(float))
            _draw_edges(ax, edge_segments(*verdict_flips(verdict), ex, ey), "black",
                        max(0.8, _line_width((3.2, 2.6), xs, ys)))
        else:
            ok = data.ok
            ax.scatter(data.x[a][ok], data.x[b][ok], c=np.where(data.check_pass[c][ok], "#2a9d3a", "#c0392b"), s=8)
        passing = data.check_pass[c][data.ok]
        where = ("passes everywhere" if passing.all() else "fails everywhere" if not passing.any()
                 else f"passes at {int(passing.sum())} of {passing.size}; black: verdict flips")
        ax.set_title(f"{c}: {label}\n{where}", fontsize=8)
        ax.set_xlabel(axis_labels[a], fontsize=8)
        ax.set_ylabel(axis_labels[b], fontsize=8)
    return fig


def feasible_map(data: SweepData, a: str, b: str, axis_labels: dict) -> tuple[object, int]:
    """The outcome of each design over a (x) and b (y): cannot be built, passes every check, or which
    checks fail; the feasible boundary (every check's verdict) and the cliffs of the figures; also the
    cliff count."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    fig = figure(8.0, 6.6)
    ax = fig.add_subplot()
    grid = grid_of(data, a, b)
    n_cliffs = 0
    if grid is not None:
        xs, ys, i, j = grid
        shape = (xs.size, ys.size)
        outcome, labels, colours, present = outcome_cells(data, i, j, shape)
        ex, ey = cell_edges(xs), cell_edges(ys)
        ax.pcolormesh(ex, ey, outcome.T, shading="flat", cmap=ListedColormap(colours), vmin=-0.5,
                      vmax=len(colours) - 0.5, rasterized=True)
        handles = [Patch(color=c, label=t) for c, t, on in zip(colours, labels, present) if on]
        if np.isnan(outcome).any():
            handles.append(Patch(facecolor="white", edgecolor="#888888", label="not evaluated (unfinished sweep)"))
        width = _line_width((6.4, 4.2), xs, ys)
        feasible = np.where(np.isnan(outcome), np.nan, (outcome == 1).astype(float))
        flips = verdict_flips(feasible)
        _draw_edges(ax, edge_segments(*flips, ex, ey), BOUNDARY_COLOUR, width)
        handles.append(_line(BOUNDARY_COLOUR, f"feasible boundary ({int(flips[0].sum() + flips[1].sum())} cell edges "
                                        "between a passing and a failing design)"))
        for fig_key, colour in zip(CLIFF_FIGURES, ("black", "#7b3294")):
            z = cells(np.where(data.ok, data.figures[fig_key], np.nan), i, j, shape, "max")
            jx, jy = cliffs(z)
            _draw_edges(ax, edge_segments(jx, jy, ex, ey), colour, width, style=(0, (2, 1)))
            n = int(jx.sum() + jy.sum())
            n_cliffs += n
            handles.append(_line(colour, f"cliff in {fig_key} ({n} cell edges: a step > {CLIFF_FACTOR:g}x "
                                         "the steps beside it)", dashed=True))
    else:
        state = np.where(~data.ok, 0, np.where(data.passed, 2, 1))
        colours = ["#bdbdbd", "#f4a582", "#1a9641"]
        ax.scatter(data.x[a], data.x[b], c=[colours[s] for s in state], s=10)
        handles = [Patch(color=c, label=t) for c, t in zip(colours, ("cannot be built", "fails a check",
                                                                      "passes every check"))]
    ax.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2)
    ax.set_xlabel(axis_labels[a])
    ax.set_ylabel(axis_labels[b])
    ax.set_title(f"{int(data.passed.sum())} of {data.n} designs pass every check", fontsize=9)
    return fig, n_cliffs


def band_figure(data: SweepData, a: str, b: str, axis_labels: dict, units: dict):
    """The feasible stretches along b at each grid value of a, and their widths as the grid brackets
    them; None when the designs are not on a grid or none passes."""
    grid = grid_of(data, a, b)
    if grid is None or not data.passed.any():
        return None, []
    xs, ys, i, j = grid
    shape = (xs.size, ys.size)
    feasible = cells(np.where(data.ok, data.passed.astype(float), np.nan), i, j, shape, "max") == 1
    runs = feasible_stretches(feasible, ys, evaluated=cells(np.ones(data.n), i, j, shape, "max") == 1)
    fig = figure(7.5, 6.4)
    top, bottom = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    ex, ey = cell_edges(xs), cell_edges(ys)
    dx = np.diff(ex)
    for r in runs:
        p, lo, hi = r["line"], ey[np.searchsorted(ys, r["first"])], ey[np.searchsorted(ys, r["last"]) + 1]
        top.bar(xs[p], hi - lo, bottom=lo, width=dx[p], color="#1a9641", linewidth=0)
    top.set_xlim(ex[0], ex[-1])
    top.set_ylim(ey[0], ey[-1])
    top.set_ylabel(axis_labels[b], fontsize=8)
    stretches = "1 stretch" if len(runs) == 1 else f"{len(runs)} stretches"
    top.set_title(f"where every check passes along {b}\n({stretches} of neighbouring passing designs)",
                  fontsize=9)
    # The widest stretch of each line: the grid brackets its width between (cells - 1) and (cells + 1) steps.
    widest = {}
    for r in runs:
        if r["cells"] > widest.get(r["line"], {"cells": 0})["cells"]:
            widest[r["line"]] = r
    low, high = np.full(xs.size, np.nan), np.full(xs.size, np.nan)     # NaN: no stretch on that line
    for p, r in widest.items():
        low[p], high[p] = r["width_at_least"], r["width_below"]
    cap = 2 * float(ys[-1] - ys[0])
    x = xs
    bottom.fill_between(x, low, np.minimum(high, cap), step="mid", color="#a6dba0",
                        label="bracket: (cells - 1) to (cells + 1) steps")
    bottom.step(x, (low + np.minimum(high, cap)) / 2, where="mid", color="#1a9641", lw=1.2,
                label="cells x step")
    bottom.set_xlim(ex[0], ex[-1])
    bottom.set_ylim(bottom=0)
    bottom.set_xlabel(axis_labels[a], fontsize=8)
    bottom.set_ylabel(f"width along {axis_labels[b]}", fontsize=8)
    step = float(np.median(np.diff(ys)))
    bottom.set_title(f"its width (the widest stretch of each line; grid step {amount(step, units[b])})", fontsize=9)
    bottom.legend(fontsize=7)
    return fig, runs


def _line(colour, label, dashed=False):
    from matplotlib.lines import Line2D
    return Line2D([], [], color=colour, lw=2.0, ls=(0, (2, 1)) if dashed else "-", label=label)


def pareto_front(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the points not dominated when both x and y are to be maximised, by increasing x."""
    order = np.lexsort((-y, -x))                    # x descending, ties by y descending
    front, best_y = [], -np.inf
    for k in order:
        if y[k] > best_y:
            front.append(k)
            best_y = y[k]
    return np.array(front[::-1], int)


def pareto_figure(data: SweepData):
    fig = figure(7.0, 5.0)
    ax = fig.add_subplot()
    area, contact = data.figures["meshing_area_percent"], data.figures["contact_percent"]
    ax.scatter(area[data.ok & ~data.passed], contact[data.ok & ~data.passed], s=6, color="#dddddd",
               label="fails a check", rasterized=True)
    idx = np.nonzero(data.passed)[0]
    front = idx[pareto_front(area[idx], contact[idx])] if idx.size else idx
    robust = data.robustness()
    if robust is not None and idx.size:
        margin, unit = shown(robust[idx], "mm")
        sc = ax.scatter(area[idx], contact[idx], s=10, c=margin, cmap="viridis", label="passes every check")
        colour_bar(fig, sc, ax, f"robustness: smallest margin of the length checks ({unit})")
    else:
        ax.scatter(area[idx], contact[idx], s=10, color="#4c72b0", label="passes every check")
    if front.size:
        ax.plot(area[front], contact[front], "o-", color="crimson", ms=4, label=f"Pareto front ({front.size})")
    ax.set_xlabel("meshing area (%)")
    ax.set_ylabel("contact share of the quarter wave (%)")
    ax.set_title("meshing area vs contact share (both to maximise)" if idx.size else
                 "meshing area vs contact share: no design passes every check, so no front", fontsize=9)
    ax.legend(fontsize=7, loc="lower left")       # "best" searches 10 000 points for a free corner
    return fig, front


def _slug(key: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "_", key).strip("_")


def plot_sweep(table, inputs: list[str], out: Path, force: bool = False, dpi: int = 120,
               grid_values: dict | None = None, symbols: dict | None = None) -> tuple[list[Path], list[str]]:
    """Write every map (PNG and SVG) and ``sweep.html`` into ``out``; return the paths written and one
    sentence per pair of inputs on the feasible region's width. ``grid_values``: the full grid of each
    input (:class:`SweepData`); ``symbols``: each input's (symbol, unit) for its axis label."""
    data = SweepData(table, inputs, grid_values)
    symbols = {k: (symbols or {}).get(k, ("", "")) for k in inputs}
    units = {k: unit for k, (_symbol, unit) in symbols.items()}
    axis_labels = {k: f"{k} ({', '.join(t for t in symbols[k] if t)})" if any(symbols[k]) else k for k in inputs}
    figures, summaries = [], []
    if len(inputs) == 1:
        figures, summaries = _one_input(data, inputs[0], axis_labels[inputs[0]], units[inputs[0]])
    for a, b in list(itertools.combinations(inputs, 2))[:MAX_PAIRS]:
        name = f"{_slug(a)}__{_slug(b)}"
        feas, n_cliffs = feasible_map(data, a, b, axis_labels)
        figures.append((f"feasible_{name}", feas, f"Feasible region over {a} and {b}: green passes every check, "
                        "the other colours say which checks fail; the dark green line runs on the cell edges "
                        f"where the verdict flips; {n_cliffs} cliff edges (dashed) where the meshing area or the "
                        f"contact share jumps by more than {CLIFF_FACTOR:g} times the steps beside it."))
        band, runs = band_figure(data, a, b, axis_labels, units)
        if band is not None:
            summary = band_summary(runs, b, units[b])
            summaries.append(f"Along {b} at each {a}: {summary}")
            figures.append((f"band_{name}", band, f"Where every check passes along {b}, at each grid value of {a}: "
                            f"{summary}"))
        figures.append((f"checks_{name}", check_map(data, a, b, axis_labels),
                        f"Each check over {a} and {b}: colour is its margin (value where it has none); the "
                        "black line runs on the cell edges where its verdict flips."))
    pareto, front = pareto_figure(data)
    figures.append(("pareto", pareto, "Meshing area against contact share for the designs that pass every "
                    "check; the red line joins the designs no other beats in both."))
    paths = [out / f"{name}.{ext}" for name, _f, _c in figures for ext in ("png", "svg")] + [out / "sweep.html"]
    for p in paths:
        check_writable(p, force, create_folder=True)
    out.mkdir(parents=True, exist_ok=True)
    svgs = []
    for name, fig, caption in figures:
        fig.savefig(out / f"{name}.png", dpi=dpi)
        fig.savefig(out / f"{name}.svg")
        buf = io.StringIO()
        fig.savefig(buf, format="svg")
        svgs.append((name, buf.getvalue(), caption))
    (out / "sweep.html").write_text(_page(table, data, svgs, front, summaries), encoding="utf-8")
    return paths, summaries


def _one_input(data: SweepData, a: str, label: str, unit: str) -> tuple[list, list[str]]:
    """The figures and the feasible-width sentence of a sweep over one input (curves, not maps)."""
    from strainwave.outputs.sweep_lines import check_lines, feasible_line
    feas, n_cliffs = feasible_line(data, a, label)
    x, design = line_of(data, a)
    runs = feasible_stretches(on_line(data.ok & data.passed, design, False)[None, :], x,
                              evaluated=(design >= 0)[None, :])
    summary = f"Along {a}: {band_summary(runs, a, unit)}"
    return [(f"feasible_{_slug(a)}", feas, f"Meshing area and contact share over {a} ({n_cliffs} cliffs, dashed), "
             "and each design's outcome: green passes every check, the other colours say which checks fail."),
            (f"checks_{_slug(a)}", check_lines(data, a, label),
             f"Each check over {a}: its margin (value where it has none), green where it passes, red where "
             "it fails; dashed: its verdict flips.")], [summary]


def band_summary(runs: list[dict], b: str, unit: str = "") -> str:
    """One sentence on the feasible stretches along ``b``: how many grid lines have one, their cells and
    the widths the grid brackets."""
    if not runs:
        return "no design passes every check"
    n = np.array([r["cells"] for r in runs])
    widest = max(runs, key=lambda r: r["cells"])
    narrowest = min(runs, key=lambda r: r["cells"])

    def width(r):
        hi = "open (reaches the map's end)" if not np.isfinite(r["width_below"]) else f"< {r['width_below']:.4g} {unit}"
        return f"{r['width_at_least']:.4g} .. {hi}".rstrip()
    lines = len({r["line"] for r in runs})
    if len(runs) == 1:
        return (f"1 stretch of {widest['cells']} cell{'s' * (widest['cells'] != 1)} ({b} {widest['first']:.6g}-"
                f"{widest['last']:.6g}, width {width(widest)})")
    return (f"{len(runs)} stretches on {lines} grid line{'s' * (lines != 1)}, {int(np.median(n))} cells at the "
            f"median; the widest {widest['cells']} cells ({b} {widest['first']:.6g}-{widest['last']:.6g}, width "
            f"{width(widest)}), the narrowest {narrowest['cells']} ({width(narrowest)})")


def _page(table, data: SweepData, svgs, front, summaries) -> str:
    rows = table.to_pylist()
    status = {s: int((data.status == s).sum()) for s in ("ok", "invalid", "error")}
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>strainwave sweep</title><style>"
        "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
        "table{border-collapse:collapse;font-size:0.85em}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
        "figure{margin:1.5em 0}figcaption{font-size:0.9em;color:#444}svg{max-width:100%;height:auto}"
        "</style></head><body>",
        f"<h1>Design-space sweep: {data.n} designs</h1>",
        f"<p>Varied: {', '.join(html.escape(k) for k in data.inputs)}. {int(data.passed.sum())} pass every check, "
        f"{status['ok'] - int(data.passed.sum())} fail at least one, {status['invalid']} cannot be built, "
        f"{status['error']} raised an unexpected error.</p>",
        "<h2>Checks</h2><table><tr><th>check</th><th>designs passing</th><th>of those built</th></tr>",
    ]
    for c in data.checks:
        parts.append(f"<tr><td style='text-align:left'>{html.escape(c)}</td><td>{int(data.check_pass[c].sum())}</td>"
                     f"<td>{int(data.ok.sum())}</td></tr>")
    parts.append("</table>")
    if summaries:
        parts.append("<h2>The feasible region's width</h2>" + "".join(f"<p>{html.escape(t)}</p>" for t in summaries))
    if len(front):
        cols = data.inputs + ["meshing_area_percent", "contact_percent"]
        parts.append("<h2>Pareto front (passes every check)</h2><table><tr>"
                     + "".join(f"<th>{html.escape(c)}</th>" for c in ["design"] + cols) + "</tr>")
        for k in front:
            r = rows[k]
            parts.append("<tr>" + f"<td>{r['design_index']}</td>"
                         + "".join(f"<td>{r[c]:.6g}</td>" for c in cols) + "</tr>")
        parts.append("</table>")
    for name, svg, caption in svgs:
        svg = svg[svg.index("<svg"):]
        parts.append(f"<figure id='{name}'>{svg}<figcaption>{html.escape(caption)}</figcaption></figure>")
    parts.append("</body></html>")
    return "\n".join(parts)
