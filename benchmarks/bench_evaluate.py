"""Benchmark: one full evaluation of the paper's example (FS, CS, every check) at default accuracy.

Prints the median wall time (time.perf_counter) and CPU time (time.process_time: the machine is shared,
and CPU time is what another helper's load disturbs least) of several runs, the same for the run with
every grid refined 4x (the baseline in this process: the ratio says what the default accuracy saves),
and the largest change of any key figure between the two. The last line is one JSON object.

The process keeps freed memory for reuse, as the commands that evaluate many designs do
(strainwave.memory); the evaluation without the sensitivity runs is also timed in a worker thread, as
the web server and Dask's workers run it.

``--compare-src DIR`` also times another checkout's ``src`` (e.g. main before a change): two worker
processes, one per source tree, run one evaluation each in turn, so both see the same load, and the
ratio of their medians is printed. ``--compare-allocator`` does the same with two processes of this
tree, one with glibc's default allocator settings and one keeping freed memory, each evaluating
without the sensitivity runs in a worker thread. ``--smoke``: ``--runs 1`` (the
4x-refined evaluation keeps its 3; benchmarks/smoke.py).

    .venv/bin/python benchmarks/bench_evaluate.py [--runs N] [--compare-src /path/to/other/src] [--compare-allocator] [--smoke]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import smoke

KEY_MM = ["fs_tip_thickness_mm", "gap_addendum_outside_mm", "gap_dedendum_outside_mm", "min_clearance_mm",
          "max_clearance_in_meshing_zone_mm", "cs_root_radius_mm"]
KEY_DEG = ["meshing_start_deg"]


def retain_freed_memory() -> bool:
    """strainwave.memory's setting where the tree has it (a tree from before it has not)."""
    try:
        from strainwave.memory import retain_freed_memory as retain
    except ImportError:
        return False
    return retain()


def timed(design, accuracy, runs, sensitivity=True):
    """Median wall and CPU milliseconds of ``runs`` evaluations, and the last evaluation."""
    from strainwave.design.pipeline import evaluate
    wall, cpu = [], []
    for _ in range(runs):
        t, c = time.perf_counter(), time.process_time()
        ev = evaluate(design, accuracy, sensitivity=sensitivity)
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - t)
    return statistics.median(wall) * 1e3, statistics.median(cpu) * 1e3, ev


def worker(mode: str) -> None:
    """Child process of --compare-src / --compare-allocator: one evaluation per line read, its wall and
    CPU ms written back. ``mode``: "full" (with the sensitivity runs, main thread), or "thread-default" /
    "thread-retain" (without them, in a worker thread, with glibc's default allocator or keeping freed memory)."""
    from concurrent.futures import ThreadPoolExecutor
    from strainwave.design.files import paper_example
    from strainwave.design.pipeline import Accuracy, evaluate
    if mode != "thread-default":
        retain_freed_memory()
    design = paper_example()
    evaluate(design)
    pool = ThreadPoolExecutor(1)
    for _ in sys.stdin:
        if mode == "full":
            wall, cpu, _ev = timed(design, Accuracy(), 1)
        else:
            wall, cpu, _ev = pool.submit(timed, design, Accuracy(), 1, False).result()
        print(json.dumps([wall, cpu]), flush=True)


def compare(sources: dict, runs: int) -> dict:
    """Median wall/CPU ms of the evaluation in worker processes {label: (src, mode)}, run in turn."""
    procs = {}
    for label, (src, mode) in sources.items():
        env = dict(os.environ, PYTHONPATH=src)
        procs[label] = subprocess.Popen([sys.executable, __file__, "--worker", mode], env=env, text=True,
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    samples = {label: [] for label in procs}
    for _ in range(runs):
        for label, p in procs.items():
            p.stdin.write("run\n")
            p.stdin.flush()
            samples[label].append(json.loads(p.stdout.readline()))
    for p in procs.values():
        p.stdin.close()
        p.wait()
    return {label: (statistics.median(s[0] for s in v), statistics.median(s[1] for s in v))
            for label, v in samples.items()}


def main() -> None:
    parser = smoke.parser(__doc__)
    parser.add_argument("--runs", type=int, default=15)
    parser.add_argument("--compare-src", metavar="DIR", help="another checkout's src directory to time alongside")
    parser.add_argument("--compare-allocator", action="store_true",
                        help="glibc's default allocator against keeping freed memory, in turn")
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    args = smoke.parse_args(parser, {"runs": 1})
    if args.worker:
        worker(args.worker)
        return
    from concurrent.futures import ThreadPoolExecutor
    from strainwave.design.files import paper_example
    from strainwave.design.pipeline import Accuracy, evaluate
    retain_freed_memory()
    design = paper_example()
    evaluate(design)                                    # warm-up: imports, caches
    median_ms, cpu_ms, ev = timed(design, Accuracy(), args.runs)
    bare_ms, bare_cpu_ms, _ = timed(design, Accuracy(), args.runs, sensitivity=False)
    thread_ms, thread_cpu_ms, _ = ThreadPoolExecutor(1).submit(timed, design, Accuracy(), args.runs, False).result()
    refined_ms, refined_cpu_ms, fine = timed(design, Accuracy().refined(4), 3)
    change_mm = max(abs(fine.figures[k] - ev.figures[k]) for k in KEY_MM)
    change_deg = max(abs(fine.figures[k] - ev.figures[k]) for k in KEY_DEG)
    change_contact = abs(fine.figures["contact_percent"] - ev.figures["contact_percent"]) * 0.9
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average (1 min) at the start: {load:.2f}")
    print(f"full evaluation, default accuracy: median {median_ms:.1f} ms wall, {cpu_ms:.1f} ms CPU "
          f"over {args.runs} runs")
    print(f"  without the gap-sensitivity reruns: median {bare_ms:.1f} ms wall, {bare_cpu_ms:.1f} ms CPU; "
          f"in a worker thread {thread_ms:.1f} ms wall, {thread_cpu_ms:.1f} ms CPU")
    print(f"every grid refined 4x:             median {refined_ms:.1f} ms wall, {refined_cpu_ms:.1f} ms CPU "
          f"over 3 runs ({refined_cpu_ms / cpu_ms:.1f}x the default's CPU time)")
    from strainwave.design.results import FIGURE_ACCURACY
    within = change_mm <= FIGURE_ACCURACY["mm"] and max(change_deg, change_contact) <= FIGURE_ACCURACY["deg"]
    print(f"largest change of a key figure: {change_mm:.2e} mm, {change_deg:.2e} deg "
          f"(meshing start), contact measure {change_contact:.2e} deg: "
          f"{'within' if within else 'BEYOND'} the accuracy the figures are stated to "
          f"(design.results.FIGURE_ACCURACY: {FIGURE_ACCURACY['mm']:g} mm, {FIGURE_ACCURACY['deg']:g} deg)")
    result = {"median_ms": round(median_ms, 2), "median_cpu_ms": round(cpu_ms, 2),
              "no_sensitivity_median_ms": round(bare_ms, 2), "no_sensitivity_median_cpu_ms": round(bare_cpu_ms, 2),
              "no_sensitivity_thread_median_ms": round(thread_ms, 2),
              "refined_median_ms": round(refined_ms, 2), "refined_median_cpu_ms": round(refined_cpu_ms, 2),
              "max_refined_change_mm": change_mm, "max_refined_change_deg": change_deg,
              "contact_change_deg": change_contact, "within_figure_accuracy": within, "runs": args.runs,
              "load_average": load}
    here = str(Path(__file__).resolve().parent.parent / "src")
    if args.compare_allocator:
        both = compare({"default": (here, "thread-default"), "retain": (here, "thread-retain")}, args.runs)
        (w, c), (ow, oc) = both["retain"], both["default"]
        print(f"in a worker thread, without the sensitivity runs, in turn: keeping freed memory {w:.1f} ms wall / "
              f"{c:.1f} ms CPU, glibc's default {ow:.1f} ms wall / {oc:.1f} ms CPU: {ow / w:.2f}x faster by wall")
        result.update(retain_ms=round(w, 2), default_allocator_ms=round(ow, 2), allocator_speedup=round(ow / w, 3))
    if args.compare_src:
        both = compare({"this": (here, "full"), "other": (args.compare_src, "full")}, args.runs)
        (w, c), (ow, oc) = both["this"], both["other"]
        print(f"in turn with {args.compare_src}: this {w:.1f} ms wall / {c:.1f} ms CPU, "
              f"other {ow:.1f} ms wall / {oc:.1f} ms CPU: {oc / c:.2f}x faster by CPU time, {ow / w:.2f}x by wall")
        result.update(compare_src=args.compare_src, this_ms=round(w, 2), this_cpu_ms=round(c, 2),
                      other_ms=round(ow, 2), other_cpu_ms=round(oc, 2), speedup_cpu=round(oc / c, 3))
    print(json.dumps(result))


if __name__ == "__main__":
    main()
