"""``strainwave suggest`` (a starting design from the drive data) and ``strainwave optimise`` (the
paper's loop or the global optimiser). Neither overwrites a file without ``--force``."""

from __future__ import annotations

from pathlib import Path

from strainwave.cli.common import UsageError, _fmt, check_writable
from strainwave.design.files import load_design


def register(subparsers) -> None:
    """Add ``suggest`` and ``optimise`` to the ``strainwave`` parser."""
    p = subparsers.add_parser("suggest", help="write a starting design file from the drive data (paper's rules)")
    p.add_argument("--flexspline-teeth", type=int, required=True, help="Z_R")
    p.add_argument("--circular-spline-teeth", type=int, required=True, help="Z_G")
    p.add_argument("--module", type=float, required=True, help="m (mm)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--neutral-radius", type=float, help="r, the undeformed FS neutral curve (mm)")
    g.add_argument("--rim-thickness", type=float, help="FS rim thickness s under the teeth (mm): r = r2 - h_a - s/2")
    p.add_argument("--max-radial-deformation", type=float, help="w_0 (mm); default m (Z_G - Z_R)/2")
    p.add_argument("--working-depth", type=float, help="h_n (mm); default 1.6 m")
    p.add_argument("--wave-generator", choices=("four-force", "two-roller", "cosine", "elliptical-cam"),
                   default="four-force", help="wave generator (elliptical-cam: the neutral curve is the ellipse, offset 0; "
                   "edit the file for an offset, a Fourier or a measured one)")
    p.add_argument("--beta-deg", type=float, help="four-force ring angle beta (deg); default 25")
    p.add_argument("--name", help="design name; default suggest-ZR-ZG-mM")
    p.add_argument("-o", "--output", type=Path, required=True, help="design file to write")
    p.add_argument("--force", action="store_true", help="overwrite the output")
    p.set_defaults(func=_cmd_suggest)

    p = subparsers.add_parser("optimise", help="optimise the rack of a design file (paper loop or global)")
    p.add_argument("file", type=Path, help="design file to start from")
    p.add_argument("-o", "--output", type=Path, required=True, help="optimised design file to write")
    p.add_argument("--method", choices=("global", "paper"), default="global")
    p.add_argument("--seed", type=int, default=0, help="random seed of the global method (default 0)")
    p.add_argument("--max-evaluations", type=int, default=2000, help="evaluation budget of the global method")
    p.add_argument("--box", choices=("auto", "recommended", "wide"), default="auto",
                   help="parameter box of the global method: the paper's ranges, a wide one, or "
                        "the paper's then the wide one if nothing passes (default)")
    p.add_argument("--robust", action="store_true", help="prefer the design whose perturbations fare best")
    for name, default, what in (("contact", 1.0, "contact measure"), ("area", 1000.0, "meshing area"),
                                ("clearance", 0.05, "largest clearance while meshing (per 0.01 m)"),
                                ("gap", 0.01, "E_A/E_D gap (per 0.01 m)")):
        p.add_argument(f"--weight-{name}", type=float, default=default, help=f"objective weight of the {what}")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.add_argument("--force", action="store_true", help="overwrite the output")
    p.set_defaults(func=_cmd_optimise)


def _cmd_suggest(args) -> int:
    from strainwave.design.suggest import suggest_design, write_design
    check_writable(args.output, args.force)
    s = suggest_design(args.flexspline_teeth, args.circular_spline_teeth, args.module,
                       neutral_radius=args.neutral_radius, rim_thickness=args.rim_thickness,
                       max_radial_deformation=args.max_radial_deformation, working_depth=args.working_depth,
                       wave_generator=args.wave_generator, beta_deg=args.beta_deg, name=args.name)
    write_design(s.design, args.output, s.comments,
                 header=("Starting design by the paper's selection rules (strainwave suggest).",
                         "Lengths in mm, angles in degrees; each comment says where the value came from."))
    print(f"wrote {args.output}")
    return 0


def checks_table(before, after) -> str:
    """The checks of two evaluations side by side."""
    lines = [f"  {'check':22s} {'before':>14s} {'':4s} {'after':>14s} {'':4s}  limit"]
    for b, a in zip(before.checks, after.checks):
        lines.append(f"  {b.name:22s} {_fmt(b.value):>14s} {'ok' if b.passed else 'FAIL':4s} "
                     f"{_fmt(a.value):>14s} {'ok' if a.passed else 'FAIL':4s}  {a.limit}")
    for key, label in (("meshing_area_percent", "meshing area %"), ("contact_percent", "contact %"),
                       ("max_clearance_in_meshing_zone_mm", "max clearance mm")):
        lines.append(f"  {label:22s} {_fmt(float(before.figures[key])):>14s} {'':4s} {_fmt(float(after.figures[key])):>14s}")
    return "\n".join(lines)


def _cmd_optimise(args) -> int:
    from strainwave.design.optimise import Objective, Settings, describe, optimise_global, paper_loop
    from strainwave.design.pipeline import evaluate
    from strainwave.design.suggest import write_design
    if args.output.resolve() == args.file.resolve() and not args.force:
        raise UsageError(f"{args.output} is the input; pass --force to overwrite it")
    check_writable(args.output, args.force)
    if args.max_evaluations < 20:
        raise UsageError("--max-evaluations must be at least 20")
    design = load_design(args.file)
    if args.method == "paper":
        result = paper_loop(design, progress=not args.quiet)
        print(f"paper loop: {len(result.steps)} iterations")
        for s in result.steps:
            print(f"  {s.iteration:3d} [{s.stage}] {describe(s.outcome)} -> {s.action}")
    else:
        settings = Settings(seed=args.seed, max_evaluations=args.max_evaluations, box=args.box, robust=args.robust,
                            objective=Objective(args.weight_contact, args.weight_area, args.weight_clearance,
                                                args.weight_gap), progress=not args.quiet)
        result = optimise_global(design, settings)
        print(f"global: {result.evaluations} evaluations in {result.seconds:.1f} s (seed {args.seed})")
        for note in result.notes:
            print(f"  note: {note}")
    before = evaluate(design, sensitivity=False)
    after = result.confirmed
    print("\nChecks (default accuracy)")
    print(checks_table(before, after))
    if result.margins:
        print("\nMargins of the optimised design (each free parameter moved a little)")
        for label, o in result.margins:
            print(f"  {label:18s} {describe(o).split(' | ', 1)[1]}")
    warnings = [w for w in after.warnings if "recommended" in w or "outside" in w]
    if warnings:
        print("\nRecommendations of the paper the result breaks")
        for w in warnings:
            print(f"  - {w}")
    header = (f"Optimised by strainwave optimise --method {args.method} from {args.file.name}"
              + (f" (seed {args.seed}, {result.evaluations} evaluations)" if args.method == "global" else "") + ".",
              "all checks pass" if after.passed else
              "NOT all checks pass: " + ", ".join(c.name for c in after.checks if not c.passed))
    write_design(result.best.design, args.output, header=header)
    print(f"\nwrote {args.output}")
    return 0 if after.passed else 1
