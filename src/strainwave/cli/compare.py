"""``strainwave compare A.toml B.toml ... [-o compare.html] [--json OUT]``: designs side by side
(:mod:`strainwave.outputs.compare`). A pancake drive (``dynamic_spline = true``) gives two columns, its
CS and, next to it, its dynamic spline (design.pancake), as ``design`` prints both. ``--json -`` writes
the JSON to standard output and the table to standard error, as ``design --json -``. Nothing is
overwritten without ``--force``."""

from __future__ import annotations

import sys
from pathlib import Path

from strainwave.cli.common import UsageError, check_writable, json_to_stdout, write_json


def register(subparsers) -> None:
    """Add ``compare`` to the ``strainwave`` parser."""
    p = subparsers.add_parser("compare", help="compare several designs: key figures, checks, profiles, clearance")
    p.add_argument("files", type=Path, nargs="+", help="design files (TOML), two or more")
    p.add_argument("-o", "--output", type=Path, help="write the comparison as a self-contained HTML page")
    p.add_argument("--json", type=Path, metavar="FILE",
                   help="write the table and every design's figures and checks as JSON to FILE; '-' writes "
                        "it to standard output and the table to standard error")
    p.add_argument("--markdown", action="store_true", help="print the table as Markdown instead of text")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(func=_cmd_compare)


def _cmd_compare(args) -> int:
    from strainwave.design.files import design_from_file, read_design_file
    from strainwave.design.pipeline import evaluate
    from strainwave.design.results import file_source
    from strainwave.outputs import compare as C
    if len(args.files) < 2:
        raise UsageError("compare needs at least two design files")
    to_stdout = json_to_stdout(args.json)
    for path in (args.output, None if to_stdout else args.json):
        if path is not None:
            check_writable(path, args.force)
    reads = [read_design_file(f) for f in args.files]     # one read each: what is evaluated is what is hashed
    designs = [design_from_file(read) for read in reads]  # every file is checked before any work
    evs, sources = [], []
    for read, d in zip(reads, designs):
        for spline in _mating_splines(d):
            print(f"strainwave: evaluating {spline.name} ...", file=sys.stderr, flush=True)
            evs.append(evaluate(spline))
            sources.append(file_source(read))
    # With --json - the JSON is standard output's only content; the table goes to stderr.
    stream = sys.stderr if to_stdout else sys.stdout
    print(C.markdown_table(evs) if args.markdown else C.text_table(evs), file=stream)
    if args.json is not None:
        data = C.compare_dict(evs, sources, args.command_line)
        if write_json(data, args.json):
            print(f"wrote {args.json}")
    if args.output is not None:
        args.output.write_text(C.compare_html(evs), encoding="utf-8")
        print(f"wrote {args.output}", file=stream)
    return 0


def _mating_splines(design) -> tuple:
    """The designs compare shows for one file: the design (its CS) and, for a pancake drive, the
    design seen from its dynamic spline."""
    if not design.drive.dynamic_spline:
        return (design,)
    from strainwave.design.pancake import dynamic_spline_design
    return design, dynamic_spline_design(design)
