"""Every benchmark (benchmarks/bench_*.py) in its quick mode (``--smoke``, benchmarks/smoke.py), with
the comparisons of bench_evaluate and bench_startup run against this tree itself and bench_web's
edits made during the gap sensitivity: it runs to the end, and its last line is the JSON object it
promises, with figures of the right kind and its ratios those of its own figures. How fast is not
tested (speed is benchmarked, and these sizes measure nothing). bench_web's ``--compare-src`` is left
out: a second server and page would double the slowest benchmark for four lines of its code.

The benchmarks run together, each in its own process, so that they use both cores of the 2-core
machine: about 28 s for the lot against 33 s one after the other, with other work keeping the load
at 2.5-4 (36 s of CPU time in all). bench_web is skipped, saying so, where Playwright or Debian's
chromium is missing (as tests/test_web.py's browser test is), the Dask ones where Dask or pyarrow is.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SRC = str(ROOT / "src")


def positive(*values) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0 for v in values)


def check_asbuilt(r):
    assert positive(r["turn_s"], r["offset_check_s"], r["te_extremes_s"], r["analyse_s"], r["analyse_cpu_s"])
    assert (r["wg_angles"], r["teeth"], r["steps"]) == (262, 260, 1)      # one step per CS tooth, the FS's teeth


def check_dask_overhead(r):
    assert list(r["ms_per_task"]) == ["10", "20"] and positive(*r["ms_per_task"].values())


def check_evaluate(r):
    assert positive(*(r[k] for k in ("median_ms", "median_cpu_ms", "no_sensitivity_median_ms",
                                     "no_sensitivity_median_cpu_ms", "no_sensitivity_thread_median_ms",
                                     "refined_median_ms", "refined_median_cpu_ms", "retain_ms", "default_allocator_ms",
                                     "this_ms", "this_cpu_ms", "other_ms", "other_cpu_ms")))
    assert r["runs"] == 1 and r["compare_src"] == SRC and r["within_figure_accuracy"] is True
    assert all(r[k] >= 0 for k in ("max_refined_change_mm", "max_refined_change_deg", "contact_change_deg"))
    assert r["allocator_speedup"] == pytest.approx(r["default_allocator_ms"] / r["retain_ms"], rel=2e-3)
    assert r["speedup_cpu"] == pytest.approx(r["other_cpu_ms"] / r["this_cpu_ms"], rel=2e-3)


def check_optimise(r):
    assert r["benchmark"] == "optimise_global_paper_drive" and 0 < r["evaluations"] <= 30
    assert r["seconds_per_evaluation"] == pytest.approx(r["seconds"] / r["evaluations"], rel=0.01, abs=1e-4)
    assert isinstance(r["passed_all_checks"], bool) and positive(r["meshing_area_percent"], r["contact_percent"])


def check_startup(r):
    commands = ["import numpy", "strainwave --version", "strainwave --help", "strainwave design --help",
                "strainwave design (summary)"]
    assert r["runs"] == 1 and set(r["median_s"]) == {*commands, *(c + " [compare]" for c in commands[1:])}
    assert positive(*r["median_s"].values())
    t = r["median_s"]
    for k, ratio in r["ratio_to_import_numpy"].items():
        assert ratio == pytest.approx(t[k] / t["import numpy"], abs=0.02), k
    assert list(r["speedup_vs_compare"]) == commands[1:]
    for k, speedup in r["speedup_vs_compare"].items():
        assert speedup == pytest.approx(t[k + " [compare]"] / t[k], abs=0.02), k


def check_sweep(r):
    for key, workers in (("one_worker", 1), ("two_workers", 2), ("full", 1)):
        assert {k: r[key][k] for k in ("designs", "resumed", "evaluated", "workers")} == {
            "designs": 4, "resumed": 0, "evaluated": 4, "workers": workers}, key
        assert positive(r[key]["seconds"], r[key]["designs_per_s"], r[key]["wall_s_with_cluster_start"]), key
    ratio = r["two_workers"]["designs_per_s"] / r["one_worker"]["designs_per_s"]
    assert r["speedup_1_to_2_workers"] == pytest.approx(ratio, abs=0.006)
    assert any(Path(r["plots"]).iterdir())                                  # sweep-plot drew its maps there


def check_web(r):
    assert r["runs"] == 1 and list(r["total_ms"]) == ["this"] and positive(r["total_ms"]["this"])
    p = r["parts_ms"]
    assert set(p) == {"total", "request", "handler", "server", "evaluate", "json", "tables", "plots", "paint"}
    assert min(p.values()) >= 0
    assert p["total"] >= p["request"] >= p["handler"] >= p["server"] >= p["evaluate"] > 0


CHECKS = {"bench_asbuilt": check_asbuilt, "bench_dask_overhead": check_dask_overhead, "bench_evaluate": check_evaluate,
          "bench_optimise": check_optimise, "bench_startup": check_startup, "bench_sweep": check_sweep,
          "bench_web": check_web}
NEEDS = {"bench_dask_overhead": ["dask.distributed"], "bench_sweep": ["dask.distributed", "pyarrow"],
         "bench_web": ["playwright.sync_api"]}


def flags(name: str, tmp: Path) -> list[str]:
    """Beyond ``--smoke``: the benchmark's other paths, this tree compared with itself."""
    return {"bench_evaluate": ["--compare-src", SRC, "--compare-allocator"],
            "bench_startup": ["--compare-src", SRC],
            "bench_sweep": ["--out", str(tmp / "full.parquet")],
            "bench_web": ["--during-sensitivity"]}.get(name, [])


def missing(name: str) -> str | None:
    """Why ``name`` cannot run here, None where it can."""
    lacking = [m for m in NEEDS.get(name, []) if importlib.util.find_spec(m) is None]
    if name == "bench_web" and shutil.which("chromium") is None:          # bench_web's own test of it
        lacking.append("Debian's chromium (apt-get install -y chromium)")
    return f"{name} needs {', '.join(lacking)}" if lacking else None


@pytest.fixture(scope="module")
def finished(request, tmp_path_factory) -> dict:
    """The selected benchmarks that can run here, started together and run to their end:
    {name: (exit status, stdout, stderr)}; exit status None where one was still running after 5 minutes."""
    names = [item.callspec.params["name"] for item in request.session.items
             if item.originalname == "test_benchmark_runs_small_and_ends_on_its_json"]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [SRC, os.environ.get("PYTHONPATH")])))
    started, done = {}, {}
    try:
        for name in filter(lambda n: missing(n) is None, names):
            tmp = tmp_path_factory.mktemp(name)
            with open(tmp / "stdout", "w") as out, open(tmp / "stderr", "w") as err:
                # In a session of its own, so that its Dask workers or browser are stopped with it.
                started[name] = tmp, subprocess.Popen(
                    [sys.executable, str(ROOT / "benchmarks" / f"{name}.py"), "--smoke", *flags(name, tmp)],
                    cwd=tmp, env=env, stdout=out, stderr=err, start_new_session=True)
        deadline = time.monotonic() + 300
        for name, (tmp, proc) in started.items():
            try:
                rc = proc.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                rc = None
            done[name] = rc, (tmp / "stdout").read_text(), (tmp / "stderr").read_text()
    finally:
        # Whatever ended the wait (a timeout, an interrupt, an error): no process group is left behind,
        # nor the children of one that finished.
        for _, proc in started.values():
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            proc.wait()
    return done


def test_every_benchmark_is_checked():
    assert {p.stem for p in (ROOT / "benchmarks").glob("bench_*.py")} == set(CHECKS)


@pytest.mark.parametrize("name", CHECKS)
def test_benchmark_runs_small_and_ends_on_its_json(name, finished):
    if missing(name):
        pytest.skip(missing(name))
    rc, out, err = finished[name]
    assert rc == 0, f"{name} {'ran past 5 minutes' if rc is None else f'exited {rc}'}:\n{out[-2000:]}\n{err[-3000:]}"
    last = out.strip().splitlines()[-1]
    CHECKS[name](json.loads(last))
