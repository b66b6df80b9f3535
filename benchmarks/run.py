"""Run every benchmark in this folder, one after the other: ``.venv/bin/python benchmarks/run.py``;
``--smoke`` runs each in its quick mode (benchmarks/smoke.py), to check that they all still work."""

import argparse
import subprocess
import sys
from pathlib import Path

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--smoke", action="store_true", help="run each benchmark with its smallest sizes")
flags = ["--smoke"] if parser.parse_args().smoke else []
here = Path(__file__).resolve().parent
failed = 0
for bench in sorted(here.glob("bench_*.py")):
    print(f"== {bench.name}", flush=True)
    failed |= subprocess.call([sys.executable, str(bench), *flags])
sys.exit(failed)
