"""The bad-input corpus (tests/bad_inputs.py): one clear line naming the parameter and the rule,
exit code 2, nothing written, and no work started."""

import tomllib
from pathlib import Path

import pytest
import tomlkit

from bad_inputs import CLI_CASES, DESIGN_CASES, DESIGN_KEYS, GENERIC_BAD, GENERIC_GOOD
from strainwave.api import load
from strainwave.cli.main import main
from strainwave.errors import DesignError

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper-90.toml"


def _base() -> dict:
    data = tomllib.loads(EXAMPLE.read_text())
    data["analysis"] = {}
    return data


def _changed(changes: dict) -> dict:
    data = _base()
    for key, value in changes.items():
        section, _, name = key.rpartition(".")
        table = data.setdefault(section, {}) if section else data
        if value is None:
            table.pop(name, None)
        else:
            table[name] = value
    return data


def _parser_keys() -> set[str]:
    """Every key the design-file parser takes, from its key tables and its section dataclasses."""
    from dataclasses import fields, is_dataclass

    from strainwave.design import asbuilt_files, files
    keys = {"name"}
    for module in (files, asbuilt_files):
        for table in vars(module).values():
            if isinstance(table, dict) and table and all(v in (int, float, str) for v in table.values()):
                keys |= set(table)
    for cls in vars(asbuilt_files).values():
        if is_dataclass(cls) and isinstance(cls, type) and cls.__module__ == asbuilt_files.__name__:
            keys |= {f.name + "_deg" if f.name.endswith("_phase") else f.name for f in fields(cls)}
    return keys


def test_every_key_is_in_the_corpus():
    corpus = {key.rpartition(".")[2] for key in DESIGN_KEYS}
    missing = _parser_keys() - corpus
    assert not missing, f"add these design-file keys to tests/bad_inputs.py DESIGN_KEYS: {sorted(missing)}"
    load(_changed(DESIGN_KEYS))            # the corpus's good values are good


@pytest.mark.parametrize("key", sorted(DESIGN_KEYS))
def test_every_key_refuses_its_generic_bad_values(key):
    kind = type(DESIGN_KEYS[key])
    for value, wrong_type in GENERIC_BAD[kind]:
        if (key, repr(value)) in GENERIC_GOOD:
            continue
        with pytest.raises(DesignError) as err:
            load(_changed({**DESIGN_KEYS, key: value}))
        if wrong_type:
            assert err.value.key == key, (key, value, str(err.value))


@pytest.mark.parametrize("changes, key, word", [c[1:] for c in DESIGN_CASES], ids=[c[0] for c in DESIGN_CASES])
def test_design_cases(changes, key, word):
    with pytest.raises(DesignError) as err:
        load(_changed(changes))
    assert err.value.key == key and word.lower() in str(err.value).lower(), str(err.value)


@pytest.mark.parametrize("changes, key, word", [c[1:] for c in DESIGN_CASES[:4]], ids=[c[0] for c in DESIGN_CASES[:4]])
def test_design_cases_from_the_command_line(tmp_path, capsys, monkeypatch, changes, key, word):
    path = tmp_path / "bad.toml"
    path.write_text(tomlkit.dumps(_changed(changes)))
    _no_work(monkeypatch)
    assert main(["design", str(path), "--json", str(tmp_path / "out.json")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and key in err and "Traceback" not in err
    assert not (tmp_path / "out.json").exists()


def _no_work(monkeypatch):
    """Make any evaluation or optimisation fail the test: the refusal must come first."""
    def refuse(*args, **kwargs):
        raise AssertionError("work started before the input was checked")
    import strainwave.design.optimise as optimise
    import strainwave.design.pipeline as pipeline
    monkeypatch.setattr(pipeline, "evaluate", refuse)
    monkeypatch.setattr(optimise, "optimise_global", refuse)
    monkeypatch.setattr(optimise, "paper_loop", refuse)


@pytest.mark.parametrize("argv, word", [c[1:] for c in CLI_CASES], ids=[c[0] for c in CLI_CASES])
def test_cli_cases(tmp_path, capsys, monkeypatch, argv, word):
    mine = tmp_path / "mine.toml"
    mine.write_text(EXAMPLE.read_text())
    before = sorted(p.name for p in tmp_path.iterdir())
    _no_work(monkeypatch)
    argv = [a.format(ex=EXAMPLE, tmp=tmp_path) for a in argv]
    try:
        code = main(argv)
    except SystemExit as exc:          # argparse refuses an option's value itself
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert word.lower() in err.lower(), err
    assert sorted(p.name for p in tmp_path.iterdir()) == before and mine.read_text() == EXAMPLE.read_text()


def test_design_file_with_a_byte_order_mark_is_read(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + EXAMPLE.read_bytes())
    assert load(path).spec == load(EXAMPLE).spec
