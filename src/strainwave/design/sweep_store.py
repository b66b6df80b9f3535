"""A sweep on disk, and running one on a Dask cluster so that it can be stopped and resumed.

The output is a Parquet dataset: a folder (``sweep.parquet``) with one part file per finished batch,
``part-<batch>.parquet``, and a manifest ``_sweep.json`` holding the sweep's spec and its digest
(readers of Parquet datasets skip names starting with ``_`` or ``.``). A part file is written under a
hidden name and renamed when complete, so a stop never leaves half a batch. Running the same sweep
again evaluates only the batches that have no part file; a different spec is refused.

Batches run coarse to fine (:func:`batch_order`): a grid's batches are runs of neighbouring designs,
so a sweep stopped part-way has covered the whole space at a coarser spacing rather than one end of it,
and its maps show every region.

Workers only evaluate (:func:`strainwave.design.sweep.evaluate_batch`); this process writes every
file, so a remote cluster (``--scheduler``) needs no shared disk. At most a few batches per worker
are in flight at once, so the scheduler never holds a million tasks.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from strainwave.design.sweep import SweepSpec, evaluate_batch
from strainwave.errors import UsageError

MANIFEST = "_sweep.json"


def part_path(out: Path, batch: int) -> Path:
    return out / f"part-{batch:06d}.parquet"


def batch_order(count: int) -> list[int]:
    """The batches 0 .. count-1, coarse to fine: 0, then every 2^k-th batch for falling k (each batch
    once), so the first n run batches are spread evenly over the whole sweep for every n."""
    order, seen = [], set()
    stride = 1 << max(0, (count - 1).bit_length())
    while stride >= 1:
        for b in range(0, count, stride):
            if b not in seen:
                seen.add(b)
                order.append(b)
        stride //= 2
    return order


def finished_batches(out: Path, spec: SweepSpec) -> set[int]:
    """Batches of ``spec`` already written to ``out``."""
    return {b for b in range(spec.batches) if part_path(out, b).exists()}


def _other_sweep(out: Path, spec: SweepSpec) -> tuple[bool, str | None]:
    """(whether ``out`` is a non-empty folder that does not hold ``spec``'s sweep, the digest of the
    sweep it holds or None)."""
    if not (out.is_dir() and any(out.iterdir())):
        return False, None
    try:
        old = json.loads((out / MANIFEST).read_text(encoding="utf-8")).get("digest")
    except (OSError, ValueError, AttributeError):   # no manifest, or not one a sweep wrote: not a sweep
        old = None
    return old != spec.digest(), old


def check_store(out: Path, spec: SweepSpec, force: bool = False) -> set[int]:
    """Refuse ``out`` for ``spec``, writing nothing: a path that is a file, a folder that holds
    something else, or a sweep of another spec (unless ``force``, which starts over). Returns the
    batches already done there (none when ``force`` is to start over)."""
    if out.exists() and not out.is_dir():
        raise UsageError(f"{out} is a file; a sweep writes a folder of Parquet parts; choose another -o")
    other, old = _other_sweep(out, spec)
    if other and not force:
        raise UsageError(
            f"{out} holds a different sweep (spec {old}, this one {spec.digest()}): a sweep resumes only "
            "with the same base file and options; choose another -o or pass --force to start over"
            if old else f"{out} exists and is not a sweep; choose another -o or pass --force")
    return set() if other or not out.is_dir() else finished_batches(out, spec)


def open_store(out: Path, spec: SweepSpec, force: bool = False) -> set[int]:
    """Make ``out`` ready for ``spec`` and return the batches already done there (refusals:
    :func:`check_store`; ``force`` removes another sweep's parts)."""
    check_store(out, spec, force)
    if _other_sweep(out, spec)[0]:
        for p in out.glob("part-*.parquet"):
            p.unlink()
    out.mkdir(parents=True, exist_ok=True)
    text = json.dumps({"digest": spec.digest(), "designs": spec.size, "batches": spec.batches,
                       "spec": spec.as_dict()}, indent=1)
    tmp = out / f".{MANIFEST}.tmp"
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, out / MANIFEST)
    return finished_batches(out, spec)


def write_batch(out: Path, batch: int, records: list[dict]) -> Path:
    """Write one batch's records as a part file, atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    path = part_path(out, batch)
    tmp = out / f".{path.name}.tmp"
    pq.write_table(pa.Table.from_pylist(records), tmp)
    os.replace(tmp, path)
    return path


def read_manifest(out: Path) -> dict:
    """The manifest of a sweep folder (its spec, digest, size)."""
    path = out / MANIFEST
    if not path.exists():
        raise UsageError(f"{out} is not a sweep folder (no {MANIFEST}; strainwave sweep -o writes one)")
    return json.loads(path.read_text(encoding="utf-8"))


def read_sweep(out: Path):
    """Every row of a sweep folder as one ``pyarrow.Table``, sorted by design index.

    Columns that are empty in one batch (a check not applicable to any of its designs) take the type
    they have in the others.
    """
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.parquet as pq
    parts = sorted(out.glob("part-*.parquet"))
    if not parts:
        raise UsageError(f"{out} holds no finished batch of a sweep")
    table = pa.concat_tables([pq.read_table(p) for p in parts], promote_options="permissive")
    return table.take(pc.sort_indices(table, [("design_index", "ascending")]))


@dataclass(frozen=True)
class Progress:
    """Where a running sweep stands (designs of this run and of the whole sweep)."""

    done: int                       #: designs finished, earlier runs included
    total: int
    rate: float                     #: designs per second in this run
    remaining_seconds: float


@dataclass(frozen=True)
class SweepRun:
    evaluated: int                  #: designs evaluated in this run
    skipped: int                    #: designs found finished from an earlier run
    seconds: float
    workers: int
    batches: int                    #: batches evaluated in this run (a batch is one worker's task)


def run_sweep(spec: SweepSpec, out: Path, client, force: bool = False, progress=None,
              in_flight_per_worker: int = 2) -> SweepRun:
    """Evaluate every batch of ``spec`` not yet in ``out`` on a ``dask.distributed`` client.

    ``progress(Progress)`` is called after each finished batch.
    """
    from dask.distributed import as_completed
    done = open_store(out, spec, force)
    todo = [b for b in batch_order(spec.batches) if b not in done]
    skipped = sum(len(spec.batch_range(b)) for b in done)
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    points = spec.points()
    pending = iter(todo)
    t0 = time.perf_counter()
    evaluated = 0

    def submit(batch: int):
        rows = spec.batch_rows(batch, points)
        return client.submit(evaluate_batch, spec.base, rows, key=f"strainwave-batch-{spec.digest()}-{batch}")

    first = [submit(b) for _, b in zip(range(workers * in_flight_per_worker), pending)]
    queue = as_completed(first, with_results=True)
    batch_of = {f.key: int(f.key.rsplit("-", 1)[1]) for f in first}
    for future, records in queue:
        write_batch(out, batch_of.pop(future.key), records)
        evaluated += len(records)
        nxt = next(pending, None)
        if nxt is not None:
            f = submit(nxt)
            batch_of[f.key] = nxt
            queue.add(f)
        if progress is not None:
            elapsed = time.perf_counter() - t0
            rate = evaluated / elapsed if elapsed > 0 else float("inf")
            left = spec.size - skipped - evaluated
            progress(Progress(skipped + evaluated, spec.size, rate, left / rate if rate > 0 else float("inf")))
    return SweepRun(evaluated, skipped, time.perf_counter() - t0, workers, len(todo))

