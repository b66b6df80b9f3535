"""Helpers every command shares: the design-file argument, option types and number formatting."""

from __future__ import annotations

import argparse
from pathlib import Path

from strainwave.errors import UsageError  # noqa: F401  (re-exported for the command modules)
from strainwave.outputs.paths import check_folder_writable, check_writable  # noqa: F401


def int_in(low: int, high: int, why: str = ""):
    """argparse type: an integer in [low, high]; ``why`` says why the bound is there."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must lie between {low} and {high}, got {value}"
                                             + (f" ({why})" if why else ""))
        return value
    parse.__name__ = "integer"
    return parse


def float_in(low: float, high: float, why: str = "", low_open: bool = False):
    """argparse type: a finite number in [low, high] (``(low, high]`` with ``low_open``)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        inside = (low < value if low_open else low <= value) and value <= high
        if not inside:     # NaN fails every comparison, so it lands here too
            raise argparse.ArgumentTypeError(
                f"must be a number {'above' if low_open else 'from'} {low:g} {'up ' if low_open else ''}to "
                f"{high:g}, got {text}" + (f" ({why})" if why else ""))
        return value
    parse.__name__ = "number"
    return parse


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (the rule broken) and exit code 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def json_to_stdout(path) -> bool:
    """Whether ``--json PATH`` means standard output ('-'): the JSON is then its only content, and the
    summary and the "wrote" lines go to standard error."""
    return path is not None and str(path) == "-"


def write_json(data: dict, path: Path) -> bool:
    """Write ``data`` (JSON types) to ``path``, or to standard output for '-'; True where a file was
    written (the caller says so)."""
    import json
    import sys
    text = json.dumps(data, indent=2) + "\n"
    if json_to_stdout(path):
        sys.stdout.write(text)
        return False
    path.write_text(text, encoding="utf-8")
    return True


def design_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", nargs="?", type=Path, default=None,
                        help="design file (TOML); default: the paper's example built into strainwave (the same as "
                             "examples/paper-90.toml; its JSON records the installed copy's path)")
    parser.add_argument("--spline", choices=("circular", "dynamic"), default="circular",
                        help="the mating spline to act on; circular: the circular spline (default); dynamic: a "
                             "pancake drive's dynamic spline, Z_D = Z_R")


def design_path(args) -> Path:
    """The design file a command reads: its ``file`` argument, else the shipped example."""
    from strainwave.design.files import example_path
    return args.file if args.file is not None else example_path()


def load_from_args(args):
    """The validated design of the command's ``file`` argument (default: the paper's example); with
    ``--spline dynamic`` the design seen from its dynamic spline (design.pancake)."""
    return load_with_source(args)[0]


def load_with_source(args) -> tuple:
    """:func:`load_from_args`'s design and where it came from (path and SHA-256 of the bytes it was
    parsed from, for the JSON's provenance), both from one read of the file."""
    from strainwave.design.files import design_from_file, read_design_file
    from strainwave.design.results import file_source
    read = read_design_file(design_path(args))
    design = design_from_file(read)
    if getattr(args, "spline", "circular") == "dynamic":
        from strainwave.design.pancake import dynamic_spline_design
        design = dynamic_spline_design(design, "--spline")
    return design, file_source(read)


def _fmt(value) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if value != value:
            return "n/a"
        return f"{value:.6g}"
    return str(value)
