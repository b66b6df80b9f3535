"""The HTML report: complete, self-contained, and it opens in a headless browser without errors.

The browser test needs Debian's ``chromium`` (``apt-get install -y chromium``) and is skipped, saying
so, where it is not installed.
"""

import html
import json
import re
import shutil
import subprocess

import numpy as np
import pytest

from strainwave.cli.main import main
from strainwave.design.pipeline import evaluate
from strainwave.design.files import paper_example
from strainwave.outputs.plots import FIGURES
from strainwave.outputs.report import report_html

CHROMIUM = shutil.which("chromium")


@pytest.fixture(scope="module")
def ev():
    return evaluate(paper_example())


@pytest.fixture(scope="module")
def report(ev, tmp_path_factory):
    path = tmp_path_factory.mktemp("report") / "report.html"
    from strainwave.design.results import file_source
    from strainwave.design.files import example_path, read_design_file
    path.write_text(report_html(ev, source=file_source(read_design_file(example_path())), command=["strainwave", "report"],
                                date="2026-01-02 03:04 UTC"), encoding="utf-8")
    return path


def test_report_holds_inputs_checks_warnings_and_every_figure(ev, report):
    text = report.read_text(encoding="utf-8")
    for name, _f in FIGURES:
        assert re.search(f"<figure id='{name}'><svg", text), name
    assert text.count("<figcaption>") == len(FIGURES)
    for check in ev.checks:
        assert check.name in text
    assert text.count("class='pass'") == sum(c.passed for c in ev.checks)
    assert text.count("class='fail'") == sum(not c.passed for c in ev.checks)
    for warning in ev.warnings:
        assert warning.replace("'", "&#x27;") in text
    assert "Z_R" in text and "pressure angle" in text and "r_aG" in text
    # Self-contained: no scripts, no external resources.
    assert "<script" not in text
    assert not re.search(r"""(src|href)=["']?(https?:|//)""", text)
    # Element ids of the inline SVGs must not collide between figures.
    ids = re.findall(r'\sid="([^"]+)"', text)
    assert len(ids) == len(set(ids))


def test_report_command_never_overwrites(tmp_path, capsys):
    out = tmp_path / "r.html"
    out.write_text("mine", encoding="utf-8")
    assert main(["report", "-o", str(out)]) == 2
    assert out.read_text(encoding="utf-8") == "mine"
    assert "--force" in capsys.readouterr().err


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (apt-get install -y chromium)")
def test_report_opens_in_headless_chromium(report, tmp_path):
    from PIL import Image
    shot = tmp_path / "shot.png"
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
           "--disable-component-update", "--disable-sync", "--no-first-run", f"--user-data-dir={tmp_path / 'profile'}",
           "--enable-logging=stderr", "--v=0", f"--screenshot={shot}", "--window-size=1200,2000",
           report.as_uri()]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    console = [line for line in run.stderr.splitlines() if "CONSOLE" in line or "Uncaught" in line]
    assert not console, console
    with Image.open(shot) as im:
        pixels = np.asarray(im.convert("L"), dtype=float)
    assert pixels.shape == (2000, 1200)
    # Not blank: a good share of the page is ink, and it is not one flat colour.
    assert (pixels < 200).mean() > 0.01 and pixels.std() > 20


def test_report_provenance_units_inspection_scope_and_warnings(ev, report):
    from strainwave.design.files import example_path, read_design_file
    import hashlib
    text = report.read_text(encoding="utf-8")
    head = text[:text.index("<h2>")]
    assert hashlib.sha256(example_path().read_bytes()).hexdigest() in head
    assert "strainwave report" in head and "2026-01-02 03:04 UTC" in head and "envelope_phi_step_deg" in head
    # Every value table has a unit column.
    for tab in re.findall(r"<table class='(?!provenance)[^']*'>.*?</table>", text, flags=re.S):
        header = re.search(r"<thead>(.*?)</thead>", tab).group(1)
        if ">check<" in header or ">quantity<" in header or ">figure<" in header or ">input<" in header:
            assert ">unit<" in header, header
    for label in ("dimension over two balls M_d", "dimension between two balls M_i", "axial pitch",
                  "centre distance to the CS", "round trip on the working flank", "tooth thickness on the reference"):
        assert label in text, label
    assert "Scope: what is and is not computed" in text
    # The example's CS root is the FS tip's reach at the major axis: zero root clearance is a warning.
    assert "Root clearance" in text and "no room for errors" in text
    # Print styles: A4, the design's name in the running header, page numbers.
    assert "size: A4" in text and "strainwave design report: paper-90" in text and "counter(pages)" in text


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (apt-get install -y chromium)")
def test_report_prints_to_a4_pages(report, tmp_path):
    pdf = tmp_path / "report.pdf"
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--no-pdf-header-footer",
           f"--user-data-dir={tmp_path / 'profile'}", f"--print-to-pdf={pdf}", report.as_uri()]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    assert run.returncode == 0, run.stderr[-2000:]
    data = pdf.read_bytes()
    boxes = re.findall(rb"/MediaBox\s*\[\s*0 0 ([\d.]+) ([\d.]+)\s*\]", data)
    assert len(boxes) >= 8                                         # many pages, not one long one
    sizes = [sorted((float(w), float(h))) for w, h in boxes]
    assert all(abs(a - 595.3) < 1.5 and abs(b - 841.9) < 1.5 for a, b in sizes)   # A4 in pt
    # The tables on portrait pages, the figures on landscape ones (legible at 0.9 of their size).
    landscape = [float(w) > float(h) for w, h in boxes]
    assert len(FIGURES) <= sum(landscape) < len(landscape)


def test_addendum_contact_on_a_knife_edge_is_a_warning(ev):
    # The paper's drive: E_A outside E_D by 0.573 um, 0.141 um at r + 0.1 % (docs/readings.md: the
    # exact reading buries E_A and the meshing start falls to 7.2 deg). The elliptical cam's 3.2 um
    # moves by 0.4 um: no warning.
    from pathlib import Path
    from strainwave.design.files import load_design

    def flagged(e):
        return [w for w in e.warnings if "addendum's contact hangs" in w]
    (warning,) = flagged(ev)
    assert "0.573 um" in warning and "0.141 um" in warning and "62.60 deg" in warning
    cam = Path(__file__).resolve().parents[1] / "examples" / "paper-90-elliptical-cam.toml"
    assert flagged(evaluate(load_design(cam))) == []


def test_the_reports_warnings_are_the_designs_warnings(tmp_path, capsys):
    """The report's "warnings that matter" (knife-edge passes, zero root clearance, fragile addendum
    contact) were computed by the report alone: the summary and the JSON of the same design had none."""
    from pathlib import Path
    from strainwave.cli.main import main
    path = Path(__file__).resolve().parents[1] / "examples" / "paper-90-common-tangent.toml"
    assert main(["design", str(path), "--json", str(tmp_path / "d.json")]) == 0
    summary = capsys.readouterr().out
    warnings = json.loads((tmp_path / "d.json").read_text())["warnings"]
    (root,) = [w for w in warnings if w.startswith("Root clearance")]
    assert "0.000 um" in root and root in summary
    assert main(["report", str(path), "-o", str(tmp_path / "r.html")]) == 0
    page = (tmp_path / "r.html").read_text()
    assert page.count("<div class='warn'>") == len(warnings) and html.escape(root) in page
    assert "the flexspline (FS) tooth is given directly, not cut by a rack" in page
