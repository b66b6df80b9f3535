"""The benchmarks' command lines and their quick mode.

``--smoke`` runs a benchmark on the smallest sizes that still take every code path it has (reading
back its own subprocesses' output, the ratios, the JSON last line), so that tests/test_benchmarks.py
and ``benchmarks/run.py --smoke`` can run them all in seconds; the figures it prints mean nothing.
It only changes defaults: a size given on the command line still wins.
"""

from __future__ import annotations

import argparse


def parser(doc: str) -> argparse.ArgumentParser:
    """A benchmark's parser, described by the first line of its docstring ``doc``."""
    return argparse.ArgumentParser(description=doc.splitlines()[0])


def parse_args(parser: argparse.ArgumentParser, smoke: dict, argv=None) -> argparse.Namespace:
    """``parser``'s arguments, with ``--smoke`` added: it makes ``smoke`` ({dest: value}) the defaults."""
    sizes = " ".join(f"--{dest.replace('_', '-')} {' '.join(map(str, v)) if isinstance(v, list) else v}"
                     for dest, v in smoke.items())
    parser.add_argument("--smoke", action="store_true",
                        help=f"quick check that the benchmark works, with the smallest sizes: {sizes}")
    args = parser.parse_args(argv)
    if args.smoke:
        # Parsed again, so that the flags given replace the quick mode's defaults as they do the usual ones.
        parser.set_defaults(**smoke)
        args = parser.parse_args(argv)
    return args
