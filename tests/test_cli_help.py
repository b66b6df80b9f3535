"""Help text and the optimise report's formatting: every option says what it takes, its default and
unit; choice options say what each choice means; no markup; modules as m_n; lines within 100."""

import re

import pytest

from strainwave.cli.main import build_parser, main
from strainwave.cli.optimise import checks_table, wrapped
from strainwave.text import in_modules
from strainwave.design.optimise.candidates import LINE_WIDTH

MARKUP = re.compile(r"``|:func:|:mod:|:class:|\$|\\\\|\*\*|<[a-z]+>")


def _subcommands():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return sorted(sub.choices.items())


def test_top_level_help_lists_exit_codes_and_version():
    text = build_parser().format_help()
    assert "--version" in text and "exit codes:" in text and not MARKUP.search(text)
    assert max(len(line) for line in text.splitlines()) <= 100
    assert re.search(r"^\s+3\s+optimise found no design", text, re.M)


@pytest.mark.parametrize("name, parser", _subcommands(), ids=[n for n, _ in _subcommands()])
def test_every_option_explains_itself(name, parser):
    for action in parser._actions:
        if action.dest == "help":
            continue
        text = " ".join((action.help or "").split())
        label = "/".join(action.option_strings) or action.dest
        assert text, f"{name} {label}: no help text"
        assert not MARKUP.search(text), f"{name} {label}: markup in {text!r}"
        has_default = action.default not in (None, False, [], ()) or action.option_strings == []
        if has_default and not action.required and action.nargs != 0:
            assert "default" in text, f"{name} {label}: the help does not state the default: {text!r}"
        for choice in action.choices or ():
            assert f"{choice}:" in text, f"{name} {label}: choice {choice!r} is not explained in {text!r}"
    assert not MARKUP.search(parser.format_help())


def test_modules_are_never_a_bare_m():
    assert in_modules("rho_a 1.5072m e_a 0.2075 m, >= 0.2 m = 0.0720 mm, bisect e_a in [0.1, 0.2] m") == \
        "rho_a 1.5072 m_n e_a 0.2075 m_n, >= 0.2 m_n = 0.0720 mm, bisect e_a in [0.1, 0.2] m_n"
    assert in_modules("1.67um, 52.4 um, 0.36 mm, m/s, 3 mm") == "1.67um, 52.4 um, 0.36 mm, m/s, 3 mm"


def test_optimise_tables_fit_the_line_width(example):
    text = checks_table(example, example) + "\n" + wrapped("word " * 80, bullet="- ")
    assert max(len(line) for line in text.splitlines()) <= LINE_WIDTH
    assert not re.search(r"\d m(?![\w/])", text)


def test_the_optimiser_weights_help_gives_the_objectives_defaults(capsys):
    """--weight-* help states each default as a number (it named the class holding it)."""
    with pytest.raises(SystemExit):
        main(["optimise", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "strainwave.design.optimise.Objective" not in text
    assert "(per 100 %), 0 to 1e+06 (default 100)" in text and "1e-05 to 1 (default 0.01)" in text
