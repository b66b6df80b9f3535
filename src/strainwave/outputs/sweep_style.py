"""How the sweep maps (:mod:`strainwave.outputs.sweep_plots`, :mod:`strainwave.outputs.sweep_lines`)
show a check's margin: in which unit, when it counts as the same everywhere, and colour scales whose
tick labels stay distinct and apart.

A margin in mm is shown in micrometres, the scale on which the checks of a tooth pair flip. A margin
that varies by less than the figures' stated accuracy (1e-6 mm, 1e-4 deg; docs/sweeps.md) over the
map has nothing to show and is drawn as one grey value. No equations of the paper here.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from strainwave.design.results import FIGURE_ACCURACY

#: Failing-check combinations coloured apart on the feasible map (the most frequent ones); the rest share a colour.
MAX_FAILURE_KINDS = 6
FAILURE_COLOURS = ("#f4a582", "#92c5de", "#c2a5cf", "#fee08b", "#dfc27d", "#f1b6da")
OTHER_FAILURE_COLOUR = "#f7f7f7"
BOUNDARY_COLOUR = "#006d2c"
#: Shown unit and the factor from the check's unit to it.
DISPLAY = {"mm": ("µm", 1e3)}
#: A margin counts as the same everywhere when it varies by less than the figures' accuracy
#: (FIGURE_ACCURACY, by unit), or for a unit not listed there by less than this share of its largest magnitude.
FLAT_RELATIVE = 1e-6


def figure(width: float, height: float):
    """:func:`strainwave.outputs.figure_common.new_figure`, imported when a map is drawn (matplotlib is
    not loaded for a sweep's text summary)."""
    from strainwave.outputs.figure_common import new_figure
    return new_figure(width, height)


def shown(values: np.ndarray, unit: str) -> tuple[np.ndarray, str]:
    """``values`` in the unit a map shows, and that unit's name ('' where the check has none)."""
    name, factor = DISPLAY.get(unit, (unit, 1.0))
    return np.asarray(values, float) * factor, name


def amount(value: float, unit: str) -> str:
    """``value`` (4 significant digits) with its unit where it has one: "0.1 µm", "3"."""
    return f"{value:.4g} {unit}" if unit else f"{value:.4g}"


def is_flat(values: np.ndarray, unit: str) -> bool:
    """Whether the finite ``values`` (in the check's own unit) vary by less than the figures' accuracy."""
    finite = values[np.isfinite(values)]
    if not finite.size:
        return False
    limit = FIGURE_ACCURACY.get(unit, FLAT_RELATIVE * float(np.abs(finite).max()))
    return float(np.ptp(finite)) <= limit


def distinct_format(ticks) -> str:
    """The shortest '%.Ng' format (3 to 10 significant digits) that writes every tick differently."""
    ticks = [t for t in ticks if np.isfinite(t)]
    for digits in range(3, 11):
        labels = [f"{t:.{digits}g}" for t in ticks]
        if len(set(labels)) == len(labels):
            return f"%.{digits}g"
    return "%.10g"


def colour_scale(z: np.ndarray) -> dict:
    """pcolormesh keywords for margins: both signs on a symmetric-log scale (linear within 1e-3 of the
    largest), so the margins near zero, where the verdict flips, are told apart even when the far ones
    are 100x larger; one sign on a linear scale."""
    from matplotlib.colors import SymLogNorm
    lo, hi = float(np.nanmin(z)), float(np.nanmax(z))
    if lo < 0 < hi:
        top = max(-lo, hi)
        return {"cmap": "RdBu", "norm": SymLogNorm(linthresh=1e-3 * top, vmin=-top, vmax=top, base=10)}
    return {"cmap": "Blues" if lo >= 0 else "Reds_r"}


def symlog_ticks(linthresh: float, top: float) -> np.ndarray:
    """Ticks of a symmetric-log scale reaching +-``top``: 0 and the decades of both signs above the
    linear part, at most four a side (ticks at +-linthresh would crowd 0)."""
    first, last = np.ceil(np.log10(linthresh)) + 1, np.floor(np.log10(top))
    decades = 10.0 ** np.arange(first, last + 1)
    decades = decades[max(0, decades.size - 4):]
    return np.concatenate([-decades[::-1], [0.0], decades])


def symlog_axis(axis, values: np.ndarray) -> None:
    """A y axis on a symmetric-log scale where ``values`` take both signs (linear within 1e-3 of the
    largest, as :func:`colour_scale`), with :func:`symlog_ticks`."""
    from matplotlib.ticker import FormatStrFormatter
    finite = values[np.isfinite(values)]
    if not (finite.size and finite.min() < 0 < finite.max()):
        return
    top = float(np.abs(finite).max())
    axis.set_yscale("symlog", linthresh=1e-3 * top)
    ticks = symlog_ticks(1e-3 * top, top)
    axis.set_yticks(ticks)
    axis.yaxis.set_major_formatter(FormatStrFormatter(distinct_format(ticks)))


def colour_bar(fig, mesh, ax, label: str):
    """A colour bar whose tick labels are distinct (a margin varying in its fifth digit) and apart."""
    from matplotlib.ticker import FormatStrFormatter
    norm = mesh.norm
    ticks = symlog_ticks(norm.linthresh, max(abs(norm.vmin), abs(norm.vmax))) if hasattr(norm, "linthresh") else None
    bar = fig.colorbar(mesh, ax=ax, label=label, ticks=ticks)
    shown_ticks = [t for t in bar.get_ticks() if norm.vmin <= t <= norm.vmax]
    bar.ax.yaxis.set_major_formatter(FormatStrFormatter(distinct_format(shown_ticks)))
    return bar


def outcome_cells(data, i, j, shape) -> tuple[np.ndarray, list, list, list]:
    """Each cell's outcome as a category (0 cannot be built, 1 passes every check, 2.. the most frequent
    failing-check combinations, last: any other), and the categories' labels, colours and whether
    each occurs. Over more than two varied
    inputs a cell shows its best design (the fewest failing checks)."""
    failing = data.failing()
    kinds = Counter(f for f in failing if f)
    top = [k for k, _ in kinds.most_common(MAX_FAILURE_KINDS)]
    labels = ["cannot be built", "passes every check"] + [f"fails {k}" for k in top]
    colours = ["#bdbdbd", "#1a9641"] + list(FAILURE_COLOURS[:len(top)])
    present = [(~data.ok).any(), (data.ok & data.passed).any()] + [True] * len(top)
    if len(kinds) > len(top):
        labels.append("fails another combination")
        colours.append(OTHER_FAILURE_COLOUR)
        present.append(True)
    category = np.array([0 if f is None else 1 if f == "" else 2 + top.index(f) if f in top else len(labels) - 1
                         for f in failing])
    n_fail = np.array([np.inf if f is None else f.count(" + ") + (f != "") for f in failing])
    out = np.full(shape, np.nan)
    for k in np.argsort(-n_fail, kind="stable"):    # the fewest failing checks written last, so kept
        out[i[k], j[k]] = category[k]
    return out, labels, colours, present
