"""``strainwave plot`` (every figure as PNG and SVG, optionally the meshing animation) and
``strainwave report`` (one self-contained HTML report).

Neither overwrites an existing file without ``--force``; every output path is checked before any
work starts. Progress goes to stderr, results (the paths written) to stdout.
"""

from __future__ import annotations

import sys
from pathlib import Path

from strainwave.cli.common import UsageError, check_writable, design_argument, load_from_args, positive_int


def _progress(message: str) -> None:
    print(f"strainwave: {message}", file=sys.stderr, flush=True)


def _evaluate(args):
    from strainwave.design.pipeline import evaluate
    design = load_from_args(args)
    _progress(f"evaluating {design.name} ...")
    return evaluate(design)


def _cmd_plot(args) -> int:
    from strainwave.outputs.animation import default_suffix, meshing_animation, stderr_progress
    from strainwave.outputs.plots import figures_for
    out = args.out
    if out.exists() and not out.is_dir():
        raise UsageError(f"{out} exists and is not a folder")
    design = load_from_args(args)
    drawn = figures_for(design.rack is not None)
    targets = [out / f"{name}.{ext}" for name, _f in drawn for ext in ("png", "svg")]
    movie = out / f"meshing{default_suffix()}" if args.animate else None
    for path in targets + ([movie] if movie else []):
        check_writable(path, args.force)
    ev = _evaluate(args)
    out.mkdir(parents=True, exist_ok=True)
    for i, (name, function) in enumerate(drawn, 1):
        _progress(f"figure {i}/{len(drawn)}: {name}")
        fig = function(ev)
        for ext in ("png", "svg"):
            path = out / f"{name}.{ext}"
            fig.savefig(path, dpi=args.dpi) if ext == "png" else fig.savefig(path)
            print(f"wrote {path}")
    if movie:
        meshing_animation(ev, movie, frames=args.frames, progress=stderr_progress("strainwave: animation"))
        print(f"wrote {movie}")
    return 0


def _cmd_report(args) -> int:
    from strainwave.outputs.report import report_html
    check_writable(args.output, args.force)
    ev = _evaluate(args)
    text = report_html(ev, progress=lambda i, n, name: _progress(f"figure {i}/{n}: {name}"))
    args.output.write_text(text, encoding="utf-8")
    print(f"wrote {args.output}")
    return 0


def register(subparsers) -> None:
    """Add ``plot`` and ``report`` to the ``strainwave`` parser."""
    from strainwave.outputs.animation import DEFAULT_FRAMES
    p = subparsers.add_parser("plot", help="draw every figure of the design as PNG and SVG")
    design_argument(p)
    p.add_argument("--out", type=Path, required=True, help="folder to write the figures into")
    p.add_argument("--force", action="store_true", help="overwrite existing files")
    p.add_argument("--animate", action="store_true",
                   help="also write the meshing animation over one wave-generator turn (MP4 with ffmpeg, else GIF)")
    p.add_argument("--frames", type=positive_int, default=DEFAULT_FRAMES,
                   help=f"animation frames (default {DEFAULT_FRAMES})")
    p.add_argument("--dpi", type=positive_int, default=150, help="PNG resolution (default 150)")
    p.set_defaults(func=_cmd_plot)
    p = subparsers.add_parser("report", help="write a self-contained HTML design report")
    design_argument(p)
    p.add_argument("-o", "--output", type=Path, default=Path("report.html"),
                   help="HTML file to write (default report.html)")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")
    p.set_defaults(func=_cmd_report)
