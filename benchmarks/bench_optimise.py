"""Time of ``strainwave optimise --method global`` (defaults) on the paper's drive, started from
``strainwave suggest``: wall time, number of evaluations, time per evaluation. Target: under 60 s.
The last line printed is one JSON object. ``--smoke``: a budget of 30 evaluations (benchmarks/smoke.py).

    .venv/bin/python benchmarks/bench_optimise.py [--max-evaluations N] [--smoke]
"""

import json
import time

from strainwave.design.optimise import Settings, optimise_global
from strainwave.design.suggest import suggest_design

import smoke


def main() -> None:
    parser = smoke.parser(__doc__)
    parser.add_argument("--max-evaluations", type=int, default=Settings.max_evaluations,
                        help="the evaluation budget (default: the command's)")
    args = smoke.parse_args(parser, {"max_evaluations": 30})
    start = suggest_design(260, 262, 0.36, neutral_radius=45.0).design
    t0 = time.perf_counter()
    result = optimise_global(start, Settings(progress=False, max_evaluations=args.max_evaluations))
    seconds = time.perf_counter() - t0
    f = result.confirmed.figures
    print(f"global optimiser on the paper's drive: {result.evaluations} evaluations in {seconds:.1f} s")
    print(json.dumps({
        "benchmark": "optimise_global_paper_drive", "seconds": round(seconds, 2),
        "evaluations": result.evaluations, "seconds_per_evaluation": round(seconds / result.evaluations, 4),
        "target_seconds": 60, "passed_all_checks": result.confirmed.passed,
        "meshing_area_percent": round(f["meshing_area_percent"], 3), "contact_percent": round(float(f["contact_percent"]), 3),
    }))


if __name__ == "__main__":
    main()
