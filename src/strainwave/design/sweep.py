"""Design-space sweeps: many designs made from one base design file, evaluated in batches.

A sweep varies design-file keys (dotted ``section.key``, in the file's units: mm, degrees for
``*_deg`` keys) over a grid (``low:high:count`` per key, every combination) or over a box sampled by
a scrambled Sobol sequence or uniformly at random (``low:high`` per key, ``samples`` points, a seed).
Every design is built from the base file's table with the varied keys replaced, validated and
evaluated exactly as ``strainwave design`` would (:func:`strainwave.design.pipeline.evaluate`), and
flattened into one record: the varied inputs, every scalar key figure, each check's value, margin
(where the check has one) and pass, and, for a design that cannot be built, the reason.

:func:`make_spec` refuses, before any design is evaluated, a range whose ends break a rule of the
varied key (those the file reader checks, the rack's own values included, e.g. 1 <= a_0 < 45 deg), a key the evaluation does not read (:data:`ANALYSE_ONLY_KEYS`),
a negative seed and a sweep of more than :data:`MAX_DESIGNS` designs. A design that is valid at both
ends of a range but cannot be built in between is a row with its reason.

:func:`evaluate_batch` is the unit of work of a distributed sweep (one task evaluates hundreds of
designs, so the scheduler's per-task overhead is spread over them). Storage and resuming live in
:mod:`strainwave.design.sweep_store`. No equations of the paper here.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import re
import time
import warnings
from dataclasses import dataclass

import numpy as np

from strainwave import __version__
from strainwave.design.asbuilt_files import Errors, Face, LoadSettings, section_keys
from strainwave.design.files import design_from_dict
from strainwave.errors import DesignError, GeometryError, UsageError
from strainwave.memory import retain_freed_memory

METHODS = ("grid", "sobol", "random")

#: Designs per task by default: a few seconds of work, so Dask's ~1 ms per-task cost is negligible
#: while a stopped sweep loses little and the progress bar still moves.
DEFAULT_BATCH_SIZE = 200

#: Most designs one sweep takes. The driver holds every design's point (8 bytes per varied key:
#: 160 MB for 10 million designs over two keys, 320-520 MB while a grid or a Sobol sample is drawn),
#: while a batch in flight costs it only ~40 kB of rows and ~3 MB of records: the points decide.
#: A larger space is split into several sweeps (narrower ranges, each with its own -o).
MAX_DESIGNS = 10_000_000

#: Design-file keys only ``strainwave analyse`` reads (the as-built [errors], [load] and the face
#: keys of [drive] for coning, docs/asbuilt.md): :func:`strainwave.design.pipeline.evaluate` never
#: looks at them, so varying one would change no column of a sweep.
ANALYSE_ONLY_KEYS = frozenset(
    [f"errors.{k}" for k in section_keys(Errors)] + [f"load.{k}" for k in section_keys(LoadSettings)]
    + [f"drive.{k}" for k in section_keys(Face)])

_VARY = re.compile(r"^(?P<key>[A-Za-z_][\w]*\.[A-Za-z_]\w*)=(?P<range>[^=]+)$")


@dataclass(frozen=True)
class Axis:
    """One varied design-file key: the values ``low`` .. ``high`` (file units), ``count`` grid points
    (None for a sampled box)."""

    key: str
    low: float
    high: float
    count: int | None = None
    integer: bool = False           #: a whole-number key (tooth numbers): values are rounded

    @property
    def text(self) -> str:
        return f"{self.key}={self.low:g}:{self.high:g}" + (f":{self.count}" if self.count is not None else "")

    def values(self) -> np.ndarray:
        """The grid values of this axis."""
        return np.linspace(self.low, self.high, self.count)


def parse_vary(text: str) -> Axis:
    """``section.key=low:high:count`` (a grid) or ``section.key=low:high`` (a box to sample)."""
    m = _VARY.match(text.strip())
    if not m:
        raise UsageError(f"--vary {text!r}: write section.key=low:high:count (a grid) or section.key=low:high "
                         "(a box for --samples), e.g. rack.pressure_angle_deg=14:20:25")
    key, parts = m["key"], m["range"].split(":")
    if len(parts) not in (2, 3):
        raise UsageError(f"--vary {text!r}: the range is low:high:count or low:high, got {m['range']!r}")
    try:
        low, high = float(parts[0]), float(parts[1])
    except ValueError:
        raise UsageError(f"--vary {text!r}: low and high must be numbers, got {parts[0]!r} and {parts[1]!r}") from None
    if not (math.isfinite(low) and math.isfinite(high)):
        raise UsageError(f"--vary {text!r}: low and high must be finite")
    if low > high:
        raise UsageError(f"--vary {text!r}: low {low:g} is above high {high:g}")
    count = None
    if len(parts) == 3:
        try:
            count = int(parts[2])
        except ValueError:
            raise UsageError(f"--vary {text!r}: the count must be a whole number, got {parts[2]!r}") from None
        if count < 1:
            raise UsageError(f"--vary {text!r}: the count must be at least 1, got {count}")
        if count == 1 and low != high:
            raise UsageError(f"--vary {text!r}: one point cannot span {low:g}..{high:g}; give low = high or count >= 2")
        if count > 1 and low == high:
            raise UsageError(f"--vary {text!r}: {count} points of {low:g}..{high:g} are {count} copies of one design; "
                             "give count 1 or a range")
    return Axis(key, low, high, count)


def _with_values(base: dict, values: dict) -> dict:
    data = copy.deepcopy(base)
    for key, value in values.items():
        section, name = key.split(".")
        table = data.setdefault(section, {})
        if not isinstance(table, dict):
            raise DesignError(section, f"[{section}] must be a table")
        table[name] = value
    return data


def _typed_axis(base: dict, axis: Axis) -> Axis:
    """The axis checked against the base file: the key is a number the file takes and the sweep's
    evaluation reads, whole-number keys get whole-number ends, and each end (the other keys at their
    base values) passes the file's rules (:func:`design_from_dict`, the rack's own values included). Whether the geometry can be
    built there is the sweep's to find out (see :func:`end_warnings`)."""
    if axis.key in ANALYSE_ONLY_KEYS:
        raise UsageError(f"--vary {axis.text}: {axis.key} is read by `strainwave analyse` only (the drive as "
                         "built), not by the sweep's evaluation: varying it would change no column")
    section, name = axis.key.split(".")
    current = base.get(section, {}).get(name) if isinstance(base.get(section), dict) else None
    if isinstance(current, (str, bool)):
        raise UsageError(f"--vary {axis.text}: {axis.key} is {current!r} in the base file, not a number")
    # A whole-number key refuses a float such as 2.0: that tells the two kinds apart.
    integer = False
    try:
        design_from_dict(_with_values(base, {axis.key: float(axis.low)}))
    except DesignError as exc:
        integer = exc.key == axis.key and "integer" in exc.rule
    if integer:
        if axis.low != int(axis.low) or axis.high != int(axis.high):
            raise UsageError(f"--vary {axis.text}: {axis.key} is a whole number; give whole-number ends")
        if axis.count is not None and axis.count > 1 and (axis.high - axis.low) % (axis.count - 1):
            raise UsageError(f"--vary {axis.text}: {axis.count} points do not fall on whole numbers between "
                             f"{axis.low:g} and {axis.high:g}")
    typed = Axis(axis.key, axis.low, axis.high, axis.count, integer)
    for end in dict.fromkeys((axis.low, axis.high)):
        try:
            design_from_dict(_with_values(base, {axis.key: int(end) if integer else end}))
        except DesignError as exc:
            raise UsageError(f"--vary {axis.text}: at {axis.key} = {end:g}, {exc}") from None
    return typed


@dataclass(frozen=True)
class SweepSpec:
    """What a sweep evaluates: the base file's table, the axes, how points are drawn, the batch size."""

    base: dict
    axes: tuple
    method: str = "grid"
    samples: int | None = None
    seed: int = 0
    batch_size: int = DEFAULT_BATCH_SIZE

    @property
    def size(self) -> int:
        return math.prod(a.count for a in self.axes) if self.method == "grid" else self.samples

    @property
    def batches(self) -> int:
        return -(-self.size // self.batch_size)

    def as_dict(self) -> dict:
        return {"format": 1, "strainwave": __version__, "base": self.base, "method": self.method,
                "samples": self.samples, "seed": self.seed, "batch_size": self.batch_size,
                "axes": [{"key": a.key, "low": a.low, "high": a.high, "count": a.count, "integer": a.integer}
                         for a in self.axes]}

    def digest(self) -> str:
        """A hash of everything that decides the rows: a resumed sweep must have the same one."""
        return hashlib.sha256(json.dumps(self.as_dict(), sort_keys=True).encode()).hexdigest()[:16]

    def points(self) -> np.ndarray:
        """(size, len(axes)) values of the varied keys, in the file's units; the first axis varies slowest."""
        if self.method == "grid":
            mesh = np.meshgrid(*(a.values() for a in self.axes), indexing="ij")
            pts = np.stack([g.ravel() for g in mesh], axis=1)
        else:
            k = len(self.axes)
            if self.method == "sobol":
                from scipy.stats import qmc
                with warnings.catch_warnings():
                    # Sobol's balance holds for powers of two; any other count is still well spread.
                    warnings.simplefilter("ignore", UserWarning)
                    unit = qmc.Sobol(k, scramble=True, seed=self.seed).random(self.samples)
            else:
                unit = np.random.default_rng(self.seed).random((self.samples, k))
            low = np.array([a.low for a in self.axes])
            high = np.array([a.high for a in self.axes])
            pts = low + unit * (high - low)
        for j, a in enumerate(self.axes):
            if a.integer:
                pts[:, j] = np.round(pts[:, j])
        return pts

    def batch_range(self, batch: int) -> range:
        """Design indices of one batch."""
        return range(batch * self.batch_size, min(self.size, (batch + 1) * self.batch_size))

    def batch_rows(self, batch: int, points: np.ndarray | None = None) -> list[tuple[int, dict]]:
        """(design index, {key: value}) of the designs in one batch (``points``: :meth:`points`, if drawn)."""
        pts = self.points() if points is None else points
        return [(i, {a.key: (int(v) if a.integer else float(v)) for a, v in zip(self.axes, pts[i])})
                for i in self.batch_range(batch)]


def make_spec(base: dict, vary: list[str], method: str = "grid", samples: int | None = None,
              seed: int | None = None, batch_size: int | None = None) -> SweepSpec:
    """Parse and check a sweep's options against the base file; raise UsageError on the first problem.
    ``seed`` None: 0 for a sampled sweep; a grid draws nothing and refuses one. ``batch_size`` None:
    :data:`DEFAULT_BATCH_SIZE`."""
    batch_size = DEFAULT_BATCH_SIZE if batch_size is None else batch_size
    if not vary:
        raise UsageError("give at least one --vary section.key=low:high:count")
    if method not in METHODS:
        raise UsageError(f"--method must be one of {', '.join(METHODS)}, got {method!r}")
    if batch_size < 1:
        raise UsageError(f"--batch-size must be at least 1, got {batch_size}")
    # NumPy's and SciPy's generators refuse a negative seed, but only when the points are drawn,
    # after the sweep's folder is written: refuse it here, whatever the method.
    if method == "grid" and seed is not None:
        # A seed there would change the sweep's identity (and refuse its resumption) for nothing.
        raise UsageError("--seed seeds the drawn points of --method sobol or random; a grid draws none")
    seed = 0 if seed is None else seed
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise UsageError(f"--seed must be a whole number from 0 up, got {seed}")
    design_from_dict(base)                          # the base file itself must be valid
    axes = [parse_vary(v) for v in vary]
    seen = set()
    for a in axes:
        if a.key in seen:
            raise UsageError(f"--vary {a.text}: {a.key} is varied twice")
        seen.add(a.key)
    if method == "grid":
        if samples is not None:
            raise UsageError("--samples draws points from boxes: give it with --method sobol or random")
        for a in axes:
            if a.count is None:
                raise UsageError(f"--vary {a.text}: a grid needs a count (low:high:count); for low:high boxes "
                                 "give --samples N --method sobol|random")
    else:
        if samples is None or samples < 1:
            raise UsageError(f"--method {method} needs --samples N (N >= 1)")
        for a in axes:
            if a.count is not None:
                raise UsageError(f"--vary {a.text}: --method {method} samples a box; give low:high without a count")
    check_size(axes, method, samples)
    spec = SweepSpec(base, tuple(_typed_axis(base, a) for a in axes), method, samples, seed, batch_size)
    return spec


def check_size(axes, method: str, samples: int | None) -> None:
    """Refuse a sweep of more than :data:`MAX_DESIGNS` designs (before its points are drawn)."""
    size = math.prod(a.count for a in axes) if method == "grid" else samples
    if size > MAX_DESIGNS:
        what = ("--vary " + " --vary ".join(a.text for a in axes) + f": the grid has {size:,} designs"
                if method == "grid" else f"--samples {samples}: {size:,} designs")
        raise UsageError(f"{what}, more than a sweep's limit of {MAX_DESIGNS:,} (the driver "
                         "holds every design's point in memory): split the space into several sweeps (narrower "
                         "ranges or fewer points, each with its own -o)")


def end_warnings(spec: SweepSpec) -> list[str]:
    """Where the FS tooth (a rack and the tooth it cuts, or a tooth given directly) cannot be built at
    an axis' ends (the other keys at their base values): such a design is a row with its reason, but a
    rule broken at both ends (a pinned l_a with a varied a_0 breaks tangency everywhere) usually means
    the base file pins something the sweep should derive."""
    from strainwave.design.pipeline import build_tooth
    out = []
    for a in spec.axes:
        reasons = []
        for end in dict.fromkeys((a.low, a.high)):
            try:
                build_tooth(design_from_dict(_with_values(spec.base, {a.key: int(end) if a.integer else end})))
            except (DesignError, GeometryError) as exc:
                reasons.append((end, exc))
        for end, exc in reasons:
            both = len(reasons) == 2 and getattr(reasons[0][1], "key", 0) == getattr(reasons[1][1], "key", 1)
            out.append(f"at {a.key} = {end:g} the tooth cannot be built" + (" (nor at the other end)" if both else "")
                       + f": {exc}")
            if both:
                break
    return out


def check_columns(check) -> dict:
    """value, margin (where the check has one), pass and unit of one check, under its id."""
    ident = getattr(check, "id", None) or re.sub(r"[^a-z0-9]+", "_", check.name.lower()).strip("_")
    out = {f"check.{ident}.value": _plain(check.value), f"check.{ident}.passed": bool(check.passed),
           f"check.{ident}.unit": getattr(check, "unit", "")}
    if hasattr(check, "margin"):
        out[f"check.{ident}.margin"] = _plain(check.margin)
    return out


def _plain(value):
    """A Parquet-friendly scalar: Python numbers, bools and strings; NaN as missing."""
    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, float) and value != value:
        return None
    return value


def figure_columns(figures: dict, prefix: str = "") -> dict:
    """The key figures as columns: nested tables flattened with dots, lists kept as list columns."""
    out = {}
    for key, value in figures.items():
        if isinstance(value, dict):
            out.update(figure_columns(value, f"{prefix}{key}."))
        elif isinstance(value, (list, tuple)):
            out[prefix + key] = [_plain(v) if not isinstance(v, (list, tuple)) else [_plain(x) for x in v]
                                 for v in value]
        else:
            out[prefix + key] = _plain(value)
    return out


def evaluate_design(base: dict, values: dict, accuracy=None) -> dict:
    """One design's record (see the module doc); a design that cannot be built gives its reason."""
    from strainwave.design.pipeline import Accuracy, evaluate
    record = {"status": "ok", "reason": None}
    t = time.perf_counter()
    try:
        ev = evaluate(design_from_dict(_with_values(base, values)), accuracy or Accuracy())
    except (DesignError, GeometryError) as exc:
        record.update(status="invalid", reason=str(exc))
    except Exception as exc:                        # a bug: kept as a row so one design cannot stop a sweep
        record.update(status="error", reason=f"{type(exc).__name__}: {exc}")
    else:
        record["passed"] = ev.passed
        record.update(figure_columns(ev.figures))
        for c in ev.checks:
            record.update(check_columns(c))
    record["seconds"] = time.perf_counter() - t
    return record


def evaluate_batch(base_design_dict: dict, rows: list[tuple[int, dict]], accuracy=None) -> list[dict]:
    """Records of a batch of designs: ``rows`` are (design index, {key: value}) as from
    :meth:`SweepSpec.batch_rows`. Pure: the same rows give the same records (but ``seconds``).

    The worker process keeps freed memory for the next design's temporaries (strainwave.memory), on
    any Dask cluster: the setting travels with the batch, not with the cluster's start-up."""
    retain_freed_memory()
    return [{"design_index": i, **values, **evaluate_design(base_design_dict, values, accuracy)} for i, values in rows]
