"""A sweep's rows laid on the grid of two varied inputs, for the maps of :mod:`strainwave.outputs.sweep_plots`:
the columns as arrays, per-cell reductions, verdict edges (neighbouring cells whose pass/fail differs),
cliffs (jumps of a figure between neighbours) and the feasible stretches along one input.

Pure NumPy; no plotting and no equations of the paper here.
"""

from __future__ import annotations

import math
import re

import numpy as np

#: A step between neighbouring designs larger than this many times the steps beside it is a cliff.
CLIFF_FACTOR = 5.0
#: ... and larger than this share of the figure's range over the map.
CLIFF_FLOOR_SHARE = 0.02
CLIFF_FIGURES = ("meshing_area_percent", "contact_percent")


def check_ids(columns) -> list[str]:
    return [m.group(1) for c in columns if (m := re.fullmatch(r"check\.(.+)\.passed", c))]


def _numbers(table, column) -> np.ndarray:
    values = table.column(column).to_pylist() if column in table.column_names else [None] * table.num_rows
    return np.array([np.nan if v is None or isinstance(v, str) else float(v) for v in values])


def _first_text(table, column) -> str:
    """The first non-empty text of a column ('' where it is missing: a sweep written before it)."""
    if column not in table.column_names:
        return ""
    return next((v for v in table.column(column).to_pylist() if v), "")


class SweepData:
    """The columns of a sweep the maps need, as NumPy arrays; ``grid_values``: the full grid of each
    varied input (from the sweep's spec), so an unfinished sweep's maps keep the grid's spacing and
    show the designs not evaluated yet as empty cells."""

    def __init__(self, table, inputs: list[str], grid_values: dict | None = None):
        self.inputs = inputs
        self.grid_values = {k: np.asarray(v, float) for k, v in (grid_values or {}).items()}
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
        self.check_unit = {c: _first_text(table, f"check.{c}.unit") for c in self.checks}
        self.figures = {k: _numbers(table, k) for k in CLIFF_FIGURES}
        self.n = table.num_rows

    def failing(self) -> np.ndarray:
        """Each built design's failing checks joined with ' + ' ('' when it passes every check; None
        when it cannot be built)."""
        return np.array([" + ".join(c for c in self.checks if not self.check_pass[c][k]) if self.ok[k] else None
                         for k in range(self.n)], dtype=object)

    def robustness(self) -> np.ndarray | None:
        """The smallest margin (mm) of each design's checks on lengths: how near the design is to
        flipping one, in millimetres of its figure (NaN where none has one), or None. Margins in other
        units (%, deg) are left out: a smallest margin across units would compare millimetres with
        percent."""
        margins = [m for c, m in self.check_margin.items() if self.check_unit[c] == "mm"]
        if not margins:
            return None
        stack = np.vstack(margins)
        with np.errstate(all="ignore"):
            out = np.nanmin(np.where(np.isnan(stack), np.inf, stack), axis=0)
        return np.where(np.isinf(out), np.nan, out)


def grid_of(data: SweepData, a: str, b: str):
    """(xs, ys, i, j): the grid values of a and b and each design's cell, if the designs lie on a grid
    in (a, b) (the spec's grid, or the values present where they fill at least half of their grid; an
    unfinished grid sweep leaves cells empty); None for scattered samples."""
    (xs, spec_x), (ys, spec_y) = _full_grid(data, a), _full_grid(data, b)
    from_spec = spec_x and spec_y
    if xs.size < 2 or ys.size < 2 or (not from_spec and xs.size * ys.size > 2 * data.n):
        return None
    return xs, ys, np.searchsorted(xs, data.x[a]), np.searchsorted(ys, data.x[b])


def line_of(data: SweepData, a: str) -> tuple[np.ndarray, np.ndarray]:
    """(x, design): the values of input ``a`` a one-input sweep is drawn over, in order, and the design
    at each: the spec's grid where every design lies on it, -1 at a value an unfinished sweep has not
    evaluated yet (so no curve, cell or boundary is drawn across it); else the designs' own values."""
    xs, from_spec = _full_grid(data, a)
    if not from_spec:
        order = np.argsort(data.x[a], kind="stable")
        return data.x[a][order], order
    design = np.full(xs.size, -1)
    design[np.searchsorted(xs, data.x[a])] = np.arange(data.n)
    return xs, design


def on_line(values: np.ndarray, design: np.ndarray, fill=np.nan) -> np.ndarray:
    """A per-design array at the line's values (:func:`line_of`), ``fill``
    where no design has been evaluated."""
    return np.where(design >= 0, values[np.maximum(design, 0)], fill)


def _full_grid(data: SweepData, key: str) -> tuple[np.ndarray, bool]:
    """The spec's grid of ``key`` where every design lies on it (and True), else the values the designs
    have (and False)."""
    present = np.unique(data.x[key])
    full = data.grid_values.get(key)
    if full is not None and present.size and np.isin(present, full).all():
        return full, True
    return present, False


def cells(values: np.ndarray, i, j, shape, how: str) -> np.ndarray:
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


def cell_edges(v: np.ndarray) -> np.ndarray:
    """Cell boundaries around grid values: midway between neighbours, half a step beyond the ends."""
    mid = (v[1:] + v[:-1]) / 2
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _jumps(steps: np.ndarray, factor: float, floor: float) -> np.ndarray:
    """Steps (along axis 0) larger than ``factor`` times both neighbouring steps on the same line, and
    than ``floor``: a smooth slope has steps like its neighbours, a jump stands out from them. A step
    with no neighbouring step (between designs isolated by unbuilt or not yet evaluated ones) has
    nothing to stand out from and is not a cliff."""
    pad = np.full((1,) + steps.shape[1:], np.nan)
    before, after = np.concatenate([pad, steps[:-1]]), np.concatenate([steps[1:], pad])
    near = np.fmax(before, after)                   # NaN where the step has no neighbour
    with np.errstate(invalid="ignore"):
        return (steps > floor) & (steps > factor * near)


def cliffs(values: np.ndarray, factor: float = CLIFF_FACTOR,
           floor_share: float = CLIFF_FLOOR_SHARE) -> tuple[np.ndarray, np.ndarray]:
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


def verdict_flips(verdict: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Masks (as :func:`cliffs`) of neighbouring cells whose verdict differs (1.0 / 0.0; NaN, an empty
    or unbuilt cell, flips with nothing)."""
    with np.errstate(invalid="ignore"):
        fx = np.abs(np.diff(verdict, axis=0)) > 0.5
        fy = np.abs(np.diff(verdict, axis=1)) > 0.5
    return fx, fy


def edge_segments(jx: np.ndarray, jy: np.ndarray, ex: np.ndarray, ey: np.ndarray) -> list:
    """Line segments on the cell edges that the masks mark: ``jx[p, q]`` is the edge between cells
    (p, q) and (p + 1, q), a vertical segment at x = ex[p + 1]; ``jy[p, q]`` the horizontal one between
    (p, q) and (p, q + 1)."""
    segs = [((ex[p + 1], ey[q]), (ex[p + 1], ey[q + 1])) for p, q in zip(*np.nonzero(jx))]
    segs += [((ex[p], ey[q + 1]), (ex[p + 1], ey[q + 1])) for p, q in zip(*np.nonzero(jy))]
    return segs


def feasible_stretches(feasible: np.ndarray, ys: np.ndarray, evaluated: np.ndarray | None = None) -> list[dict]:
    """Per first-axis line of a gridded feasible mask (shape (len(xs), len(ys))), the runs of
    neighbouring feasible cells along the second axis: the first and last feasible value, the cells,
    and the width bracketed by the grid: at least (cells - 1) steps, less than the distance between the
    nearest cells beyond the run that fail (unbounded where the run reaches the end of the map).

    ``evaluated`` (the same shape; all when None) marks the cells an unfinished sweep has evaluated: a
    cell not evaluated yet breaks a run (it is not known to pass) but does not bound it (it may pass),
    so the bracket holds whatever the rest of the sweep finds."""
    out = []
    known = np.ones(feasible.shape, bool) if evaluated is None else np.asarray(evaluated, bool)
    for p, line in enumerate(feasible):
        passing = line.astype(bool) & known[p]
        failing = np.nonzero(known[p] & ~passing)[0]
        padded = np.concatenate([[False], passing, [False]])
        starts = np.nonzero(padded[1:] & ~padded[:-1])[0]
        ends = np.nonzero(~padded[1:] & padded[:-1])[0] - 1
        for s, e in zip(starts, ends):
            below, above = failing[failing < s], failing[failing > e]
            bounded = below.size and above.size
            out.append({"line": p, "first": float(ys[s]), "last": float(ys[e]), "cells": int(e - s + 1),
                        "width_at_least": float(ys[e] - ys[s]),
                        "width_below": float(ys[above[0]] - ys[below[-1]]) if bounded else math.inf})
    return out
