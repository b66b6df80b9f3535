"""``strainwave sweep``: evaluate a design space on Dask and write it as Parquet; ``strainwave sweep-plot``:
maps and Pareto fronts of a finished (or partly finished) sweep.

Every option is checked before a worker starts and before anything is written: a bad range, seed,
size or scheduler address is one line and exit code 2. A sweep stopped (Ctrl-C, a lost machine)
resumes when the same command is run again. Progress goes to
stderr, results to stdout. Formats and storage: :mod:`strainwave.design.sweep`,
:mod:`strainwave.design.sweep_store`.
"""

from __future__ import annotations

import os
import signal
from collections import Counter
import sys
import time
from pathlib import Path

from strainwave.cli.common import UsageError, design_argument, int_in, positive_int
from strainwave.cli.plot import MAX_DPI, MIN_DPI


def _duration(seconds: float) -> str:
    if seconds != seconds or seconds == float("inf"):
        return "--:--"
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    return f"{h}:{rest // 60:02d}:{rest % 60:02d}" if h else f"{rest // 60:02d}:{rest % 60:02d}"


def progress_bar(stream=None, width: int = 30):
    """A progress callback drawing ``[#####     ] done/total designs, designs/s, time left`` on ``stream``
    (stderr by default): redrawn in place on a terminal, a line every few seconds elsewhere."""
    stream = sys.stderr if stream is None else stream
    tty = stream.isatty()
    last = [0.0]

    def show(p) -> None:
        now = time.monotonic()
        if not tty and p.done < p.total and now - last[0] < 5.0:
            return                                  # a log file gets a line every few seconds
        last[0] = now
        filled = int(width * p.done / p.total) if p.total else width
        line = (f"[{'#' * filled}{' ' * (width - filled)}] {p.done}/{p.total} designs, "
                f"{p.rate:.1f} designs/s, {_duration(p.remaining_seconds)} left")
        stream.write(("\r" + line + ("\n" if p.done >= p.total else "")) if tty else line + "\n")
        stream.flush()
    return show


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


def _client(args):
    """A Dask client: the cluster at --scheduler, or a local one with --workers processes."""
    import logging

    from dask.distributed import Client, LocalCluster
    if args.scheduler:
        return Client(args.scheduler, timeout="30s"), None
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=":0", silence_logs=logging.ERROR)
    return Client(cluster), cluster


def _plural(n: int, word: str, plural: str | None = None) -> str:
    return f"{n} {word if n == 1 else plural or word + 's'}"


def header_line(spec, name: str) -> str:
    """The line a sweep starts with: its digest, size, how its points are drawn, batches and axes."""
    drawn = f" (method {spec.method}, seed {spec.seed}, {spec.samples} samples)" if spec.method != "grid" else ""
    return (f"sweep {spec.digest()}: {_plural(spec.size, 'design')} of {name}{drawn} in "
            f"{_plural(spec.batches, 'batch', 'batches')} of up to {spec.batch_size}, varying "
            + ", ".join(a.text for a in spec.axes))


def summary_line(output, rows: int, run) -> str:
    """The first line of the result: the designs in ``output`` and what this run (a SweepRun) did."""
    if run.evaluated == 0:         # a rate of 0.0 designs/s would read as a stalled cluster
        now = f"{run.skipped} from an earlier run; nothing evaluated now: every batch was already finished"
    else:
        rate = run.evaluated / run.seconds if run.seconds > 0 else 0.0
        busy = (f" (at most {run.batches} busy: a batch is one worker's task; a smaller --batch-size spreads the work)"
                if run.batches < run.workers else "")
        now = (f"{run.skipped} from an earlier run, {run.evaluated} evaluated now in {run.seconds:.1f} s on "
               f"{_plural(run.workers, 'worker')}{busy}, {rate:.1f} designs/s")
    return f"{output}: {_plural(rows, 'design')} ({now})"


def check_scheduler(address: str) -> None:
    """Refuse a --scheduler that is no Dask address before anything is written: Dask itself finds
    out only when connecting, with a traceback."""
    from distributed.comm.addressing import get_address_host_port, normalize_address
    try:
        normalize_address(address)
        port = get_address_host_port(address)[1]
    except ValueError as exc:
        raise UsageError(f"--scheduler {address!r}: give a Dask scheduler's address, [tcp://]host:port, e.g. "
                         f"tcp://host:8786 ({exc})") from None
    if not 0 < port < 65536:
        raise UsageError(f"--scheduler {address!r}: the port must lie between 1 and 65535, got {port}")


def _cmd_sweep(args) -> int:
    from strainwave.design.files import example_path, read_design_table
    from strainwave.design.sweep import end_warnings, make_spec
    from strainwave.design.sweep_store import check_store, run_sweep
    from strainwave.outputs.paths import check_folder_writable
    if args.workers is not None and args.scheduler:
        raise UsageError("--workers sizes the local cluster; an existing one (--scheduler) has its own workers")
    if args.scheduler:
        check_scheduler(args.scheduler)
    path = args.file if args.file is not None else example_path()
    base = read_design_table(path)
    base.setdefault("name", path.stem)
    method = args.method or ("sobol" if args.samples is not None else "grid")
    spec = make_spec(base, args.vary, method, args.samples, args.seed, args.batch_size)
    for warning in end_warnings(spec):
        print(f"strainwave: warning: {warning}", file=sys.stderr)
    print(header_line(spec, base["name"]), file=sys.stderr)
    # Refusals (another sweep there, a file in the way, an unwritable folder) before a worker starts;
    # the folder is written only once the cluster is there (run_sweep), so a scheduler that cannot
    # be reached leaves nothing behind.
    check_folder_writable(args.output.parent, create=True)
    check_store(args.output, spec, args.force)
    args.workers = args.workers or os.cpu_count() or 1
    client, cluster = _client(args)
    # A batch system (or `kill`) stops a job with SIGTERM: stop as on Ctrl-C, keeping every finished batch.
    previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        run = run_sweep(spec, args.output, client, force=args.force,
                        progress=None if args.quiet else progress_bar())
    except KeyboardInterrupt:
        print(f"strainwave: sweep stopped; the finished batches are kept in {args.output}: run the same "
              "command again to resume", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)
        client.close()
        if cluster is not None:
            cluster.close()
    from strainwave.design.sweep_store import read_sweep
    table = read_sweep(args.output)
    print(summary_line(args.output, table.num_rows, run))
    print("\n".join(outcome_lines(table)))
    return 0


def outcome_lines(table) -> list[str]:
    """The sweep's outcome under its summary line: how many pass, cannot be built or failed, the most
    common reasons, and, where no design could be evaluated, what usually causes that."""
    status = table.column("status").to_pylist()
    passed = table.column("passed").to_pylist() if "passed" in table.column_names else []
    lines = [f"  {sum(p is True for p in passed)} pass every check, {status.count('invalid')} cannot be built, "
             f"{status.count('error')} raised an unexpected error (column 'reason' says why)"]
    # Grouped by the key the message names (its numbers differ from design to design).
    reasons = [r for r in table.column("reason").to_pylist() if r]
    by_key = Counter(r.split(": ", 1)[0] for r in reasons)
    for key, n in by_key.most_common(3):
        example = next(r for r in reasons if r.startswith(key + ": "))
        lines.append(f"  {n} on {key}, e.g. {example}")
    if status and all(s == "invalid" for s in status):
        lines.append("  no design of the sweep could be built (reasons above): usually the base file pins a key that "
                     "depends on a varied one (l_a = rack.convex_center_offset with rack.pressure_angle_deg varied "
                     "breaks every design); then leave it out of the base file (docs/sweeps.md)")
    return lines


def _cmd_sweep_plot(args) -> int:
    from strainwave.design.sweep_store import read_manifest, read_sweep
    manifest = read_manifest(args.sweep)
    table = read_sweep(args.sweep)
    out = args.out
    if out.exists() and not out.is_dir():
        raise UsageError(f"{out} exists and is not a folder")
    status = table.column("status").to_pylist()
    if "ok" not in status:
        reasons = [r for r in table.column("reason").to_pylist() if r]
        example = f" (column 'reason'; e.g. {reasons[0]})" if reasons else ""
        raise UsageError(f"{args.sweep}: none of its {table.num_rows} designs could be evaluated{example}: "
                         "there is nothing to map")
    from strainwave.outputs.sweep_plots import plot_sweep
    inputs = [a["key"] for a in manifest["spec"]["axes"]]
    if table.num_rows < manifest["designs"]:
        print(f"strainwave: the sweep is unfinished: {table.num_rows} of {manifest['designs']} designs are mapped",
              file=sys.stderr)
    import numpy as np
    grids = {a["key"]: np.linspace(a["low"], a["high"], a["count"]) for a in manifest["spec"]["axes"]
             if a["count"] is not None}
    paths, summaries = plot_sweep(table, inputs, out, force=args.force, dpi=args.dpi, grid_values=grids,
                                  symbols={k: input_symbol(k) for k in inputs})
    for path in paths:
        print(f"wrote {path}")
    for summary in summaries:
        print(summary)
    return 0


def input_symbol(key: str) -> tuple[str, str]:
    """A varied key's symbol and unit as the designer's form gives them (('e_a', 'mm')), for its axes."""
    from strainwave.web.schema import PARAMS
    param = PARAMS.get(key)
    if param is None:
        return "", "deg" if key.endswith("_deg") else ""
    return param.symbol, param.unit


def register(subparsers) -> None:
    """Add ``sweep`` and ``sweep-plot`` to the ``strainwave`` parser."""
    p = subparsers.add_parser("sweep", help="evaluate a design space in batches on Dask; write Parquet",
                              description="Vary design-file keys (section.key, the file's units; degrees for "
                                          "*_deg keys) over a grid or a sampled box and evaluate every design.")
    design_argument(p)
    # The limit is design.sweep's MAX_DESIGNS (a test holds the two together; see --batch-size).
    p.add_argument("--vary", action="append", default=[], metavar="KEY=LOW:HIGH[:COUNT]",
                   help="a varied key: low:high:count for a grid (every combination), low:high for a box "
                        "sampled with --samples (repeat for each key); a sweep has at most 10 000 000 "
                        "designs: split a larger space into several sweeps")
    p.add_argument("--samples", type=positive_int,
                   help="designs drawn from the --vary boxes (at most 10 000 000)")
    p.add_argument("--method", choices=("grid", "sobol", "random"),
                   help="grid: every combination of the --vary grids; sobol: a Sobol sequence over the --vary "
                        "boxes; random: uniform random draws from them (default grid, or sobol when --samples "
                        "is given)")
    p.add_argument("--seed", type=int, help="seed of --method sobol or random, 0 or more (default 0)")
    p.add_argument("-o", "--output", type=Path, required=True,
                   help="Parquet dataset folder to write (one part per batch); an unfinished one is resumed")
    # The default is design.sweep's DEFAULT_BATCH_SIZE (a test holds the two together): importing
    # that module here would load NumPy and the method for every `strainwave --help`.
    p.add_argument("--batch-size", type=positive_int, default=None,
                   help="designs per Dask task (default 200)")
    p.add_argument("--workers", type=positive_int, help="processes of the local cluster (default: one per core)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="use an existing Dask cluster, e.g. tcp://host:8786 "
                                                           "(strainwave must be installed on its workers)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--force", action="store_true", help="start over in a folder that holds another sweep")
    p.set_defaults(func=_cmd_sweep)

    p = subparsers.add_parser("sweep-plot", help="maps of a sweep's checks and feasible region, Pareto fronts",
                              description="PNG and SVG maps of each check's pass region and margin over pairs of "
                                          "varied inputs, the feasible region with its cliffs, the Pareto front, "
                                          "and one self-contained HTML page with all of them.")
    p.add_argument("sweep", type=Path, help="the folder strainwave sweep wrote")
    p.add_argument("-o", "--out", type=Path, default=Path("sweep-plots"), help="folder to write into (default sweep-plots)")
    p.add_argument("--dpi", type=int_in(MIN_DPI, MAX_DPI, "a larger PNG would take gigabytes"), default=120,
                   help=f"PNG resolution, {MIN_DPI} to {MAX_DPI} (default 120)")
    p.add_argument("--force", action="store_true", help="overwrite existing files")
    p.set_defaults(func=_cmd_sweep_plot)
