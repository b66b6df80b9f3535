"""Helpers every command shares: the design-file argument, option types and number formatting."""

from __future__ import annotations

import argparse
from pathlib import Path

from strainwave.design.files import example_path, load_design
from strainwave.errors import UsageError  # noqa: F401  (re-exported for the command modules)
from strainwave.outputs.paths import check_writable  # noqa: F401


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def design_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", nargs="?", type=Path, default=None,
                        help="design file (TOML); default: the paper's example, examples/paper-90.toml")
    parser.add_argument("--spline", choices=("circular", "dynamic"), default="circular",
                        help="the mating spline: the circular spline (default) or a pancake drive's dynamic "
                             "spline, Z_D = Z_R")


def load_from_args(args):
    design = load_design(args.file if args.file is not None else example_path())
    if getattr(args, "spline", "circular") == "dynamic":
        from strainwave.design.pancake import dynamic_spline_design
        design = dynamic_spline_design(design)
    return design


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
