"""Benchmark: start-up of the command line against ``python -c "import numpy"`` in the same run.

Each command runs in a fresh interpreter, interleaved with the others, several times; the medians
are printed with their ratio to the NumPy import (the floor any strainwave command pays). With
``--compare-src DIR`` the same commands also run on another checkout's ``src`` (e.g. main before a
change), so a before/after pair comes from the same machine load. The last line is one JSON object.
``--smoke``: each command once (benchmarks/smoke.py).

    .venv/bin/python benchmarks/bench_startup.py [--runs N] [--compare-src /path/to/src] [--smoke]
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time

import smoke

COMMANDS = {
    "import numpy": ["-c", "import numpy"],
    "strainwave --version": ["-m", "strainwave", "--version"],
    "strainwave --help": ["-m", "strainwave", "--help"],
    "strainwave design --help": ["-m", "strainwave", "design", "--help"],
    "strainwave design (summary)": ["-m", "strainwave", "design"],
}


def run_once(args: list[str], src: str | None) -> float:
    env = dict(os.environ)
    if src:
        env["PYTHONPATH"] = src
    t = time.perf_counter()
    # A compared checkout may lack a command (an older one has no --version and exits 2 after building
    # its parser, which is the start-up being compared), so only this checkout must succeed.
    subprocess.run([sys.executable, *args], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   check=src is None)
    return time.perf_counter() - t


def main() -> None:
    parser = smoke.parser(__doc__)
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--compare-src", help="another checkout's src folder to time the same commands on")
    args = smoke.parse_args(parser, {"runs": 1})
    variants = {"": None} | ({" [compare]": args.compare_src} if args.compare_src else {})
    times: dict[str, list[float]] = {}
    for _ in range(args.runs):
        for label, argv in COMMANDS.items():
            for tag, src in variants.items():
                if tag and label == "import numpy":
                    continue
                times.setdefault(label + tag, []).append(run_once(argv, src))
    medians = {k: statistics.median(v) for k, v in times.items()}
    floor = medians["import numpy"]
    print(f"{'command':42s} {'median s':>9s} {'x numpy':>8s}")
    for k, v in medians.items():
        print(f"{k:42s} {v:9.3f} {v / floor:8.2f}")
    result = {"runs": args.runs, "median_s": {k: round(v, 4) for k, v in medians.items()},
              "ratio_to_import_numpy": {k: round(v / floor, 2) for k, v in medians.items()}}
    if args.compare_src:
        result["speedup_vs_compare"] = {k: round(medians[k + " [compare]"] / medians[k], 2)
                                        for k in COMMANDS if k != "import numpy"}
        for k, v in result["speedup_vs_compare"].items():
            print(f"{k}: {v:.2f}x faster than the compared checkout")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
