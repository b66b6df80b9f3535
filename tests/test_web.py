"""``strainwave serve``: the JSON API (validation, safety, save round trip) and the page in a real browser.

The browser test drives headless Chromium (Debian's ``chromium``, as the report test uses) through
Playwright's Python package pointed at the system browser; it is skipped, saying so, where either
is missing. It prints the measured update latency of a parameter change (no timed assertion:
speed is benchmarked, not tested).
"""

import json
import math
import multiprocessing
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest
from starlette.testclient import TestClient

from strainwave.cli.main import main
from strainwave.design.files import example_path, design_from_dict
from strainwave.design.pipeline import evaluate
from strainwave.outputs.exports_csv import fs_points
from strainwave.web.app import create_app
from strainwave.web.jobs import MAX_RUNNING
from strainwave.web.schema import _tooth_families

CHROMIUM = shutil.which("chromium") or next((p for p in ("/usr/bin/chromium",) if Path(p).exists()), None)


def example_dict() -> dict:
    return tomllib.loads(example_path().read_text(encoding="utf-8"))


@pytest.fixture()
def served(tmp_path):
    """A design file of the user's (a copy of the example), an output folder, and the app's client."""
    file = tmp_path / "mine.toml"
    shutil.copyfile(example_path(), file)
    out = tmp_path / "out"
    with TestClient(create_app(file, out)) as client:
        yield client, file, out


def test_schema_describes_every_key_the_parser_takes(served):
    client, _file, _out = served
    schema = client.get("/api/schema").json()
    sections = {s["section"]: s for s in schema["sections"]}
    assert list(sections) == ["drive", "wave_generator", "rack", "analysis", "material", "modification", "errors", "load"]
    tooth = sections["rack"]
    keys = {(k["section"], k["key"]) for k in tooth["keys"]}
    for family, (section, kinds, _optional) in _tooth_families().items():
        assert {(section, key) for key in kinds} <= keys, family
        assert tooth["type_sections"][family] == section
    assert {"double-circular-arc", "involute"} <= set(tooth["variants"])
    assert {("drive", k) for k in ("flexspline_teeth", "module", "working_depth")} <= {
        ("drive", k["key"]) for k in sections["drive"]["keys"]}
    a0 = next(k for k in tooth["keys"] if k["key"] == "pressure_angle_deg" and k["section"] == "rack")
    assert (a0["symbol"], a0["unit"], a0["kind"]) == ("a_0", "deg", "float")
    assert schema["design"]["rack"]["pressure_angle_deg"] == 16.5
    # The generators whose own data set w_0, which the page leaves [drive] w_0 out for: each really
    # does (its spec's deformation_of gives a number), the others do not.
    from strainwave.design.files import design_from_dict
    assert sections["wave_generator"]["sets_deformation"] == ["fourier", "measured"]
    fourier = design_from_dict({**{k: v for k, v in schema["design"].items() if k != "wave_generator"},
                                "drive": {k: v for k, v in schema["design"]["drive"].items() if k != "max_radial_deformation"},
                                "wave_generator": {"type": "fourier", "coefficients": [0.3, 0.01]}})
    assert fourier.drive.max_radial_deformation == pytest.approx(0.31)


def test_form_has_the_pancake_flag_and_the_material(served):
    client, _file, _out = served
    sections = {s["section"]: s for s in client.get("/api/schema").json()["sections"]}
    drive = {k["key"]: k for k in sections["drive"]["keys"]}
    assert (drive["dynamic_spline"]["kind"], drive["dynamic_spline"]["optional"]) == ("bool", True)
    assert (drive["rim_thickness"]["symbol"], drive["rim_thickness"]["unit"]) == ("s", "mm")
    e = next(k for k in sections["material"]["keys"] if k["key"] == "youngs_modulus")
    assert (e["symbol"], e["unit"], e["kind"], e["optional"]) == ("E", "MPa", "float", True)
    data = example_dict()
    data["drive"].update(rim_thickness=2.865, dynamic_spline=True)
    data["material"] = {"youngs_modulus": 2.07e5}
    r = client.post("/api/evaluate", json={"design": data})
    assert r.status_code == 200, r.text


@pytest.mark.parametrize("kinematics", ["paper", "exact"])
def test_wave_plot_follows_the_kinematic_reading(kinematics):
    from strainwave.web.plotdata import wave_generator
    data = example_dict()
    data.setdefault("analysis", {})["kinematics"] = kinematics
    ev = evaluate(design_from_dict(data), sensitivity=False)
    wave = wave_generator(ev)
    shape = ev.motion.wave(np.radians(wave["phi_deg"]))
    assert wave["kinematics"] == kinematics
    assert np.max(np.abs(np.array(wave["w"]) - shape.w)) < 1e-7
    # The readings differ at second order: at the minor axis by 3.1 um (docs/readings.md).
    assert wave["w"][45] == pytest.approx(-0.370092 if kinematics == "paper" else -0.373191, abs=2e-6)


def test_evaluate_gives_the_figures_and_checks_of_the_pipeline(served, example):
    client, _file, _out = served
    r = client.post("/api/evaluate", json={"design": example_dict()})
    assert r.status_code == 200
    view = r.json()
    assert [c["name"] for c in view["checks"]] == [c.name for c in example.checks]
    assert [c["passed"] for c in view["checks"]] == [c.passed for c in example.checks]
    figures = {f["key"]: f["value"] for f in view["key_figures"]}
    for key, value in figures.items():
        assert value == pytest.approx(example.figures[key], rel=1e-12, abs=1e-15), key
    clearance = view["plots"]["clearance"]
    assert len(clearance["phi_deg"]) == len(example.meshing.phi)
    assert min(clearance["tooth"]) == pytest.approx(example.meshing.clearance.min() * 1e3, abs=1e-4)
    # The tooth's poses are the motion's (placed by the page as Rot(Phi) p + o).
    poses = view["plots"]["teeth"]["poses"]
    st = example.motion.state(math.radians(poses["phi_deg"][30]))
    assert poses["x"][30] == pytest.approx(float(st.origin[0]), abs=1e-6)
    assert poses["turn"][30] == pytest.approx(float(st.turn), abs=1e-11)
    # The FS outline is the analysed samples, part by part as the CSV profile's (fs_points), from the
    # left root to the right root: the same ends, every point on its part's curve.
    shift = np.array([0.0, example.fs.neutral_radius])
    fine = [(p - shift, name) for p, _n, name in fs_points(example.fs, 0.0005)]
    rows = [(np.reshape(row["xy"], (-1, 2)), row["part"]) for row in view["plots"]["teeth"]["fs"]]
    assert [name for _p, name in rows] == [name for _p, name in fine]
    for (p, name), (q, _name) in zip(rows, fine):
        assert np.hypot(*(p[0] - q[0])) < 2e-6 and np.hypot(*(p[-1] - q[-1])) < 2e-6, name
        nearest = np.min(np.hypot(*(p[:, None, :] - q[None, :, :]).transpose(2, 0, 1)), axis=1)
        assert nearest.max() < 0.3e-3, name            # within half the 0.5 um spacing of the fine polyline
    assert len(rows[0][0]) > 1 and sum(len(p) for p, _name in rows) >= len(example.samples.points) * 2 - 1


def test_gap_sensitivity_is_the_full_evaluations(served, example):
    client, _file, _out = served
    r = client.post("/api/sensitivity", json={"design": example_dict()}).json()
    expected = example.figures["gap_sensitivity"]
    assert set(r["sensitivity"]) == set(expected) and len(expected) == 4
    for key, gap in expected.items():
        assert r["sensitivity"][key] == pytest.approx(gap, rel=1e-12, abs=1e-15), key
    assert r["gap_addendum_outside_mm"] == example.figures["gap_addendum_outside_mm"]
    # Worked out in a worker process, a design that cannot be built still gets its one line.
    data = example_dict()
    data["rack"]["addendum"] = -0.1
    bad = client.post("/api/sensitivity", json={"design": data})
    assert bad.status_code == 422 and bad.json()["error"]["key"] == "rack.addendum"
    # A worker that died (killed, out of memory) is replaced: the next request is answered.
    workers = multiprocessing.active_children()
    assert workers
    for child in workers:
        os.kill(child.pid, signal.SIGKILL)
        child.join(timeout=10)
    again = client.post("/api/sensitivity", json={"design": example_dict()})
    assert again.status_code == 200 and again.json()["sensitivity"] == r["sensitivity"]


@pytest.mark.parametrize("change, key, words", [
    (("rack", "addendum", -0.1), "rack.addendum", "must be positive"),
    (("rack", "pressure_angle_deg", "sixteen"), "rack.pressure_angle_deg", "must be a number"),
    (("rack", "colour", 1), "rack.colour", "unknown key"),
    (("drive", "circular_spline_teeth", 261), "drive.circular_spline_teeth", "even"),
])
def test_a_bad_design_names_its_key_and_rule(served, change, key, words):
    client, _file, _out = served
    data = example_dict()
    section, name, value = change
    data[section][name] = value
    r = client.post("/api/evaluate", json={"design": data})
    assert r.status_code == 422
    err = r.json()["error"]
    assert err["key"] == key and words in err["message"] and err["line"].startswith(key)


def test_no_design_from_the_page_names_a_file(served):
    client, _file, _out = served
    data = example_dict()
    data["wave_generator"] = {"type": "measured", "file": "/etc/passwd"}
    for path in ("/api/evaluate", "/api/save", "/api/jobs"):
        r = client.post(path, json={"design": data, "target": "out", "kind": "report"})
        assert r.status_code == 422 and r.json()["error"]["key"] == "wave_generator.file", path
    text = "\n".join(f"{k} = {v!r}" for k, v in [("name", "x")]) + "\n[wave_generator]\nfile = '/etc/passwd'\n"
    assert client.post("/api/parse", json={"text": text}).json()["error"]["key"] == "wave_generator.file"


@pytest.mark.parametrize("body", [b"{not json", b"[1, 2]", b'"text"', b'{"design":' * 5000 + b"1" + b"}" * 5000])
def test_a_malformed_request_is_a_clear_error_not_a_traceback(served, body):
    client, _file, _out = served
    r = client.post("/api/evaluate", content=body, headers={"Content-Type": "application/json"})
    assert r.status_code == 400
    assert "Traceback" not in r.text and r.json()["error"]["message"].startswith("the request body")


def test_oversized_request_and_unknown_route_answer_json(served):
    client, _file, _out = served
    r = client.post("/api/evaluate", content=b" " * 300_000, headers={"Content-Type": "application/json"})
    assert r.status_code == 400 and "larger than" in r.json()["error"]["message"]
    assert client.get("/api/nothing").json()["error"]["message"] == "Not Found"
    assert client.get("/static/../../pyproject.toml").status_code == 404


def test_save_writes_only_the_given_file_or_the_output_folder(served, tmp_path):
    client, file, out = served
    data = example_dict()
    data["name"] = "../../escape/me"
    data["rack"]["pressure_angle_deg"] = 16.0
    del data["rack"]["convex_center_offset"], data["rack"]["concave_center_offset"]
    r = client.post("/api/save", json={"design": data, "target": "out"})
    assert r.status_code == 200
    saved = out / "escape-me.toml"
    assert r.json()["path"] == str(saved) and saved.exists()
    assert sorted(p.name for p in tmp_path.rglob("*.toml")) == ["escape-me.toml", "mine.toml"]
    # Never overwritten unless the page says so.
    assert client.post("/api/save", json={"design": data, "target": "out"}).status_code == 409
    assert client.post("/api/save", json={"design": data, "target": "out", "overwrite": True}).status_code == 200
    for target in ("/tmp/x.toml", "../x", None):
        assert client.post("/api/save", json={"design": data, "target": target}).status_code == 422
    # The design file named on the command line, after the page asked.
    assert client.post("/api/save", json={"design": data, "target": "file"}).status_code == 409
    assert client.post("/api/save", json={"design": data, "target": "file", "overwrite": True}).status_code == 200
    text = file.read_text(encoding="utf-8")
    assert "# a_0: pressure angle (deg)" in text
    assert design_from_dict(tomllib.loads(text)) == design_from_dict(data)


def test_as_built_sections_are_fields_and_survive_save(tmp_path):
    """[modification], [errors], [load] are form sections (every key the parser reads, with its unit);
    edited in the page they are validated, and saved and read back with the edits."""
    from strainwave.design.asbuilt_files import ASBUILT_SECTIONS, section_keys
    file = tmp_path / "as-built.toml"
    shutil.copyfile(Path(__file__).resolve().parent.parent / "examples" / "paper-90-as-built.toml", file)
    before = tomllib.loads(file.read_text(encoding="utf-8"))
    assert {"modification", "errors", "load"} <= set(before)
    with TestClient(create_app(file, None)) as client:
        schema = client.get("/api/schema").json()
        sections = {s["section"]: s for s in schema["sections"]}
        for name, cls in ASBUILT_SECTIONS.items():
            keys = {k["key"]: k for k in sections[name]["keys"]}
            assert set(keys) == set(section_keys(cls)), name
            assert sections[name]["optional_table"] and all(k["optional"] for k in keys.values())
        assert sections["errors"]["keys"][0]["unit"] == "mm"
        assert {k["key"]: k["unit"] for k in sections["errors"]["keys"]}["cs_runout_phase_deg"] == "deg"
        data = schema["design"]
        assert data == before
        data["rack"]["pressure_angle_deg"] = 16.0
        del data["rack"]["convex_center_offset"], data["rack"]["concave_center_offset"]
        data["modification"]["root_clearance"] = 0.02
        data["errors"]["wg_runout"] = 0.003
        data["load"]["poisson_ratio"] = 0.29
        r = client.post("/api/evaluate", json={"design": data})
        assert r.status_code == 200, r.text
        ideal = {k: v for k, v in data.items() if k not in ("modification", "errors", "load")}
        root = {f["key"]: f["value"] for f in r.json()["key_figures"]}["cs_root_radius_mm"]
        ideal_root = {f["key"]: f["value"] for f in client.post("/api/evaluate", json={"design": ideal}).json()["key_figures"]}
        assert root - ideal_root["cs_root_radius_mm"] == pytest.approx(0.02, abs=1e-9)   # the modified pair is shown
        bad = json.loads(json.dumps(data))
        bad["modification"]["root_clearance"] = 0.05
        r = client.post("/api/evaluate", json={"design": bad})
        assert r.status_code == 422 and r.json()["error"]["key"] == "modification.root_clearance"
        assert "0.1 m" in r.json()["error"]["message"]
        assert client.post("/api/save", json={"design": data, "target": "file", "overwrite": True}).status_code == 200
    text = file.read_text(encoding="utf-8")
    assert "wave-generator runout" in text                              # commented like the other keys
    after = tomllib.loads(text)
    assert after["modification"]["root_clearance"] == 0.02 and after["errors"]["wg_runout"] == 0.003
    assert {k: after[k] for k in ("modification", "errors", "load")} == {k: data[k] for k in ("modification", "errors", "load")}
    assert design_from_dict(after) == design_from_dict(data)


def test_download_and_upload_round_trip(served):
    client, _file, _out = served
    r = client.post("/api/toml", json={"design": example_dict()})
    assert r.status_code == 200 and 'filename="paper-90.toml"' in r.headers["content-disposition"]
    back = client.post("/api/parse", json={"text": r.text}).json()["design"]
    assert design_from_dict(back) == design_from_dict(example_dict())
    bad = client.post("/api/parse", json={"text": "[drive\nmodule = 1"})
    assert bad.status_code == 422 and "not valid TOML" in bad.json()["error"]["message"]


def test_jobs_are_validated_and_cancellable(served):
    client, _file, _out = served
    data = example_dict()
    for body, key in (({"kind": "format-disk"}, "kind"), ({"kind": "optimise", "max_evaluations": 5}, "max_evaluations"),
                      ({"kind": "optimise", "method": "magic"}, "method")):
        r = client.post("/api/jobs", json={"design": data, **body})
        assert r.status_code == 422 and r.json()["error"]["key"] == key
    jobs = [client.post("/api/jobs", json={"design": data, "kind": kind, "max_evaluations": 20}).json()
            for kind in ["optimise"] * MAX_RUNNING + ["analyse", "report"]]
    job = jobs[0]
    assert all(j["state"] in ("queued", "running") and re.fullmatch(r"[0-9a-f]{32}", j["id"]) for j in jobs)
    for _ in range(100):                    # the first MAX_RUNNING take the slots, the next waits its turn
        states = [client.get(f"/api/jobs/{j['id']}").json() for j in jobs]
        if all(s["state"] == "running" for s in states[:MAX_RUNNING]):
            break
        time.sleep(0.05)
    assert [s["state"] for s in states] == ["running"] * MAX_RUNNING + ["queued"] * 2
    # First come, first served: each waiting job says how many start before it.
    assert [s["ahead"] for s in states[MAX_RUNNING:]] == [0, 1]
    assert states[-1]["last"].startswith("waiting for a free slot behind 1 job:")
    # The optimisation runs in a process of its own: edits are answered meanwhile.
    assert client.post("/api/evaluate", json={"design": data}).status_code == 200
    assert client.get(f"/api/jobs/{job['id']}").json()["state"] == "running"
    assert [client.delete(f"/api/jobs/{j['id']}").json()["state"] for j in reversed(jobs)] == ["cancelled"] * len(jobs)
    assert client.get(f"/api/jobs/{job['id']}/file").status_code == 422
    assert client.get("/api/jobs/../../etc").status_code == 404


def test_every_family_and_generator_the_page_offers_starts_buildable(served):
    """Switching the tooth family or the wave generator in the page (form.js fillVariant: the
    server's first table for the type where it has one, else the keys shared with the last type
    plus the loaded design's) gives a design that evaluates; only the types naming a file are left
    out (the page offers them only as the server's design file names them)."""
    client, _file, _out = served
    schema = client.get("/api/schema").json()
    sections = {s["section"]: s for s in schema["sections"]}
    loaded = schema["design"]
    for k in ("convex_center_offset", "concave_center_offset"):     # prefer_derived: the page drops them
        del loaded["rack"][k]
    view = client.post("/api/evaluate", json={"design": loaded}).json()
    tried = 0
    for group, current in (("rack", "rack"), ("wave_generator", "wave_generator")):
        sec = sections[group]
        for type_name, keys in sec["variants"].items():
            if "file" in keys:
                continue
            section = sec["type_sections"][type_name]
            data = json.loads(json.dumps(loaded))
            old = data.pop(current)
            required = {k["key"] for k in sec["keys"] if k["section"] == section and not k["optional"]}
            if type_name in view["starting"]:
                table = {"type": type_name, **view["starting"][type_name]}
            else:
                table = {k: v for k, v in old.items() if k in keys and section == current} | {"type": type_name}
            table |= {k: loaded[section][k] for k in required & set(keys) - set(table) if k in loaded.get(section, {})}
            data[section] = table
            r = client.post("/api/evaluate", json={"design": data})
            assert r.status_code == 200, (type_name, r.json())
            tried += 1
    assert tried >= 9


def test_the_optimisers_progress_lines_drive_the_bar(capsys, tmp_path):
    """The optimiser's own progress printer (wrapped lines): one line per report on the page, and the
    evaluations spent of the budget are the bar's share."""
    from strainwave.design.optimise.candidates import Progress
    from strainwave.web.jobs import Job
    Progress(True, budget=40).line(17, "best: score -64.6553, violation 35.5; " + "a_0 16.500 deg, " * 12)
    printed = capsys.readouterr().err.splitlines()
    assert len(printed) > 1                                     # wrapped, as the optimiser prints it
    job = Job("0" * 32, "optimise", "paper-90", tmp_path, [["optimise"]], budget=40)
    for line in printed:
        job._progress(line, 0)
    assert job.done_share == pytest.approx(17 / 40)
    assert len(job.lines) == 1 and job.status()["last"].startswith("[  17/40") and "a_0 16.500 deg" in job.lines[0]


def test_serve_refuses_bad_input_in_one_line(tmp_path, capsys):
    assert main(["serve", str(tmp_path / "missing.toml")]) == 2
    with pytest.raises(SystemExit) as stop:           # refused by the parser, as every range is
        main(["serve", "--port", "70000"])
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "does not exist" in err[0] and "--port" in err[1]


# ------------------------------------------------------------------------------------- browser


@pytest.fixture()
def server(tmp_path):
    """``strainwave serve`` in its own process on a free port; yields (url, design file, out folder)."""
    file = tmp_path / "mine.toml"
    shutil.copyfile(example_path(), file)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "strainwave", "serve", str(file), "--port", "0", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    line = proc.stdout.readline()
    match = re.search(r"http://127\.0\.0\.1:\d+/", line)
    try:
        assert match, line
        yield match.group(0), file, out
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def _table(page, selector):
    return page.locator(selector).inner_text()


def test_page_follows_a_change_shows_a_bad_value_and_saves(server, tmp_path):
    playwright = pytest.importorskip("playwright.sync_api", reason="the browser test needs Playwright (pip install playwright)")
    if CHROMIUM is None:
        pytest.skip("the browser test needs Debian's chromium (apt-get install -y chromium)")
    url, _file, out = server
    with playwright.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": 1500, "height": 1000})
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(url)
        page.wait_for_function("window.designer.view !== null", timeout=20_000)
        # Once the edits pause the page asks for the gap's sensitivity (and the test measures the
        # next update without it running alongside).
        page.wait_for_function("document.querySelector('#sensitivity').textContent.includes(' now ')", timeout=30_000)
        before_checks = _table(page, "#checks")
        before_curve = page.locator('#plot-clearance path[data-name="right flank"]').get_attribute("d")
        # The reference lines' labels lie over the curves (drawn after them), not under the flank's curve.
        assert page.evaluate("""(() => { const kids = [...document.querySelectorAll('#plot-clearance svg > g[clip-path] > *')];
            const label = kids.findIndex(e => e.textContent.startsWith('near-contact band'));
            const curve = kids.findIndex(e => e.getAttribute('data-name') === 'right flank');
            return label > curve && curve >= 0; })()""")
        page.screenshot(path=str(tmp_path / "loaded.png"))

        # a_0 16.5 -> 16.0: the checks table and the clearance plot follow, without a reload.
        n = page.evaluate("window.designer.latency.length")
        page.locator('input[name="rack.pressure_angle_deg"]').fill("16.0")
        # Polled by a timer, not in each animation frame (a predicate run there would count as paint).
        page.wait_for_function(f"window.designer.latency.length > {n} && !window.designer.inflight", polling=25,
                               timeout=20_000)
        t = page.evaluate("window.designer.timing.slice(-1)[0]")
        # Reported, not asserted (speed is benchmarked: benchmarks/bench_web.py); measured by the page
        # itself from the input event to the update painted.
        print(f"\nupdate latency after a change of a_0: {t['total']:.0f} ms input to painted "
              f"(server {t['handler']:.0f} ms, of which evaluation {t['evaluate']:.0f} ms; "
              f"transport {t['request'] - t['handler']:.0f} ms; page {t['json'] + t['tables'] + t['plots'] + t['paint']:.0f} ms)")
        assert t["total"] >= t["request"] >= t["handler"] >= t["server"] >= t["evaluate"] > 0
        assert page.evaluate("window.designer.design.rack.pressure_angle_deg") == 16.0
        after_checks = _table(page, "#checks")
        after_curve = page.locator('#plot-clearance path[data-name="right flank"]').get_attribute("d")
        assert after_checks != before_checks and after_curve != before_curve
        page.screenshot(path=str(tmp_path / "changed.png"))

        # A bad value: its one-line reason beside its field, the last good plots stay.
        page.locator('input[name="rack.addendum"]').fill("-0.1")
        message = page.locator('.error[data-key="rack.addendum"]')
        message.wait_for(state="visible", timeout=20_000)
        page.wait_for_function("!window.designer.inflight")
        assert "must be positive" in message.inner_text()
        assert page.locator("#design-error").is_visible()
        assert page.locator('#plot-clearance path[data-name="right flank"]').get_attribute("d") == after_curve
        page.screenshot(path=str(tmp_path / "bad.png"))
        page.locator('input[name="rack.addendum"]').fill("0.3675")
        page.wait_for_function("window.designer.error === null && !window.designer.inflight", timeout=20_000)
        assert message.inner_text() == ""
        # A value the page refuses itself (not an integer) is said like the server's refusals: the
        # banner names it, the results are greyed as the last good design's, the status says so.
        page.locator('input[name="drive.flexspline_teeth"]').fill("259.5")
        assert "drive.flexspline_teeth: must be an integer" in page.locator("#design-error").inner_text()
        assert page.evaluate("document.querySelector('#results').classList.contains('stale')")
        assert page.locator("#status").inner_text() == "not evaluated"
        page.locator('input[name="drive.flexspline_teeth"]').fill("260")
        page.wait_for_function("window.designer.error === null && !window.designer.inflight", timeout=20_000)
        assert not page.locator("#design-error").is_visible()
        shown = {f["key"]: f["value"] for f in page.evaluate("window.designer.view.key_figures")}

        # Save into the output folder; the file reads back and `strainwave design` gives the same figures.
        page.locator("#save-out").click()
        page.locator("#note.good").wait_for(timeout=20_000)
        saved = out / "paper-90.toml"
        assert saved.exists() and str(saved) in page.locator("#note").inner_text()

        # Pin this design, open another file (the example, a_0 = 16.5): both side by side.
        page.locator("#pin").click()
        n = page.evaluate("window.designer.latency.length")
        page.locator("#open").set_input_files(str(example_path()))
        page.wait_for_function(f"window.designer.latency.length > {n} && !window.designer.inflight", timeout=20_000)
        assert page.locator('input[name="rack.pressure_angle_deg"]').input_value() == "16.5"
        assert page.locator("#checks th.pin").count() == 2
        assert page.locator('#plot-clearance path[data-name="pinned tooth"]').count() == 1
        page.screenshot(path=str(tmp_path / "pinned.png"))

        # The pancake flag is a checkbox; [material] is in the design only while E is given.
        flag = page.locator('input[name="drive.dynamic_spline"]')
        flag.check()
        assert page.evaluate("window.designer.design.drive.dynamic_spline") is True
        flag.uncheck()
        assert page.evaluate("window.designer.design.drive.dynamic_spline === undefined")
        assert page.evaluate("window.designer.design.material === undefined")
        modulus = page.locator('.field[data-key="material.youngs_modulus"]')
        page.locator('details[data-section="material"] > summary').click()    # folded while left out
        modulus.locator("input.set").check()
        modulus.locator("input.num").fill("207000")
        assert page.evaluate("window.designer.design.material.youngs_modulus") == 207000
        modulus.locator("input.set").uncheck()
        assert page.evaluate("window.designer.design.material === undefined")
        page.wait_for_function("!window.designer.inflight", timeout=20_000)
        assert "paper's reading" in page.locator("#wave-reading").inner_text()

        # An as-built field: the CS root deepened by 10 um moves the CS root radius by as much.
        root = lambda: next(f["value"] for f in page.evaluate("window.designer.view.key_figures")
                            if f["key"] == "cs_root_radius_mm")
        ideal_root = root()
        page.locator('details[data-section="modification"] > summary').click()
        clearance = page.locator('.field[data-key="modification.root_clearance"]')
        clearance.locator("input.set").check()
        n = page.evaluate("window.designer.latency.length")
        clearance.locator("input.num").fill("0.01")
        page.wait_for_function(f"window.designer.latency.length > {n} && !window.designer.inflight", timeout=20_000)
        assert page.evaluate("window.designer.design.modification.root_clearance") == 0.01
        assert root() - ideal_root == pytest.approx(0.01, abs=1e-9)
        clearance.locator("input.set").uncheck()
        assert page.evaluate("window.designer.design.modification === undefined")

        # Another tooth family in its own section starts buildable; switching back restores the rack.
        family = page.locator('select[name="rack.type"]')
        rack = page.evaluate("window.designer.design.rack")
        family.select_option("double-circular-arc-common-tangent")
        page.wait_for_function("window.designer.design.flexspline_tooth && !window.designer.inflight "
                               "&& window.designer.view.checks.length > 0", timeout=20_000)
        page.wait_for_function("!window.designer.inflight && window.designer.error === null", timeout=20_000)
        assert "FS flank line" in page.locator("#plot-teeth").inner_text()
        page.screenshot(path=str(tmp_path / "common-tangent.png"))
        page.locator('select[name="flexspline_tooth.type"]').select_option("double-circular-arc")
        assert page.evaluate("window.designer.design.rack") == rack
        assert page.evaluate("window.designer.design.flexspline_tooth === undefined")
        page.wait_for_function("!window.designer.inflight && window.designer.error === null", timeout=20_000)
        assert not errors, errors
        browser.close()
    data = tomllib.loads(saved.read_text(encoding="utf-8"))
    assert data["rack"]["pressure_angle_deg"] == 16.0
    assert main(["design", str(saved), "--json", str(tmp_path / "saved.json")]) == 0
    figures = json.loads((tmp_path / "saved.json").read_text(encoding="utf-8"))["figures"]
    for key, value in shown.items():
        assert figures[key] == pytest.approx(value, rel=1e-12, abs=1e-15), key
    assert evaluate(design_from_dict(data)).figures["meshing_start_deg"] == pytest.approx(shown["meshing_start_deg"], abs=1e-12)
