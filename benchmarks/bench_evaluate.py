"""Benchmark: one full evaluation of the paper's example (FS, CS, every check) at default accuracy.

Prints the median of several runs, the same for the run with every grid refined 4x (the baseline in
this process: the ratio says what the default accuracy saves), and the largest change of any key
figure between the two. The last line is one JSON object.

    .venv/bin/python benchmarks/bench_evaluate.py [--runs N]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

from strainwave.design.files import paper_example
from strainwave.design.pipeline import Accuracy, evaluate

KEY_MM = ["fs_tip_thickness_mm", "gap_addendum_outside_mm", "gap_dedendum_outside_mm", "min_clearance_mm",
          "max_clearance_in_meshing_zone_mm", "cs_root_radius_mm"]
KEY_DEG = ["meshing_start_deg"]


def timed(design, accuracy, runs):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        ev = evaluate(design, accuracy)
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e3, ev


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15)
    args = parser.parse_args()
    design = paper_example()
    evaluate(design)                                    # warm-up: imports, caches
    median_ms, ev = timed(design, Accuracy(), args.runs)
    refined_ms, fine = timed(design, Accuracy().refined(4), 3)
    change_mm = max(abs(fine.figures[k] - ev.figures[k]) for k in KEY_MM)
    change_deg = max(abs(fine.figures[k] - ev.figures[k]) for k in KEY_DEG)
    change_contact = abs(fine.figures["contact_percent"] - ev.figures["contact_percent"]) * 0.9
    print(f"full evaluation, default accuracy: median {median_ms:.1f} ms over {args.runs} runs")
    print(f"every grid refined 4x:             median {refined_ms:.1f} ms over 3 runs "
          f"({refined_ms / median_ms:.1f}x the default)")
    print(f"largest change of a key figure: {change_mm:.2e} mm, {change_deg:.2e} deg "
          f"(meshing start), contact measure {change_contact:.2e} deg")
    print(json.dumps({"median_ms": round(median_ms, 2), "refined_median_ms": round(refined_ms, 2),
                      "max_refined_change_mm": change_mm, "max_refined_change_deg": change_deg,
                      "contact_change_deg": change_contact, "runs": args.runs}))


if __name__ == "__main__":
    main()
