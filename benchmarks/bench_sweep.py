"""Benchmark: design-space sweeps of the paper's drive over a_0 and e_a on a local Dask cluster.

1. Throughput with 1 and with 2 worker processes on the same small grid (``--speedup-designs``), each
   from one ``strainwave sweep`` command, and the speed-up.
2. The full sweep (``--designs``, default 10 000: a 100 x 100 grid, a_0 14.7-15.5 deg, e_a 0.0884-0.0934 mm,
   the box around the band of racks that pass every check: docs/sweeps.md) from one command on
   ``--workers`` processes, resumable: if stopped, the same benchmark command goes on
   where it stopped (``--out`` keeps the parts). Then ``strainwave sweep-plot`` draws its maps.

Designs per second come from the command's own summary line (evaluation time, not the cluster's start).
The base design is benchmarks/data/paper-drive-band-base.toml. The last line is one JSON object.
``--smoke``: 4 designs in each sweep, the full one on 1 worker and in a temporary folder unless
``--out`` is given (benchmarks/smoke.py).

    nice .venv/bin/python benchmarks/bench_sweep.py [--designs N] [--speedup-designs N] [--out DIR] [--smoke]
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
BASE = HERE / "data" / "paper-drive-band-base.toml"
#: The swept box (file units): wide enough in a_0 to show where the band starts and closes, narrow
#: enough in e_a (0.05 um steps at 100 points) that the band, ~0.12 um wide at a_0 = 15 deg, is resolved.
PRESSURE_ANGLE_DEG = (14.7, 15.5)
CONVEX_CENTER_SHIFT = (0.0884, 0.0934)


def sweep(out: Path, side_a: int, side_e: int, workers: int, batch: int) -> dict:
    cmd = [sys.executable, "-m", "strainwave", "sweep", str(BASE),
           "--vary", "rack.pressure_angle_deg={:g}:{:g}:{}".format(*PRESSURE_ANGLE_DEG, side_a),
           "--vary", "rack.convex_center_shift={:g}:{:g}:{}".format(*CONVEX_CENTER_SHIFT, side_e),
           "--workers", str(workers), "--batch-size", str(batch), "-o", str(out)]
    t = time.perf_counter()
    done = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t
    if done.returncode == 130:
        # Stopped (Ctrl-C or SIGTERM): the finished batches are kept; the same command resumes.
        print(done.stdout.strip())
        print(f"sweep stopped after {wall:.0f} s; run the same benchmark command again to resume it")
        raise SystemExit(130)
    if done.returncode:
        raise SystemExit(f"strainwave sweep failed (exit {done.returncode}): {done.stdout.strip()}")
    print(done.stdout.strip())
    figures = read_summary(done.stdout)
    if figures is None:
        raise SystemExit("bench_sweep: the sweep's summary line (designs, seconds, workers, designs/s) is not in its "
                         "output above: has its wording changed?")
    return {**figures, "wall_s_with_cluster_start": round(wall, 1)}


#: The summary line of `strainwave sweep` (cli/sweep.py summary_line), with or without its note on busy workers.
SUMMARY = re.compile(r"(\d+) designs? \((\d+) from an earlier run, (\d+) evaluated now in ([\d.]+) s on (\d+) "
                     r"workers?(?: \([^)]*\))?, ([\d.]+) designs/s\)")


def read_summary(text: str) -> dict | None:
    """The figures of the sweep's summary line in ``text``, None where there is none."""
    m = SUMMARY.search(text)
    if m is None:
        return None
    return {"designs": int(m[1]), "resumed": int(m[2]), "evaluated": int(m[3]), "seconds": float(m[4]),
            "workers": int(m[5]), "designs_per_s": float(m[6])}


def main() -> None:
    import smoke                # here, not above: tests/test_sweep.py loads this file without its folder on the path
    parser = smoke.parser(__doc__)
    parser.add_argument("--designs", type=int, default=10_000, help="the full sweep's size (0: skip it)")
    parser.add_argument("--speedup-designs", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, help="the full sweep's store, kept so that a stopped sweep resumes "
                        "(default bench-sweep.parquet; with --smoke a temporary one)")
    parser.add_argument("--skip-speedup", action="store_true")
    args = smoke.parse_args(parser, {"designs": 4, "speedup_designs": 4, "workers": 1})
    with tempfile.TemporaryDirectory(prefix="strainwave-bench-") as tmp:
        tmp = Path(tmp)
        out = args.out or (tmp / "full.parquet" if args.smoke else Path("bench-sweep.parquet"))
        print(json.dumps(run(args, out, tmp)))


def run(args, out: Path, tmp: Path) -> dict:
    """The benchmark's figures: the speed-up's sweeps in ``tmp``, the full sweep's in ``out``."""
    result = {}
    if not args.skip_speedup:
        side = max(2, round(math.sqrt(args.speedup_designs)))
        one = sweep(tmp / "w1.parquet", side, side, 1, max(1, side * side // 8))
        two = sweep(tmp / "w2.parquet", side, side, 2, max(1, side * side // 8))
        result["speedup_1_to_2_workers"] = round(two["designs_per_s"] / one["designs_per_s"], 2)
        result["one_worker"], result["two_workers"] = one, two
        print(f"1 worker {one['designs_per_s']:.2f} designs/s, 2 workers {two['designs_per_s']:.2f} designs/s: "
              f"speed-up {result['speedup_1_to_2_workers']:.2f}")
    if args.designs == 0:                           # --designs 0: the speed-up only
        return result
    side = round(math.sqrt(args.designs))
    result["full"] = sweep(out, side, side, args.workers, 200)
    plots = out.with_name(out.stem + "-plots")
    subprocess.run([sys.executable, "-m", "strainwave", "sweep-plot", str(out), "-o", str(plots), "--force"],
                   check=True, stdout=subprocess.DEVNULL)
    result["plots"] = str(plots)
    return result


if __name__ == "__main__":
    main()
