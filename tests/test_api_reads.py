"""A design file is read once per design made, and its provenance hashes the bytes that were evaluated.

Before, ``strainwave.load`` read the file three times (its table, the table again to compare, its
bytes to hash), and ``strainwave design --json`` / ``report`` / ``compare`` / ``optimise`` twice (the
design, then the bytes): a file edited between the reads gave a SHA-256 of bytes that were not the
ones evaluated. Here the file changes on disk after every read of it.
"""

import contextlib
import hashlib
import io
import json
from pathlib import Path

import pytest

import strainwave
from strainwave.cli.main import main

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90.toml"
FIRST = EXAMPLE.read_bytes()
EDITED = FIRST.replace(b"module = 0.36 ", b"module = 0.37 ")


def editing_file(monkeypatch, path: Path, versions: list[bytes]) -> list[int]:
    """``path`` holds versions[0]; each read of it leaves the next version on disk (the last stays).
    Returns the list that counts the reads."""
    assert versions[0] != versions[-1]
    path.write_bytes(versions[0])
    real_open = Path.open
    reads = []

    def open_(self, mode="r", *args, **kwargs):
        handle = real_open(self, mode, *args, **kwargs)
        if self == path and "r" in mode:
            content = handle.read()
            handle.close()
            reads.append(1)
            with real_open(path, "wb") as fh:
                fh.write(versions[min(len(reads), len(versions) - 1)])
            return io.BytesIO(content) if "b" in mode else io.StringIO(content)
        return handle

    monkeypatch.setattr(Path, "open", open_)
    return reads


@pytest.mark.parametrize("versions", [[FIRST, EDITED], [FIRST, FIRST, EDITED]],
                         ids=["edited after the first read", "edited after the second read"])
def test_load_reads_once_and_hashes_the_bytes_it_parsed(tmp_path, monkeypatch, versions):
    path = tmp_path / "edited.toml"
    reads = editing_file(monkeypatch, path, versions)
    design = strainwave.load(path)
    assert len(reads) == 1
    assert design.spec.drive.module == 0.36                     # the first version is what is evaluated
    assert design.source.hashed == "file bytes"
    assert design.source.sha256 == hashlib.sha256(FIRST).hexdigest()
    # A design made from it later reads the file once more (versions[1]): the file's bytes where its
    # table is the data, else (the edit found) the data is hashed.
    again = design.with_values({})
    assert len(reads) == 2 and again.source.path == str(path)
    if versions[1] == FIRST:
        assert again.source == design.source
    else:
        assert again.source.hashed == "design-file dict"


def test_design_json_hashes_the_bytes_it_evaluated(tmp_path, monkeypatch):
    path = tmp_path / "edited.toml"
    reads = editing_file(monkeypatch, path, [FIRST, EDITED])
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        assert main(["design", str(path), "--json", "-"]) == 0
    data = json.loads(out.getvalue())
    assert len(reads) == 1
    assert data["drive"]["module"] == 0.36
    assert data["input"] == {"path": str(path), "sha256": hashlib.sha256(FIRST).hexdigest(), "hashed": "file bytes"}


def test_a_read_of_another_file_is_refused(tmp_path):
    from strainwave.design.files import read_design_file
    from strainwave.errors import DesignError
    read = read_design_file(EXAMPLE)
    with pytest.raises(DesignError, match=r"^read: must be a read of path \(.*other\.toml\)"):
        strainwave.api.Design(read.table, tmp_path / "other.toml", read)



def test_the_api_report_records_the_input_as_strainwave_report_does():
    # Before, Result.report_html() left the provenance's input and its SHA-256 empty.
    result = strainwave.evaluate(EXAMPLE, sensitivity=False)
    html = result.report_html()
    assert f"{hashlib.sha256(FIRST).hexdigest()} (file bytes)" in html and str(EXAMPLE) in html


def test_the_dynamic_spline_keeps_the_designs_read(tmp_path):
    path = tmp_path / "pancake.toml"
    raw = (Path(__file__).resolve().parents[1] / "examples" / "paper-90-pancake.toml").read_bytes()
    path.write_bytes(raw)
    design = strainwave.load(path)
    path.write_bytes(raw + b"\n# edited after the load\n")       # the same table, other bytes
    ds = design.dynamic_spline()
    assert ds.source == design.source and ds.source.sha256 == hashlib.sha256(raw).hexdigest()
