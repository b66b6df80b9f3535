"""Design-space sweeps: a small sweep on a local Dask cluster against direct evaluations, resuming
after a stop, bad ranges and options refused before any work (and before anything is written), the
size limit, and the lines the command prints."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from strainwave.cli.main import main
from strainwave.design.files import example_path, read_design_table
from strainwave.design.sweep import (ANALYSE_ONLY_KEYS, MAX_DESIGNS, evaluate_batch, evaluate_design, make_spec,
                                     parse_vary)
from strainwave.design.sweep_store import MANIFEST, SweepRun, check_store, part_path, read_sweep, run_sweep
from strainwave.errors import UsageError

pytest.importorskip("dask.distributed")
pytest.importorskip("pyarrow")


@pytest.fixture(scope="module")
def base() -> dict:
    """The paper's drive with l_a, l_f, R_a, R_f derived, so a_0 and e_a can vary."""
    data = read_design_table(example_path())
    for key in ("convex_center_offset", "concave_center_offset", "tip_fillet_radius", "root_fillet_radius"):
        del data["rack"][key]
    return data


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=":0") as cluster, \
            Client(cluster) as c:
        yield c


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    return a == b


def test_small_sweep_on_dask_matches_direct_evaluation(base, client, tmp_path):
    # 12 designs in 2 batches; e_a = 0.12 makes a pointed rack at some a_0: rows with a reason.
    spec = make_spec(base, ["rack.pressure_angle_deg=15:18:3", "rack.convex_center_shift=0.06:0.12:4"],
                     batch_size=6)
    assert (spec.size, spec.batches) == (12, 2)
    out = tmp_path / "sweep.parquet"
    run = run_sweep(spec, out, client)
    assert (run.evaluated, run.skipped) == (12, 0)
    rows = read_sweep(out).to_pylist()
    assert [r["design_index"] for r in rows] == list(range(12))
    a0 = np.repeat([15.0, 16.5, 18.0], 4)
    ea = np.tile(np.linspace(0.06, 0.12, 4), 3)
    statuses = set()
    for r, x, y in zip(rows, a0, ea):
        assert (r["rack.pressure_angle_deg"], r["rack.convex_center_shift"]) == (x, y)
        values = {"rack.pressure_angle_deg": x, "rack.convex_center_shift": y}
        direct = {"design_index": r["design_index"], **values, **evaluate_design(base, values)}
        for key in set(direct) | set(r):
            if key != "seconds":
                assert _same(r.get(key), direct.get(key)), (r["design_index"], key, r.get(key), direct.get(key))
        statuses.add(r["status"])
    assert statuses == {"ok", "invalid"}
    ok = next(r for r in rows if r["status"] == "ok")
    assert ok["check.meshing_area.passed"] == (ok["meshing_area_percent"] > 30)
    assert isinstance(ok["contact_percent"], float) and ok["reason"] is None


def test_stopped_sweep_resumes_without_recomputing(base, client, tmp_path):
    spec = make_spec(base, ["rack.convex_center_shift=0.06:0.09:4"], batch_size=2)
    out = tmp_path / "s.parquet"

    def stop_after_first_batch(progress):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, client, progress=stop_after_first_batch)
    finished = sorted(out.glob("part-*.parquet"))
    assert len(finished) == 1 and not list(out.glob(".*.tmp"))
    kept = finished[0].read_bytes()
    run = run_sweep(spec, out, client)
    assert (run.evaluated, run.skipped) == (2, 2)
    assert finished[0].read_bytes() == kept                    # the finished batch was not redone
    assert read_sweep(out).column("design_index").to_pylist() == [0, 1, 2, 3]
    again = run_sweep(spec, out, client)
    assert (again.evaluated, again.skipped) == (0, 4)
    assert json.loads((out / MANIFEST).read_text())["digest"] == spec.digest()

    other = make_spec(base, ["rack.convex_center_shift=0.06:0.09:5"], batch_size=2)
    with pytest.raises(UsageError, match="different sweep"):
        run_sweep(other, out, client)
    assert part_path(out, 1).exists()
    restart = run_sweep(other, out, client, force=True)
    assert (restart.evaluated, restart.skipped) == (5, 0)


def test_evaluate_batch_records_each_design_with_its_index(base):
    rows = [(7, {"rack.convex_center_shift": 0.2})]              # far too large: a pointed rack
    (record,) = evaluate_batch(base, rows)
    assert record["design_index"] == 7 and record["status"] == "invalid"
    assert record["reason"].startswith("rack.addendum: ")


def test_points_grid_order_sobol_box_and_whole_numbers(base):
    grid = make_spec(base, ["rack.pressure_angle_deg=14:20:3", "rack.convex_center_shift=0.05:0.06:2"])
    assert grid.points().tolist() == [[14, 0.05], [14, 0.06], [17, 0.05], [17, 0.06], [20, 0.05], [20, 0.06]]
    sob = make_spec(base, ["rack.pressure_angle_deg=14:20", "drive.flexspline_teeth=254:260"],
                    method="sobol", samples=64, seed=3)
    p = sob.points()
    assert p.shape == (64, 2) and p[:, 0].min() >= 14 and p[:, 0].max() <= 20
    assert np.all(p[:, 1] == np.round(p[:, 1])) and len(set(p[:, 1])) > 5
    assert np.array_equal(p, make_spec(base, ["rack.pressure_angle_deg=14:20", "drive.flexspline_teeth=254:260"],
                                       method="sobol", samples=64, seed=3).points())
    assert sob.batch_rows(0)[0][1]["drive.flexspline_teeth"] == int(p[0, 1])
    rnd = make_spec(base, ["rack.pressure_angle_deg=14:20"], method="random", samples=5, seed=1)
    assert rnd.digest() != make_spec(base, ["rack.pressure_angle_deg=14:20"], method="random", samples=5,
                                     seed=2).digest()


@pytest.mark.parametrize("vary, extra, message", [
    ("rack.pressure_angle_deg=20:14:5", [], "low 20 is above high 14"),
    ("rack.pressure_angle_deg=14:20", [], "a grid needs a count"),
    ("rack.pressure_angle_deg=14:20:0", [], "at least 1"),
    ("rack.pressure_angle_deg=14:20:2.5", [], "whole number"),
    ("rack.pressure_angle_deg=a:20:3", [], "must be numbers"),
    ("rack.pressure_angle_deg=14:20:1", [], "one point cannot span"),
    ("rack.pressure_angle_deg=16:16:3", [], "3 copies of one design"),
    ("pressure_angle_deg=14:20:3", [], "section.key=low:high:count"),
    ("rack.pressure_angle=14:20:3", [], "rack.pressure_angle: unknown key"),
    ("rack.type=1:2:2", [], "not a number"),
    ("rack.convex_radius=-1:1:3", [], "at rack.convex_radius = -1, rack.convex_radius: must be positive"),
    ("drive.flexspline_teeth=250.5:258:3", [], "whole-number ends"),
    ("drive.flexspline_teeth=254:260:5", [], "do not fall on whole numbers"),
    ("rack.pressure_angle_deg=14:20:3", ["--samples", "8"], "without a count"),
    ("rack.pressure_angle_deg=14:20", ["--method", "random"], "needs --samples"),
    # NumPy refused the seed only when the points were drawn, after _sweep.json was written.
    ("rack.pressure_angle_deg=14:16", ["--samples", "4", "--seed", "-1"], "--seed must be a whole number from 0 up"),
    # A grid draws nothing: a seed would only change the sweep's identity and refuse its resumption.
    ("rack.pressure_angle_deg=14:16:2", ["--seed", "3"], "--seed seeds the drawn points of --method sobol or random"),
    # 1 <= a_0 < 45 deg is a rule of the rack's own values, checked where the file is read: it was a row per design.
    ("rack.pressure_angle_deg=40:60:3", [], "at rack.pressure_angle_deg = 60, rack.pressure_angle_deg: must lie "
                                            "between 1 and 45 deg"),
    ("rack.pressure_angle_deg=0:20:3", [], "at rack.pressure_angle_deg = 0, rack.pressure_angle_deg: must lie"),
    ("wave_generator.beta_deg=20:50:3", [], "at wave_generator.beta_deg = 50, wave_generator.beta_deg: "),
    ("errors.cs_runout=0:0.01:2", [], "errors.cs_runout is read by `strainwave analyse` only"),
    ("load.torque_nm=0:10:2", [], "load.torque_nm is read by `strainwave analyse` only"),
    ("drive.face_width=5:10:2", [], "drive.face_width is read by `strainwave analyse` only"),
    ("errors.no_such_key=0:1:2", [], "errors.no_such_key: unknown key"),
    ("rack.pressure_angle_deg=14:16:100000000", [], "has 100,000,000 designs, more than a sweep's limit of "
                                                    "10,000,000"),
    ("rack.pressure_angle_deg=14:16", ["--samples", "10000001"], "--samples 10000001: 10,000,001 designs, more than"),
    ("rack.pressure_angle_deg=14:16:2", ["--scheduler", "foo"], "--scheduler 'foo': give a Dask scheduler's address"),
    ("rack.pressure_angle_deg=14:16:2", ["--scheduler", "tcp://localhost:0"], "the port must lie between 1 and 65535"),
])
def test_bad_range_is_one_line_and_exit_2_before_any_work(vary, extra, message, tmp_path, capsys):
    out = tmp_path / "s.parquet"
    assert main(["sweep", "--vary", vary, *extra, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("strainwave: error: ") and message in err[0], err
    assert not out.exists()


def test_a_key_varied_twice_is_refused(base):
    with pytest.raises(UsageError, match="varied twice"):
        make_spec(base, ["rack.addendum=0.3:0.4:2", "rack.addendum=0.3:0.5:2"])
    assert parse_vary(" rack.addendum=0.3:0.3:1 ").count == 1


def test_sweep_command_on_a_local_process_cluster(tmp_path, capsys):
    # Two designs that cannot be built (pointed racks) keep the worker's share of the test short.
    out = tmp_path / "s.parquet"
    assert main(["sweep", "--vary", "rack.addendum=0.5:0.6:2", "--workers", "1", "--quiet", "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert "2 designs (0 from an earlier run, 2 evaluated now" in captured.out
    assert "2 cannot be built" in captured.out
    assert main(["sweep", "--vary", "rack.addendum=0.5:0.6:2", "--workers", "1", "--quiet", "-o", str(out)]) == 0
    assert "(2 from an earlier run; nothing evaluated now: every batch was already finished)" in capsys.readouterr().out


@pytest.mark.parametrize("option", ["--samples", "--batch-size", "--workers"])
def test_zero_counts_are_refused_by_the_parser(option, tmp_path, capsys):
    out = tmp_path / "s.parquet"
    extra = ["--method", "sobol"] if option == "--samples" else []
    vary = "rack.pressure_angle_deg=14:16" + ("" if option == "--samples" else ":2")
    with pytest.raises(SystemExit) as stop:
        main(["sweep", "--vary", vary, *extra, option, "0", "-o", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert stop.value.code == 2 and len(err) == 1 and f"argument {option}: must be at least 1, got 0" in err[0]
    assert not out.exists()


def test_a_cluster_that_cannot_be_reached_leaves_nothing_written(tmp_path, capsys, monkeypatch):
    # The folder and _sweep.json used to be written before the client connected.
    import strainwave.cli.sweep as cli

    def unreachable(args):
        raise OSError("Timed out trying to connect to tcp://10.0.0.1:8786 after 30 s")
    monkeypatch.setattr(cli, "_client", unreachable)
    out = tmp_path / "s.parquet"
    assert main(["sweep", "--vary", "rack.addendum=0.5:0.6:2", "--scheduler", "tcp://10.0.0.1:8786",
                 "-o", str(out)]) == 2
    assert "Timed out trying to connect" in capsys.readouterr().err and not out.exists()


def test_check_store_refuses_without_writing(base, tmp_path):
    spec = make_spec(base, ["rack.addendum=0.5:0.6:2"])
    fresh = tmp_path / "new" / "s.parquet"
    assert check_store(fresh, spec) == set() and not fresh.parent.exists()
    other = tmp_path / "other.parquet"
    other.mkdir()
    (other / MANIFEST).write_text("{ not json")                     # was a JSONDecodeError traceback
    with pytest.raises(UsageError, match="exists and is not a sweep"):
        check_store(other, spec)
    assert check_store(other, spec, force=True) == set()
    assert (other / MANIFEST).read_text() == "{ not json"


def test_keys_only_analyse_reads_are_refused_and_change_no_column(base):
    assert {"errors.cs_runout", "errors.cam_amplitude", "load.torque_nm", "drive.face_width"} <= ANALYSE_ONLY_KEYS
    for key in sorted(ANALYSE_ONLY_KEYS):
        with pytest.raises(UsageError, match=f"{key} is read by `strainwave analyse` only"):
            make_spec(base, [f"{key}=0:1:2"])
    # The premise: evaluate() does not read them (a pointed rack would hide it: this design is built).
    changed = {"errors.cs_runout": 0.01, "errors.cam_amplitude": 0.01, "load.torque_nm": 5.0,
               "drive.face_width": 10.0, "drive.cup_length": 5.0}
    plain = evaluate_design(base, {"rack.convex_center_shift": 0.09})
    moved = evaluate_design(base, {"rack.convex_center_shift": 0.09, **changed})
    assert plain["status"] == moved["status"] == "ok"
    for key in set(plain) | set(moved):
        if key != "seconds":
            assert _same(plain.get(key), moved.get(key)), key


def test_size_limit_is_stated_and_held(base):
    axes = ["rack.pressure_angle_deg=14:16:10000", "rack.convex_center_shift=0.08:0.09:1000"]
    assert make_spec(base, axes).size == MAX_DESIGNS == 10_000_000          # no point is drawn here
    with pytest.raises(UsageError, match="split the space into several sweeps"):
        make_spec(base, ["rack.pressure_angle_deg=14:16:10001", "rack.convex_center_shift=0.08:0.09:1000"])
    with pytest.raises(UsageError, match="limit of 10,000,000"):
        make_spec(base, ["rack.pressure_angle_deg=14:16"], method="random", samples=MAX_DESIGNS + 1)
    from strainwave.cli.main import build_parser
    sweep = build_parser()._subparsers._group_actions[0].choices["sweep"]
    assert f"at most {MAX_DESIGNS:,} designs".replace(",", " ") in " ".join(sweep.format_help().split())


def test_negative_seed_is_refused_by_the_spec(base):
    with pytest.raises(UsageError, match="--seed must be a whole number from 0 up, got -1"):
        make_spec(base, ["rack.pressure_angle_deg=14:16"], method="sobol", samples=4, seed=-1)
    spec = make_spec(base, ["rack.pressure_angle_deg=14:16"], method="sobol", samples=4, seed=0)
    assert spec.points().shape == (4, 1)


def test_header_and_summary_lines(base):
    from strainwave.cli.sweep import header_line, summary_line
    sob = make_spec(base, ["rack.pressure_angle_deg=14:16"], method="sobol", samples=4, seed=3)
    assert "4 designs of x (method sobol, seed 3, 4 samples) in 1 batch of up to 200, varying " \
           "rack.pressure_angle_deg=14:16" in header_line(sob, "x")
    grid = make_spec(base, ["rack.pressure_angle_deg=14:16:3"], batch_size=2)
    assert "3 designs of x in 2 batches of up to 2, varying" in header_line(grid, "x")
    assert "seed" not in header_line(grid, "x")
    assert summary_line("s", 4, SweepRun(4, 0, 2.0, 1, 1)) == \
        "s: 4 designs (0 from an earlier run, 4 evaluated now in 2.0 s on 1 worker, 2.0 designs/s)"
    assert "on 2 workers, 2.0" in summary_line("s", 4, SweepRun(4, 0, 2.0, 2, 2))
    # One batch on two workers: one of them did the work, and the line says so.
    assert "on 2 workers (at most 1 busy: a batch is one worker's task" in summary_line("s", 4, SweepRun(4, 0, 2.0, 2, 1))
    done = summary_line("s", 1, SweepRun(0, 1, 0.01, 2, 0))
    assert done == "s: 1 design (1 from an earlier run; nothing evaluated now: every batch was already finished)"


def test_the_sweep_benchmark_reads_every_summary_line():
    """benchmarks/bench_sweep.py reads its figures from the sweep's summary line: one worker, several,
    and several with the note on busy workers (it once wanted "workers" and died on "1 worker")."""
    import importlib.util
    from pathlib import Path
    from strainwave.cli.sweep import summary_line
    path = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_sweep.py"
    spec = importlib.util.spec_from_file_location("bench_sweep", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    for run, workers in ((SweepRun(400, 0, 12.3, 1, 34), 1), (SweepRun(400, 100, 12.3, 2, 34), 2),
                         (SweepRun(400, 0, 12.3, 2, 1), 2)):
        got = bench.read_summary("header\n" + summary_line("/tmp/s.parquet", 500, run) + "\n  144 pass every check")
        assert got == {"designs": 500, "resumed": run.skipped, "evaluated": 400, "seconds": 12.3, "workers": workers,
                       "designs_per_s": pytest.approx(400 / 12.3, abs=0.05)}
    assert bench.read_summary("s: 1 design (1 from an earlier run; nothing evaluated now: every batch was "
                              "already finished)") is None


def test_pareto_front_keeps_exactly_the_non_dominated_points():
    from strainwave.outputs.sweep_plots import pareto_front
    x = np.array([1.0, 2.0, 3.0, 2.0, 1.5, 3.0])
    y = np.array([5.0, 4.0, 1.0, 3.0, 5.0, 0.5])
    front = pareto_front(x, y)
    assert front.tolist() == [4, 1, 2]             # (1.5, 5), (2, 4), (3, 1); (1, 5) is beaten by (1.5, 5)
    rng = np.random.default_rng(0)
    x, y = rng.random(200), rng.random(200)
    front = set(pareto_front(x, y).tolist())
    for k in range(200):
        dominated = np.any((x >= x[k]) & (y >= y[k]) & ((x > x[k]) | (y > y[k])))
        assert (k not in front) == dominated


def test_batches_run_coarse_to_fine_each_once():
    from strainwave.design.sweep_store import batch_order
    assert batch_order(50)[:7] == [0, 32, 16, 48, 8, 24, 40]
    for count in (1, 2, 3, 7, 50, 100, 129):
        order = batch_order(count)
        assert sorted(order) == list(range(count))
        for n in range(1, count + 1):               # the first n batches leave no gap wider than 2 count / n
            gaps = np.diff(sorted(order[:n]) + [count])
            assert gaps.max() <= max(2, 2 * count / n), (count, n)


def test_verdict_flips_and_feasible_stretches_on_the_cell_edges():
    from strainwave.outputs.sweep_grid import cell_edges, edge_segments, feasible_stretches, verdict_flips
    ys = np.linspace(0.0, 1.0, 11)
    feasible = np.zeros((3, 11), bool)
    feasible[0, 3:6] = True                         # 0.3 .. 0.5: 3 cells inside the map
    feasible[2, 9:] = True                          # 0.9 .. 1.0: reaches the map's end
    verdict = feasible.astype(float)
    verdict[1, 0] = np.nan                          # an empty cell flips with nothing
    fx, fy = verdict_flips(verdict)
    assert fx.sum() == 3 + 2 and fy.sum() == 2 + 1
    segs = edge_segments(fx, fy, cell_edges(np.array([0.0, 1.0, 2.0])), cell_edges(ys))
    assert len(segs) == 8 and ((0.5, 0.25), (0.5, 0.35)) in [tuple(map(tuple, np.round(s, 12))) for s in segs]
    runs = feasible_stretches(feasible, ys)
    assert [(r["line"], r["cells"]) for r in runs] == [(0, 3), (2, 2)]
    assert runs[0]["first"] == ys[3] and runs[0]["last"] == ys[5]
    assert runs[0]["width_at_least"] == pytest.approx(0.2) and runs[0]["width_below"] == pytest.approx(0.4)
    assert runs[1]["width_below"] == np.inf


def test_an_unfinished_grid_keeps_its_spacing():
    import pyarrow as pa
    from strainwave.outputs.sweep_grid import SweepData, grid_of
    full = {"a": np.linspace(0.0, 1.0, 11), "b": np.linspace(5.0, 6.0, 3)}
    rows = [{"a": full["a"][p], "b": v, "status": "ok"} for p in (0, 7) for v in full["b"]]   # 2 of 11 lines
    table = pa.Table.from_pylist(rows)
    xs, ys, i, j = grid_of(SweepData(table, ["a", "b"], full), "a", "b")
    assert xs.size == 11 and i.tolist() == [0, 0, 0, 7, 7, 7] and j.tolist() == [0, 1, 2] * 2
    # Without the spec's grid (or with one the designs are not on) only the values present make the grid.
    for grids in (None, {"a": full["a"] + 0.01, "b": full["b"]}):
        assert grid_of(SweepData(table, ["a", "b"], grids), "a", "b")[0].tolist() == [full["a"][0], full["a"][7]]


def test_cliffs_mark_the_jump_between_neighbours_only():
    from strainwave.outputs.sweep_grid import cliffs
    xs, ys = np.meshgrid(np.linspace(0, 1, 8), np.linspace(0, 1, 6), indexing="ij")
    z = xs + 0.5 * ys + np.where(xs > 0.5, 3.0, 0.0)       # a step of 3 between x = 3/7 and x = 4/7
    jx, jy = cliffs(z)
    assert np.nonzero(jx.any(axis=1))[0].tolist() == [3] and jx[3].all() and not jy.any()
    assert not any(m.any() for m in cliffs(xs ** 2 + ys))      # a steepening slope has no cliff


def _synthetic_sweep(folder, records, *axes):
    """A finished sweep folder holding ``records`` (one batch) over ``axes``."""
    from strainwave.design.sweep import SweepSpec
    from strainwave.design.sweep_store import write_batch
    spec = SweepSpec({"name": "synthetic"}, axes, batch_size=len(records))
    folder.mkdir()
    (folder / "_sweep.json").write_text(json.dumps({"digest": spec.digest(), "designs": len(records), "batches": 1,
                                                     "spec": spec.as_dict()}))
    write_batch(folder, 0, records)
    return folder


def test_sweep_plot_writes_maps_and_a_self_contained_page(tmp_path, capsys):
    from strainwave.design.sweep import Axis
    # A synthetic finished sweep (the figures' shapes are what matters here, not the gear).
    xs, ys = np.meshgrid(np.linspace(14, 20, 6), np.linspace(0.03, 0.12, 5), indexing="ij")
    records = []
    for k, (a, e) in enumerate(zip(xs.ravel(), ys.ravel())):
        built = e < 0.11
        r = {"design_index": k, "rack.pressure_angle_deg": a, "rack.convex_center_shift": e,
             "status": "ok" if built else "invalid", "reason": None if built else "rack.addendum: pointed"}
        if built:
            r.update({"passed": bool(a > 15 and e > 0.05), "meshing_area_percent": 30 + a + (5 if a > 17 else 0),
                      "contact_percent": 40 - 100 * e, "check.meshing_area.value": 30 + a,
                      "check.meshing_area.margin": a - 15, "check.meshing_area.passed": bool(a > 15),
                      "check.no_edge_contact.value": bool(e <= 0.05), "check.no_edge_contact.passed": bool(e > 0.05)})
        records.append(r)
    sweep = _synthetic_sweep(tmp_path / "s.parquet", records, Axis("rack.pressure_angle_deg", 14, 20, 6),
                             Axis("rack.convex_center_shift", 0.03, 0.12, 5))
    out = tmp_path / "maps"
    assert main(["sweep-plot", str(sweep), "-o", str(out)]) == 0
    written = capsys.readouterr().out
    name = "rack_pressure_angle_deg__rack_convex_center_shift"
    for f in (f"feasible_{name}.png", f"band_{name}.png", f"checks_{name}.svg", "pareto.png", "sweep.html"):
        assert (out / f).stat().st_size > 1000 and f in written
    page = (out / "sweep.html").read_text()
    assert page.count("<svg") == 4 and "src=" not in page and "<script" not in page
    # a > 15 and e > 0.05 pass: on each of the 5 a-lines above 15, e 0.0525-0.12 minus the unbuilt 0.12.
    assert "5 stretches on 5 grid lines, 3 cells at the median" in page
    assert "15 pass every check" in page and "6 cannot be built" in page
    assert main(["sweep-plot", str(sweep), "-o", str(out)]) == 2          # nothing overwritten without --force


def test_sweep_plot_over_one_input_draws_curves_with_units(tmp_path, capsys):
    from strainwave.design.sweep import Axis
    # A synthetic sweep over a_0 alone: the containment margin (mm) crosses zero at a_0 = 15.5.
    records = []
    for k, a in enumerate(np.linspace(14, 17, 7)):
        margin = 1e-4 * (15.5 - a)
        records.append({"design_index": k, "rack.pressure_angle_deg": a, "status": "ok", "reason": None,
                        "passed": bool(margin >= 0), "meshing_area_percent": 60 - a, "contact_percent": 30 - a,
                        "check.ea_contains_ed.value": 5e-5 - margin, "check.ea_contains_ed.margin": margin,
                        "check.ea_contains_ed.passed": bool(margin >= 0), "check.ea_contains_ed.unit": "mm"})
    sweep = _synthetic_sweep(tmp_path / "one.parquet", records, Axis("rack.pressure_angle_deg", 14, 17, 7))
    out = tmp_path / "curves"
    assert main(["sweep-plot", str(sweep), "-o", str(out)]) == 0
    written = capsys.readouterr().out
    for f in ("feasible_rack_pressure_angle_deg.png", "checks_rack_pressure_angle_deg.svg", "pareto.png"):
        assert (out / f).stat().st_size > 1000 and f in written
    assert "__" not in written                   # no map of a_0 against itself
    # 14, 14.5, 15, 15.5 pass (margin >= 0): one stretch of 4 cells, at least 1.5 deg wide, open below 14.
    assert ("Along rack.pressure_angle_deg: 1 stretch of 4 cells (rack.pressure_angle_deg 14-15.5, width 1.5 .. "
            "open (reaches the map's end))") in written
    svg = (out / "checks_rack_pressure_angle_deg.svg").read_text()
    assert "margin (µm)" in svg and "(a_0, deg)" in svg        # the margin in um, the input's symbol and unit


def test_sweep_plot_refuses_a_sweep_with_nothing_built(tmp_path, capsys):
    from strainwave.design.sweep import Axis
    records = [{"design_index": k, "rack.pressure_angle_deg": a, "status": "invalid",
                "reason": "rack.convex_center_offset: breaks the tangency"} for k, a in enumerate((14.0, 15.0))]
    sweep = _synthetic_sweep(tmp_path / "none.parquet", records, Axis("rack.pressure_angle_deg", 14, 15, 2))
    assert main(["sweep-plot", str(sweep), "-o", str(tmp_path / "maps")]) == 2
    err = capsys.readouterr().err
    assert "none of its 2 designs could be evaluated" in err and "rack.convex_center_offset" in err
    assert not (tmp_path / "maps").exists()


def test_sweep_map_scales_show_distinct_ticks_and_flat_margins():
    from strainwave.outputs.sweep_style import distinct_format, is_flat, shown, symlog_ticks
    # The interference margin, 0.1 um to within picometres: flat (below the figures' 1e-6 mm accuracy).
    assert is_flat(np.array([9.99999e-5, 9.99977e-5, np.nan]), "mm")
    assert not is_flat(np.array([1e-4, 1.02e-4]), "mm")
    assert is_flat(np.array([62.59801, 62.59805]), "deg") and not is_flat(np.array([62.598, 62.599]), "deg")
    fmt = distinct_format([0.0999990, 0.0999995, 0.1000000])
    assert len({fmt % t for t in (0.0999990, 0.0999995, 0.1000000)}) == 3 and fmt == "%.6g"
    assert symlog_ticks(1e-3, 1.0).tolist() == [-1.0, -0.1, -0.01, 0.0, 0.01, 0.1, 1.0]
    assert symlog_ticks(1e-5, 10.0).tolist()[:2] == [-10.0, -1.0] and len(symlog_ticks(1e-5, 10.0)) == 9
    assert shown(np.array([5e-5]), "mm")[1] == "µm" and shown(np.array([5e-5]), "mm")[0][0] == pytest.approx(0.05)


def test_sweep_robustness_compares_length_margins_only():
    import pyarrow as pa
    from strainwave.outputs.sweep_grid import SweepData
    table = pa.table({"design_index": [0, 1], "status": ["ok", "ok"], "passed": [True, True], "x": [0.0, 1.0],
                      "check.a.margin": [2e-5, 3e-4], "check.a.passed": [True, True], "check.a.unit": ["mm", "mm"],
                      "check.area.margin": [1e-6, 9.0], "check.area.passed": [True, True],
                      "check.area.unit": ["%", "%"]})
    # A meshing-area margin of 1e-6 % is not a smaller margin than 2e-5 mm: the units differ.
    assert SweepData(table, ["x"]).robustness().tolist() == [2e-5, 3e-4]


def test_end_warnings_build_every_tooth_family():
    """The ends were checked by building the rack alone, which knows the double-arc and involute racks
    only: a sweep of an S-tooth design warned 'rack.type: unknown rack parameters' at both ends."""
    import tomllib
    from strainwave.design.sweep import end_warnings
    from pathlib import Path
    base = tomllib.loads((Path(__file__).resolve().parents[1] / "examples" / "paper-90-s-tooth.toml").read_text())
    assert end_warnings(make_spec(base, ["wave_generator.beta_deg=20:30:3"])) == []
    pointed = end_warnings(make_spec(base, ["rack.shape_factor=1:5:3"]))
    assert len(pointed) == 1 and "rack.shape_factor = 5" in pointed[0] and "pointed below its tip circle" in pointed[0]


def test_a_design_not_evaluated_breaks_a_feasible_stretch_but_does_not_bound_it():
    from strainwave.outputs.sweep_grid import feasible_stretches
    ys = np.linspace(0.0, 1.0, 11)
    feasible = np.zeros((1, 11), bool)
    feasible[0, [3, 5, 6]] = True
    evaluated = np.ones((1, 11), bool)
    evaluated[0, [4, 7, 8]] = False                 # 4 inside the passing cells, 7 and 8 beyond them
    runs = feasible_stretches(feasible, ys, evaluated)
    # 3 alone (4 may pass or fail) and 5-6; both bounded by the failing cells 2 and 9 only.
    assert [(r["first"], r["cells"]) for r in runs] == [(ys[3], 1), (ys[5], 2)]
    assert [r["width_below"] for r in runs] == pytest.approx([0.7, 0.7])
    assert runs[1]["width_at_least"] == pytest.approx(0.1)
    # Counted as failing, 4 and 7 would bound them at 0.2 and 0.3: narrower than a finished sweep may find.
    assert [r["width_below"] for r in feasible_stretches(feasible, ys)] == pytest.approx([0.2, 0.3])


def test_an_unfinished_one_input_sweep_draws_no_curve_across_the_designs_not_evaluated(tmp_path, capsys):
    from strainwave.design.sweep import Axis
    from strainwave.outputs.sweep_grid import SweepData
    from strainwave.outputs.sweep_lines import check_lines, feasible_line
    import pyarrow as pa
    grid = np.linspace(14, 17, 7)
    records = []
    for k in (0, 1, 2, 5, 6):                       # 15.5 and 16 not evaluated yet
        a, margin = grid[k], 1e-4 * (15.75 - abs(grid[k] - 15.0) - 15.0)
        records.append({"design_index": k, "rack.pressure_angle_deg": a, "status": "ok", "reason": None,
                        "passed": bool(margin >= 0), "meshing_area_percent": 60 - a, "contact_percent": 30 - a,
                        "check.ea_contains_ed.value": 5e-5 - margin, "check.ea_contains_ed.margin": margin,
                        "check.ea_contains_ed.passed": bool(margin >= 0), "check.ea_contains_ed.unit": "mm"})
    data = SweepData(pa.Table.from_pylist(records), ["rack.pressure_angle_deg"], {"rack.pressure_angle_deg": grid})
    fig, n_cliffs = feasible_line(data, "rack.pressure_angle_deg", "a_0")
    area = fig.axes[0].lines[0].get_ydata()
    assert area.size == 7 and np.isnan(area[3:5]).all() and np.isfinite(area[[0, 1, 2, 5, 6]]).all()
    assert n_cliffs == 0
    margin = check_lines(data, "rack.pressure_angle_deg", "a_0").axes[0].lines[0].get_ydata()
    assert margin.size == 7 and np.isnan(margin[3:5]).all()
    sweep = _synthetic_sweep(tmp_path / "part.parquet", records, Axis("rack.pressure_angle_deg", 14, 17, 7))
    assert main(["sweep-plot", str(sweep), "-o", str(tmp_path / "curves")]) == 0
    # 14.5 and 15 pass (14.25 .. 15.75); 14 fails, 16.5 fails: below 16.5 - 14 = 2.5, 15.5 and 16 may pass.
    assert ("1 stretch of 2 cells (rack.pressure_angle_deg 14.5-15, width 0.5 .. < 2.5 deg)"
            in capsys.readouterr().out)
    svg = (tmp_path / "curves" / "feasible_rack_pressure_angle_deg.svg").read_text()
    assert "not evaluated (unfinished sweep: 2 of 7)" in svg


def test_a_sweep_none_of_whose_designs_could_be_evaluated_says_what_usually_causes_it():
    """Every design unbuildable (the base pinning l_a while a_0 varies): the outcome says none could be
    evaluated and points to the base file; a sweep with one evaluated design does not."""
    import pyarrow as pa
    from strainwave.cli.sweep import outcome_lines
    reason = "rack.convex_center_offset: 0.261 mm does not let the arc share the flank tangent"
    table = pa.table({"status": ["invalid"] * 3, "passed": [None] * 3, "reason": [reason] * 3})
    lines = outcome_lines(table)
    assert lines[0].startswith("  0 pass every check, 3 cannot be built")
    assert lines[1].startswith("  3 on rack.convex_center_offset, e.g.")
    assert "no design of the sweep could be built" in lines[-1] and "usually" in lines[-1]
    some = pa.table({"status": ["ok", "invalid"], "passed": [False, None], "reason": [None, reason]})
    assert not any("could be built" in line for line in outcome_lines(some))
    # Unexpected errors are no sign of a pinned key: not said.
    errors = pa.table({"status": ["error"] * 2, "passed": [None] * 2, "reason": ["ZeroDivisionError: x"] * 2})
    assert not any("could be built" in line for line in outcome_lines(errors))
