"""Benchmark: a full wave-generator turn of the paper's drive as built (examples/paper-90-as-built.toml).

Times, after one evaluation of the design (not timed), the as-built pair, the closing-angle table and
the full turn with its errors (10 um root clearance, 5 um CS runout, 2 um cam error) at the default
4 steps per CS pitch (1048 generator angles x 260 teeth x both flanks), then the exact-solve check of
the first-order offset model, the TE extremes refined between the samples (asbuilt.extremes), and
the whole of ``strainwave analyse`` with its default options (asbuilt.analysis.analyse: the turn, its
refined TE, the sections, the load sharing; the design's evaluation and the imports left out); the
median of several runs each, and the CPU time beside the wall time of analyse (the machine is
shared). The last line is one JSON object. ``--smoke``: one run at 1 step per CS pitch (benchmarks/smoke.py).

    .venv/bin/python benchmarks/bench_asbuilt.py [--runs N] [--steps N] [--smoke]
"""

from __future__ import annotations

import json
import statistics
import time
from pathlib import Path

from strainwave.asbuilt.analysis import _gear, analyse, run_turn
from strainwave.asbuilt.modify import modified_pair
from strainwave.asbuilt.offset_check import check_offsets
from strainwave.asbuilt.turn_figures import te_figures
from strainwave.design.files import load_design
from strainwave.design.pipeline import evaluate

import smoke

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "paper-90-as-built.toml"


def main() -> None:
    parser = smoke.parser(__doc__)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--steps", type=int, default=4)
    args = smoke.parse_args(parser, {"runs": 1, "steps": 1})
    design = load_design(EXAMPLE)
    ev = evaluate(design, sensitivity=False)
    w0 = design.drive.max_radial_deformation + design.errors.cam_amplitude
    turn_s, check_s, te_s, analyse_s, analyse_cpu_s = [], [], [], [], []
    for _ in range(args.runs):
        t = time.perf_counter()
        pair = modified_pair(ev)
        turn = run_turn(design, pair, w0, args.steps)
        turn_s.append(time.perf_counter() - t)
        t = time.perf_counter()
        check_offsets(_gear(design, pair, w0), design.drive, design.errors, turn)
        check_s.append(time.perf_counter() - t)
        t = time.perf_counter()
        te_figures(_gear(design, pair, w0), design.drive, design.errors, turn)
        te_s.append(time.perf_counter() - t)
        t, cpu = time.perf_counter(), time.process_time()
        analyse(design, steps=args.steps, ev=ev)
        analyse_s.append(time.perf_counter() - t)
        analyse_cpu_s.append(time.process_time() - cpu)
    out = {"turn_s": statistics.median(turn_s), "offset_check_s": statistics.median(check_s),
           "te_extremes_s": statistics.median(te_s), "analyse_s": statistics.median(analyse_s),
           "analyse_cpu_s": statistics.median(analyse_cpu_s),
           "wg_angles": int(turn.psi.size), "teeth": int(turn.plus.shape[1]), "steps": args.steps}
    print(f"full turn with errors ({out['wg_angles']} generator angles x {out['teeth']} teeth): "
          f"{out['turn_s']:.2f} s; exact check of the offset model (3 even angles and the TE extremes' steps): {out['offset_check_s']:.2f} s; "
          f"TE extremes refined: {out['te_extremes_s']:.2f} s; analyse: {out['analyse_s']:.2f} s "
          f"({out['analyse_cpu_s']:.2f} s CPU)")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
