"""docs/api.md's worked example runs as written (doctest), in a scratch folder."""

import doctest
from pathlib import Path

DOC = Path(__file__).resolve().parents[1] / "docs" / "api.md"


def test_api_page_example_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = doctest.testfile(str(DOC), module_relative=False, optionflags=doctest.ELLIPSIS, verbose=False)
    assert result.attempted > 20 and result.failed == 0
    assert (tmp_path / "cs.dxf").stat().st_size > 0 and (tmp_path / "fig6.png").stat().st_size > 0
