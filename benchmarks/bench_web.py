"""Benchmark: the browser designer's update latency after a change of a_0 (issue 14 item 4).

Starts ``strainwave serve`` on the paper's example, drives the page in headless Chromium (Debian's
``chromium`` through Playwright, as tests/test_web.py does) and changes the pressure angle a_0
between 16.0 and 16.5 deg ``--runs`` times, each time waiting until the page has painted the update
and the gap's sensitivity (asked for once edits pause) has come back, so that no run overlaps the
next. The latency is measured in the page with performance.now(): from the input event to the
update painted (the first task after the next frame's paint once the page has applied the answer).
The page's own bookkeeping (``window.designer.timing``) splits it up:

- ``request``: the POST /api/evaluate until its answer's headers; ``handler`` of it the server's
  request handler (its Server-Timing header: body read, thread hand-over, live view, encoding), the
  rest is transport; ``server`` of the handler the live view (design parsed, evaluated, plot data),
  ``evaluate`` of that the evaluation;
- ``json``: reading the answer's body, ``tables``: checks, figures and fields updated, ``plots``:
  the four charts drawn, ``paint``: the browser's style, layout and paint of it.

``--during-sensitivity`` makes each change while the design before has its gap sensitivity worked
out (asked for once edits pause: a user who looks at the plots for a moment and edits again).

``--compare-src DIR`` serves another checkout's ``src`` too (e.g. main before a change) and changes
a_0 on both pages in turn, so that both see the same load; the medians and their ratio are printed.
The machine is shared: quote the load average printed with the figures. The last line is one JSON
object. ``--smoke``: one measured change after the warm-up's (benchmarks/smoke.py).

    .venv/bin/python benchmarks/bench_web.py [--runs N] [--during-sensitivity] [--compare-src /path/to/other/src] [--smoke]
"""

from __future__ import annotations

import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import smoke

PARTS = ("total", "request", "handler", "server", "evaluate", "json", "tables", "plots", "paint")

# Measures any version of the page the same way: the input event's time, and the first task after
# the paint that follows the page's showView (the function that applies an answer).
PROBE = """() => {
  window.benchInput = null;
  window.benchPainted = [];
  document.addEventListener("input", () => { window.benchInput = performance.now(); }, true);
  const apply = window.showView;
  window.showView = function (...args) {
    const r = apply.apply(this, args), t0 = window.benchInput;
    requestAnimationFrame(() => setTimeout(() => window.benchPainted.push(performance.now() - t0), 0));
    return r;
  };
}"""


def _serve(file: Path, src: str | None):
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    proc = subprocess.Popen([sys.executable, "-m", "strainwave", "serve", str(file), "--port", "0"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    match = re.search(r"http://127\.0\.0\.1:\d+/", proc.stdout.readline())
    if not match:
        proc.terminate()
        raise SystemExit("bench_web: the server did not start")
    return proc, match.group(0)


def _open(browser, url):
    page = browser.new_page(viewport={"width": 1500, "height": 1000})
    page.goto(url)
    page.wait_for_function("window.designer.view !== null", timeout=60_000)
    page.evaluate(PROBE)
    return page


def _change(page, value: str) -> tuple[float, dict | None]:
    """Set a_0 and wait for the update painted: (latency ms, the page's parts of it)."""
    n = page.evaluate("window.benchPainted.length")
    page.locator('input[name="rack.pressure_angle_deg"]').fill(value)
    # Polled by a timer, not in every animation frame (Playwright's default): a predicate run in each
    # frame would be measured as part of the page's paint.
    page.wait_for_function(f"window.benchPainted.length > {n} && !window.designer.inflight", polling=25,
                           timeout=60_000)
    total = page.evaluate("window.benchPainted.slice(-1)[0]")
    parts = page.evaluate("window.designer.timing.slice(-1)[0]")
    return total, parts if parts and parts.get("handler") is not None else None


def _sensitivity(page, state: str) -> None:
    page.wait_for_function(f"document.querySelector('#sensitivity').textContent.includes('{state}')", polling=5,
                           timeout=60_000)


def _run(page, i: int, during_sensitivity: bool) -> tuple[float, dict | None]:
    """One measured change of a_0, once the page has settled (the gap sensitivity back); with
    ``during_sensitivity`` it follows an unmeasured change whose sensitivity is then being worked out."""
    _sensitivity(page, " now ")
    if not during_sensitivity:
        return _change(page, "16.0" if i % 2 == 0 else "16.5")
    _change(page, "16.0")
    _sensitivity(page, "computing")
    page.wait_for_timeout(30)                  # the sensitivity's request is on its way
    return _change(page, "16.5")


def main(argv=None) -> int:
    parser = smoke.parser(__doc__)
    parser.add_argument("--runs", type=int, default=9)
    parser.add_argument("--compare-src", help="another checkout's src folder, served and measured in turn")
    parser.add_argument("--during-sensitivity", action="store_true",
                        help="change a_0 while the gap sensitivity of the design before is being worked out")
    args = smoke.parse_args(parser, {"runs": 1}, argv)
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        print("bench_web: skipped, it needs Playwright (pip install -e '.[test]')")
        return 0
    from strainwave.design.files import example_path
    chromium = shutil.which("chromium")
    if chromium is None:
        # Skipped like the browser test, so that benchmarks/run.py does not count it as a failure.
        print("bench_web: skipped, it needs Debian's chromium (apt-get install -y chromium)")
        return 0
    trees = {"this": None} if args.compare_src is None else {"this": None, "other": args.compare_src}
    totals = {name: [] for name in trees}
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-web-") as tmp:
        file = Path(tmp) / "paper-90.toml"
        shutil.copyfile(example_path(), file)
        servers = {name: _serve(file, src) for name, src in trees.items()}
        try:
            with sync_playwright() as pw:
                browser = pw.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
                pages = {name: _open(browser, url) for name, (_proc, url) in servers.items()}
                for i in range(args.runs + 1):       # the first run warms the pages up and is left out
                    for name, page in pages.items():
                        total, parts = _run(page, i, args.during_sensitivity)
                        if i:
                            totals[name].append(total)
                            if name == "this" and parts:
                                rows.append(parts)
                browser.close()
        finally:
            for proc, _url in servers.values():
                proc.terminate()
                proc.wait(timeout=10)
    load = os.getloadavg()
    median = {name: statistics.median(t) for name, t in totals.items()}
    print(f"update latency after a change of a_0{' during the gap sensitivity' if args.during_sensitivity else ''}, "
          f"input to painted, median of {args.runs} runs "
          f"(load {load[0]:.2f}): {median['this']:.0f} ms (min {min(totals['this']):.0f}, max {max(totals['this']):.0f})")
    result = {"runs": args.runs, "load": load[0], "total_ms": median}
    if "other" in median:
        print(f"  {args.compare_src}: {median['other']:.0f} ms (min {min(totals['other']):.0f}, "
              f"max {max(totals['other']):.0f}); ratio this/other {median['this'] / median['other']:.3f}")
    if rows:
        part = {k: statistics.median(r[k] for r in rows) for k in PARTS}
        print(f"  request {part['request']:.1f} ms: server's handler {part['handler']:.1f} ms (live view "
              f"{part['server']:.1f} ms, of it evaluation {part['evaluate']:.1f} ms), transport "
              f"{part['request'] - part['handler']:.1f} ms")
        print(f"  page: json {part['json']:.1f} ms, tables {part['tables']:.1f} ms, plots {part['plots']:.1f} ms, "
              f"paint {part['paint']:.1f} ms; answer {rows[-1].get('bytes') or 0:.0f} bytes")
        result["parts_ms"] = part
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
