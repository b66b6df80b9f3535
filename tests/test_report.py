"""The HTML report: complete, self-contained, and it opens in a headless browser without errors.

The browser test needs Debian's ``chromium`` (``apt-get install -y chromium``) and is skipped, saying
so, where it is not installed.
"""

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
    path.write_text(report_html(ev), encoding="utf-8")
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
