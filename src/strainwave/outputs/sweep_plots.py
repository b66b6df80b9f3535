"""Maps of a design-space sweep (``strainwave sweep-plot``): where each check passes, the feasible
region and its cliffs, and the Pareto front of the figures a designer trades.

For each pair of varied inputs:

* ``checks_<x>__<y>``: one panel per check, coloured by its margin where the check has one (else its
  value), with the pass boundary drawn;
* ``feasible_<x>__<y>``: designs that pass every check, fail one, or cannot be built, and the
  **cliffs**: neighbouring grid designs between which the meshing area or the contact share jumps by
  more than :data:`CLIFF_FACTOR` times the steps beside it on the same grid line (a contact branch
  appearing, the meshing start switching FS part), marked on the cell edge between them.

``pareto``: meshing area against contact share (both to maximise) for the designs that pass every
check, the non-dominated ones joined, coloured by the smallest check margin where the checks have
margins (the robustness margin). Over a grid with more than two varied inputs a map cell shows the
share of the other inputs' combinations that pass, and the best margin among them. Sampled sweeps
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

#: A step between neighbouring designs larger than this many times the steps beside it is a cliff.
CLIFF_FACTOR = 5.0
#: Pairs of varied inputs mapped at most (the first inputs given).
MAX_PAIRS = 6
CLIFF_FIGURES = ("meshing_area_percent", "contact_percent")


def _figure(width: float, height: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def check_ids(columns) -> list[str]:
    return [m.group(1) for c in columns if (m := re.fullmatch(r"check\.(.+)\.passed", c))]


def _numbers(table, column) -> np.ndarray:
    values = table.column(column).to_pylist() if column in table.column_names else [None] * table.num_rows
    return np.array([np.nan if v is None or isinstance(v, str) else float(v) for v in values])


class SweepData:
    """The columns of a sweep the maps need, as NumPy arrays."""

    def __init__(self, table, inputs: list[str]):
        self.inputs = inputs
        self.x = {k: _numbers(table, k) for k in inputs}
        self.status = np.array(table.column("status").to_pylist())
        self.ok = self.status == "ok"
        self.passed = np.array([p is True for p in table.column("passed").to_pylist()]) \
            if "passed" in table.column_names else np.zeros(table.num_rows, bool)
        self.checks = check_ids(table.column_names)
        self.check_pass = {c: np.array([p is True for p in table.column(f"check.{c}.passed").to_pylist()])
                           for c in self.checks}
        self.check_margin = {c: _numbers(table, f"check.{c}.margin") for c in self.checks
                             if f"check.{c}.margin" in table.column_names}
        self.check_value = {c: _numbers(table, f"check.{c}.value") for c in self.checks}
        self.figures = {k: _numbers(table, k) for k in CLIFF_FIGURES}
        self.n = table.num_rows

    def robustness(self) -> np.ndarray | None:
        """The smallest check margin of each design (NaN where no check has one), or None."""
        if not self.check_margin:
            return None
        stack = np.vstack(list(self.check_margin.values()))
        with np.errstate(all="ignore"):
            out = np.nanmin(np.where(np.isnan(stack), np.inf, stack), axis=0)
        return np.where(np.isinf(out), np.nan, out)


def _grid(data: SweepData, a: str, b: str):
    """(xs, ys, i, j): the grid values of a and b and each design's cell, if the designs lie on a grid
    in (a, b) (an unfinished grid sweep leaves cells empty); None for scattered samples."""
    xs, ys = np.unique(data.x[a]), np.unique(data.x[b])
    if xs.size * ys.size > 2 * data.n or xs.size < 2 or ys.size < 2:
        return None
    return xs, ys, np.searchsorted(xs, data.x[a]), np.searchsorted(ys, data.x[b])


def _cells(values: np.ndarray, i, j, shape, how: str) -> np.ndarray:
    """Per-cell reduction of a per-design array over the other inputs: 'mean' or 'max', NaN skipped."""
    ok = ~np.isnan(values)
    if how == "max":
        out = np.full(shape, np.nan)
        np.fmax.at(out, (i[ok], j[ok]), values[ok])
        return out
    total, count = np.zeros(shape), np.zeros(shape)
    np.add.at(total, (i[ok], j[ok]), values[ok])
    np.add.at(count, (i[ok], j[ok]), 1)
    return np.where(count > 0, total / np.maximum(count, 1), np.nan)


def _edges(v: np.ndarray) -> np.ndarray:
    mid = (v[1:] + v[:-1]) / 2
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _jumps(steps: np.ndarray, factor: float, floor: float) -> np.ndarray:
    """Steps (along axis 0) larger than ``factor`` times both neighbouring steps on the same line, and
    than ``floor``: a smooth slope has steps like its neighbours, a jump stands out from them."""
    pad = np.full((1,) + steps.shape[1:], np.nan)
    before, after = np.concatenate([pad, steps[:-1]]), np.concatenate([steps[1:], pad])
    near = np.fmax(before, after)                   # NaN only where the line has a single step
    with np.errstate(invalid="ignore"):
        return (steps > floor) & ~(steps <= factor * near)


def cliffs(values: np.ndarray, factor: float = CLIFF_FACTOR, floor_share: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """Boolean masks of the jumps of a gridded figure along the first axis (shape (n-1, m)) and along
    the second ((n, m-1)): steps ``factor`` times larger than the neighbouring steps on their grid
    line and larger than ``floor_share`` of the figure's range."""
    finite = values[np.isfinite(values)]
    if finite.size < 3:
        return np.zeros((values.shape[0] - 1, values.shape[1]), bool), np.zeros((values.shape[0], values.shape[1] - 1), bool)
    floor = floor_share * float(finite.max() - finite.min())
    dx = np.abs(np.diff(values, axis=0))
    dy = np.abs(np.diff(values, axis=1))
    return _jumps(dx, factor, floor), _jumps(dy.T, factor, floor).T


def check_map(data: SweepData, a: str, b: str):
    """One panel per check over inputs a (x) and b (y)."""
    cols = min(3, len(data.checks))
    rows = -(-len(data.checks) // cols)
    fig = _figure(4.2 * cols, 3.4 * rows)
    grid = _grid(data, a, b)
    for n, c in enumerate(data.checks):
        ax = fig.add_subplot(rows, cols, n + 1)
        has_margin = c in data.check_margin
        colour = data.check_margin[c] if has_margin else data.check_value[c]
        label = "margin" if has_margin else "value"
        share = np.where(data.ok, data.check_pass[c].astype(float), np.nan)
        if grid is not None:
            xs, ys, i, j = grid
            shape = (xs.size, ys.size)
            z = _cells(np.where(data.ok, colour, np.nan), i, j, shape, "max")
            p = _cells(share, i, j, shape, "mean")
            if np.isfinite(z).any():
                kw = _diverging(z) if has_margin else {"cmap": "viridis"}
                mesh = ax.pcolormesh(_edges(xs), _edges(ys), z.T, shading="flat", **kw)
                fig.colorbar(mesh, ax=ax, label=label)
            else:                                   # a yes/no check: show the pass share itself
                mesh = ax.pcolormesh(_edges(xs), _edges(ys), p.T, shading="flat", cmap="RdYlGn", vmin=0, vmax=1)
                fig.colorbar(mesh, ax=ax, label="share passing")
            if np.nanmin(p, initial=1) < 0.5 < np.nanmax(p, initial=0):
                ax.contour(xs, ys, np.nan_to_num(p, nan=0.0).T, levels=[0.5], colors="black", linewidths=1.5)
        else:
            ok = data.ok
            ax.scatter(data.x[a][ok], data.x[b][ok], c=np.where(data.check_pass[c][ok], "#2a9d3a", "#c0392b"), s=8)
        share_ok = data.check_pass[c][data.ok]
        where = ("passes everywhere" if share_ok.all() else "fails everywhere" if not share_ok.any()
                 else "black line: pass boundary")
        ax.set_title(f"{c} ({label}); {where}", fontsize=8)
        ax.set_xlabel(a, fontsize=8)
        ax.set_ylabel(b, fontsize=8)
    return fig


def _diverging(z: np.ndarray) -> dict:
    from matplotlib.colors import TwoSlopeNorm
    lo, hi = float(np.nanmin(z)), float(np.nanmax(z))
    if lo < 0 < hi:
        return {"cmap": "RdBu", "norm": TwoSlopeNorm(0.0, lo, hi)}
    return {"cmap": "Blues" if lo >= 0 else "Reds_r"}


def feasible_map(data: SweepData, a: str, b: str) -> tuple[object, int]:
    """The feasible region over a (x) and b (y), its boundary and the cliffs; also the cliff count."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    fig = _figure(7.0, 5.4)
    ax = fig.add_subplot()
    grid = _grid(data, a, b)
    n_cliffs = 0
    state = np.where(~data.ok, 0.0, np.where(data.passed, 2.0, 1.0))     # 0 not built, 1 fails, 2 passes
    colours = ["#bdbdbd", "#f4b6a6", "#7fc97f"]
    handles = [Patch(color=colours[0], label="cannot be built"), Patch(color=colours[1], label="fails a check"),
               Patch(color=colours[2], label="passes every check")]
    if grid is not None:
        xs, ys, i, j = grid
        shape = (xs.size, ys.size)
        best = _cells(state, i, j, shape, "max")
        ax.pcolormesh(_edges(xs), _edges(ys), best.T, shading="flat", cmap=ListedColormap(colours), vmin=-0.5, vmax=2.5)
        feas = (best == 2).astype(float)
        if 0 < feas.sum() < feas.size:
            ax.contour(xs, ys, feas.T, levels=[0.5], colors="darkgreen", linewidths=2)
            handles.append(_line("darkgreen", "feasible boundary"))
        ex, ey = _edges(xs), _edges(ys)
        for fig_key, colour in zip(CLIFF_FIGURES, ("black", "purple")):
            z = _cells(np.where(data.ok, data.figures[fig_key], np.nan), i, j, shape, "max")
            jx, jy = cliffs(z)
            for p, q in zip(*np.nonzero(jx)):       # edge between cells (p, q) and (p + 1, q): vertical
                ax.plot([ex[p + 1]] * 2, [ey[q], ey[q + 1]], color=colour, lw=2.5)
            for p, q in zip(*np.nonzero(jy)):
                ax.plot([ex[p], ex[p + 1]], [ey[q + 1]] * 2, color=colour, lw=2.5)
            n = int(jx.sum() + jy.sum())
            n_cliffs += n
            handles.append(_line(colour, f"cliff in {fig_key} ({n} edges: a step > {CLIFF_FACTOR:g}x its neighbours)"))
    else:
        ax.scatter(data.x[a], data.x[b], c=[colours[int(s)] for s in state], s=10)
    ax.legend(handles=handles, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)
    ax.set_xlabel(a)
    ax.set_ylabel(b)
    ax.set_title(f"{int(data.passed.sum())} of {data.n} designs pass every check", fontsize=9)
    return fig, n_cliffs


def _line(colour, label):
    from matplotlib.lines import Line2D
    return Line2D([], [], color=colour, lw=2.5, label=label)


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
    fig = _figure(7.0, 5.0)
    ax = fig.add_subplot()
    area, contact = data.figures["meshing_area_percent"], data.figures["contact_percent"]
    ax.scatter(area[data.ok & ~data.passed], contact[data.ok & ~data.passed], s=6, color="#dddddd",
               label="fails a check")
    idx = np.nonzero(data.passed)[0]
    front = idx[pareto_front(area[idx], contact[idx])] if idx.size else idx
    robust = data.robustness()
    if robust is not None and idx.size:
        sc = ax.scatter(area[idx], contact[idx], s=10, c=robust[idx], cmap="viridis", label="passes every check")
        fig.colorbar(sc, ax=ax, label="robustness: smallest check margin")
    else:
        ax.scatter(area[idx], contact[idx], s=10, color="#4c72b0", label="passes every check")
    if front.size:
        ax.plot(area[front], contact[front], "o-", color="crimson", ms=4, label=f"Pareto front ({front.size})")
    ax.set_xlabel("meshing area (%)")
    ax.set_ylabel("contact share of the quarter wave (%)")
    ax.set_title("meshing area vs contact share (both to maximise)", fontsize=9)
    ax.legend(fontsize=7)
    return fig, front


def _slug(key: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "_", key).strip("_")


def plot_sweep(table, inputs: list[str], out: Path, force: bool = False, dpi: int = 120) -> list[Path]:
    """Write every map (PNG and SVG) and ``sweep.html`` into ``out``; return the paths written."""
    data = SweepData(table, inputs)
    figures = []
    for a, b in list(itertools.combinations(inputs, 2))[:MAX_PAIRS] or [(inputs[0], inputs[0])]:
        name = f"{_slug(a)}__{_slug(b)}"
        feas, n_cliffs = feasible_map(data, a, b)
        figures.append((f"feasible_{name}", feas, f"Feasible region over {a} and {b}: green passes every check, "
                        f"the dark green line bounds it; {n_cliffs} cliff edges marked where the meshing area or "
                        f"the contact share jumps by more than {CLIFF_FACTOR:g} times the steps beside it."))
        figures.append((f"checks_{name}", check_map(data, a, b),
                        f"Each check over {a} and {b}: colour is its margin (value where it has none); the "
                        "black line is where it starts to pass."))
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
    (out / "sweep.html").write_text(_page(table, data, svgs, front), encoding="utf-8")
    return paths


def _page(table, data: SweepData, svgs, front) -> str:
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
