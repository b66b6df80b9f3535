"""Benchmark: the browser designer's update latency after a change of a_0 (issue 14 item 4).

Starts ``strainwave serve`` on the paper's example, drives the page in headless Chromium (Debian's
``chromium`` through Playwright, as tests/test_web.py does) and changes the pressure angle a_0
between 16.0 and 16.5 deg ``--runs`` times, each time waiting until the page has painted the update
and the gap's sensitivity (asked for once edits pause) has come back, so that no run overlaps the
next. The page measures each update itself (``window.designer.timing``, performance.now()): from
the input event to the update painted, and its parts:

- ``request``: the POST /api/evaluate until its answer's headers (server work and transport),
  ``server`` of it the server's own time (design parsed, evaluated, plot data), ``evaluate`` of that
  the evaluation;
- ``json``: reading the answer's body, ``tables``: checks, figures and fields updated, ``plots``:
  the four charts drawn, ``paint``: the browser's style, layout and paint of it.

Prints the median of each part over the runs, the answer's size and the load average; the last line
is one JSON object.

    .venv/bin/python benchmarks/bench_web.py [--runs N]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

PARTS = ("total", "request", "server", "evaluate", "json", "tables", "plots", "paint", "waited")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=9)
    args = parser.parse_args(argv)
    from playwright.sync_api import sync_playwright

    from strainwave.design.files import example_path
    chromium = shutil.which("chromium")
    if chromium is None:
        print("bench_web: needs Debian's chromium (apt-get install -y chromium)", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="bench-web-") as tmp:
        file = Path(tmp) / "paper-90.toml"
        shutil.copyfile(example_path(), file)
        proc = subprocess.Popen([sys.executable, "-m", "strainwave", "serve", str(file), "--port", "0"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            match = re.search(r"http://127\.0\.0\.1:\d+/", proc.stdout.readline())
            if not match:
                print("bench_web: the server did not start", file=sys.stderr)
                return 1
            with sync_playwright() as pw:
                browser = pw.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
                page = browser.new_page(viewport={"width": 1500, "height": 1000})
                page.goto(match.group(0))
                page.wait_for_function("window.designer.view !== null", timeout=60_000)
                field = page.locator('input[name="rack.pressure_angle_deg"]')
                rows = []
                for i in range(args.runs + 1):       # the first run warms the page up and is left out
                    page.wait_for_function("document.querySelector('#sensitivity').textContent.includes(' now ')",
                                           timeout=60_000)
                    n = page.evaluate("window.designer.timing.length")
                    field.fill("16.0" if i % 2 == 0 else "16.5")
                    page.wait_for_function(f"window.designer.timing.length > {n} && !window.designer.inflight",
                                           timeout=60_000)
                    if i:
                        rows.append(page.evaluate("window.designer.timing.slice(-1)[0]"))
                browser.close()
        finally:
            proc.terminate()
            proc.wait(timeout=10)
    median = {k: statistics.median(r[k] for r in rows) for k in PARTS}
    load = os.getloadavg()
    print(f"update latency after a change of a_0, median of {len(rows)} runs (load {load[0]:.2f}):")
    print(f"  input to painted {median['total']:.0f} ms (min {min(r['total'] for r in rows):.0f}, "
          f"max {max(r['total'] for r in rows):.0f})")
    print(f"  request {median['request']:.1f} ms: server {median['server']:.1f} ms "
          f"(evaluation {median['evaluate']:.1f} ms), transport {median['request'] - median['server']:.1f} ms")
    print(f"  page: json {median['json']:.1f} ms, tables {median['tables']:.1f} ms, plots {median['plots']:.1f} ms, "
          f"paint {median['paint']:.1f} ms; answer {rows[-1].get('bytes') or 0:.0f} bytes")
    print(json.dumps({"runs": len(rows), "load": load[0], "median_ms": median}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
