"""``strainwave plot`` (every figure as PNG and SVG, optionally the meshing animation) and
``strainwave report`` (one self-contained HTML report).

Neither overwrites an existing file without ``--force``; every output path is checked before any
work starts. Progress goes to stderr, results (the paths written) to stdout.
"""

from __future__ import annotations

import sys
from pathlib import Path

from strainwave.cli.common import (UsageError, check_folder_writable, check_writable, design_argument, int_in,
                                   load_from_args, load_with_source)

#: Bounds of --frames and --dpi: finer than a frame per 0.1 deg helps no one, and a figure (up to
#: 13 x 7.5 in) at more than 600 dpi is a PNG of hundreds of megabytes.
MAX_FRAMES = 3600
MIN_DPI, MAX_DPI = 20, 600


def _progress(message: str) -> None:
    print(f"strainwave: {message}", file=sys.stderr, flush=True)


def _evaluate(design):
    from strainwave.design.pipeline import evaluate
    _progress(f"evaluating {design.name} ...")
    return evaluate(design)


def _cmd_plot(args) -> int:
    from strainwave.outputs.animation import DEFAULT_FRAMES, default_suffix, meshing_animation, stderr_progress
    from strainwave.outputs.plots import draw, figures_for
    out = args.out
    if out.exists() and not out.is_dir():
        raise UsageError(f"{out} exists and is not a folder")
    check_folder_writable(out)
    design = load_from_args(args)
    drawn = figures_for(design.rack is not None)
    targets = [out / f"{name}.{ext}" for name, _f in drawn for ext in ("png", "svg")]
    movie = out / f"meshing{default_suffix()}" if args.animate else None
    for path in targets + ([movie] if movie else []):
        check_writable(path, args.force, create_folder=True)
    ev = _evaluate(design)
    out.mkdir(parents=True, exist_ok=True)
    for i, (name, function) in enumerate(drawn, 1):
        _progress(f"figure {i}/{len(drawn)}: {name}")
        fig = draw(name, function, ev)
        for ext in ("png", "svg"):
            path = out / f"{name}.{ext}"
            fig.savefig(path, dpi=args.dpi) if ext == "png" else fig.savefig(path)
            print(f"wrote {path}")
    if movie:
        meshing_animation(ev, movie, frames=args.frames or DEFAULT_FRAMES, dpi=args.dpi,
                          progress=stderr_progress("strainwave: animation"))
        print(f"wrote {movie}")
    return 0


def _cmd_report(args) -> int:
    from strainwave.outputs.report import report_html
    check_writable(args.output, args.force)
    design, source = load_with_source(args)
    ev = _evaluate(design)
    text = report_html(ev, progress=lambda i, n, name: _progress(f"figure {i}/{n}: {name}"),
                       source=source, command=getattr(args, "command_line", None))
    args.output.write_text(text, encoding="utf-8")
    print(f"wrote {args.output}")
    return 0


def register(subparsers) -> None:
    """Add ``plot`` and ``report`` to the ``strainwave`` parser."""
    p = subparsers.add_parser("plot", help="draw every figure of the design as PNG and SVG")
    design_argument(p)
    p.add_argument("--out", type=Path, required=True, metavar="FOLDER",
                   help="folder to write the figures into (created if missing, with its missing parents; an existing ancestor must be writable)")
    p.add_argument("--force", action="store_true", help="overwrite existing files (default: refuse)")
    p.add_argument("--animate", action="store_true",
                   help="also write the meshing animation over one wave-generator turn (MP4 with ffmpeg, "
                        "else GIF)")
    # The default is the animation module's, read when it runs: importing it here would load matplotlib
    # for every command's start-up.
    p.add_argument("--frames", type=int_in(1, MAX_FRAMES, "a frame every 0.1 deg is the finest that helps"),
                   default=None, metavar="N",
                   help=f"animation frames over one turn, 1 to {MAX_FRAMES} (default: 4 deg steps over one "
                        "turn, 90 frames)")
    p.add_argument("--dpi", type=int_in(MIN_DPI, MAX_DPI, "a larger PNG would take gigabytes"), default=150,
                   metavar="N", help=f"PNG resolution in dots per inch, {MIN_DPI} to {MAX_DPI} (default 150); "
                                     "the SVGs are vector drawings")
    p.set_defaults(func=_cmd_plot)
    p = subparsers.add_parser("report", help="write a self-contained HTML design report")
    design_argument(p)
    p.add_argument("-o", "--output", type=Path, default=Path("report.html"), metavar="FILE",
                   help="HTML file to write (default report.html in the current folder)")
    p.add_argument("--force", action="store_true", help="overwrite an existing file (default: refuse)")
    p.set_defaults(func=_cmd_report)
