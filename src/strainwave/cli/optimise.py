"""``strainwave suggest`` (a starting design from the drive data) and ``strainwave optimise`` (the
paper's loop or the global optimiser). Neither overwrites a file without ``--force``."""

from __future__ import annotations

import textwrap

from pathlib import Path

from strainwave.cli.common import UsageError, _fmt, check_writable, float_in, int_in
from strainwave.design import limits
from strainwave.design.objective_weights import DEFAULT_WEIGHTS
from strainwave.errors import EXIT_NO_PASSING_DESIGN, EXIT_OK, DesignError
from strainwave.text import in_modules


#: Bounds of the optimiser's options: NumPy seeds are 32-bit here (SciPy's differential evolution
#: takes them as they are), and a budget past MAX_EVALUATIONS runs for hours.
MAX_SEED = 2 ** 32 - 1
MIN_EVALUATIONS, MAX_EVALUATIONS = 20, 100_000
MAX_WEIGHT = 1e6
#: A length option of suggest (mm): positive and finite; the design file's bounds then apply.
LENGTH = float_in(0.0, 1e6, low_open=True)


def register(subparsers) -> None:
    """Add ``suggest`` and ``optimise`` to the ``strainwave`` parser."""
    p = subparsers.add_parser("suggest", help="write a starting design file from the drive data (paper's rules)")
    p.add_argument("--flexspline-teeth", type=int_in(1, limits.MAX_TEETH), required=True, metavar="Z_R",
                   help=f"FS teeth Z_R, 1 to {limits.MAX_TEETH}")
    p.add_argument("--circular-spline-teeth", type=int_in(1, limits.MAX_TEETH), required=True, metavar="Z_G",
                   help=f"CS teeth Z_G, 1 to {limits.MAX_TEETH} (Z_G - Z_R even and positive, usually 2)")
    p.add_argument("--module", type=float_in(0, limits.MAX_MODULE_MM, low_open=True), required=True, metavar="MM",
                   help=f"module m (mm), up to {limits.MAX_MODULE_MM:g}")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--neutral-radius", type=LENGTH, metavar="MM",
                   help="r, the undeformed FS neutral curve (mm); or give --rim-thickness")
    g.add_argument("--rim-thickness", type=LENGTH, metavar="MM",
                   help="FS rim thickness s under the teeth (mm): r = r2 - h_a - s/2")
    p.add_argument("--max-radial-deformation", type=LENGTH, metavar="MM",
                   help="w_0 (mm) (default m (Z_G - Z_R)/2)")
    p.add_argument("--working-depth", type=LENGTH, metavar="MM", help="h_n (mm) (default 1.6 modules)")
    p.add_argument("--wave-generator", choices=("four-force", "two-roller", "cosine", "elliptical-cam"),
                   default="four-force",
                   help="four-force: the ring of Eq. 2-3 pushed by four forces at +-beta; two-roller: the ring on "
                        "two rollers (beta = 0); cosine: a cam giving w = w_0 cos 2 phi; elliptical-cam: the "
                        "neutral curve is the inextensible ellipse (offset 0; edit the file for an offset, a "
                        "Fourier or a measured curve) (default four-force)")
    p.add_argument("--beta-deg", type=float_in(0, 90, low_open=True), metavar="DEG",
                   help="four-force ring angle beta (deg), up to about 40.8 (default 25)")
    p.add_argument("--name", help="design name (default suggest-ZR-ZG-mM)")
    p.add_argument("-o", "--output", type=Path, required=True, metavar="FILE", help="design file (TOML) to write")
    p.add_argument("--force", action="store_true", help="overwrite the output (default: refuse)")
    p.set_defaults(func=_cmd_suggest)

    p = subparsers.add_parser("optimise", help="optimise the rack of a design file (paper loop or global)")
    p.add_argument("file", type=Path, help="design file (TOML) to start from")
    p.add_argument("-o", "--output", type=Path, required=True, metavar="FILE",
                   help="optimised design file to write (its folder must exist)")
    p.add_argument("--method", choices=("global", "paper"), default="global",
                   help="paper: the paper's loop (Fig. 2), step by step; global: that loop, then a seeded "
                        "differential evolution with every check as a constraint and a search along the "
                        "passing band (default global)")
    p.add_argument("--seed", type=int_in(0, MAX_SEED), default=0, metavar="N",
                   help=f"random seed of the global method, 0 to {MAX_SEED} (default 0)")
    p.add_argument("--max-evaluations", type=int_in(MIN_EVALUATIONS, MAX_EVALUATIONS), default=2000, metavar="N",
                   help=f"design evaluations the command makes at most, a hard cap: the start design's, the "
                        "searches' (paper loop included), the checks at the default accuracy, the "
                        f"robustness moves and margins, {MIN_EVALUATIONS} to {MAX_EVALUATIONS} (default 2000)")
    p.add_argument("--box", choices=("auto", "recommended", "wide"), default="auto",
                   help="parameter box of the global method: recommended: the paper's ranges; wide: a wider "
                        "one; auto: the paper's, then the wide one if nothing passes (default auto)")
    p.add_argument("--robust", action="store_true",
                   help="prefer the passing design whose perturbed neighbours fare best (default: the best score)")
    for name, what in (("area", "smooth meshing area, conjugate contact without the tip corner (per 100 %%)"),
                       ("contact", "conjugate contact share of the quarter wave (per 100 %%)"),
                       ("near_contact", "near-contact share (per 100 %%)"),
                       ("clearance", "largest clearance while meshing (per 0.01 m_n)"),
                       ("gap", "E_A (with the tip corner) outside E_D (per 0.01 m_n)")):
        p.add_argument(f"--weight-{name.replace('_', '-')}", type=float_in(0.0, MAX_WEIGHT), default=None,
                       metavar="W", help=f"objective weight of the {what}, 0 to {MAX_WEIGHT:g} "
                                         f"(default {DEFAULT_WEIGHTS[name]:g})")
    p.add_argument("--tolerance-length", type=float_in(1e-6, 0.1), default=1e-3, metavar="MM",
                   help="manufacturing tolerance on rack lengths (mm) the result must pass under, 1e-06 to 0.1 "
                        "(default 0.001)")
    p.add_argument("--tolerance-angle", type=float_in(1e-5, 1.0), default=0.01, metavar="DEG",
                   help="manufacturing tolerance on a_0 (deg) the result must pass under, 1e-05 to 1 (default 0.01)")
    p.add_argument("--no-robustness", action="store_true",
                   help="do not require passing under the manufacturing tolerances (default: required)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.add_argument("--force", action="store_true", help="overwrite the output (default: refuse)")
    p.set_defaults(func=_cmd_optimise)


#: The design-file key each suggest option sets, for messages that name what the user typed.
SUGGEST_OPTIONS = {"drive.flexspline_teeth": "--flexspline-teeth", "drive.circular_spline_teeth": "--circular-spline-teeth",
                   "drive.module": "--module", "drive.neutral_radius": "--neutral-radius or --rim-thickness",
                   "drive.rim_thickness": "--rim-thickness", "drive.max_radial_deformation": "--max-radial-deformation",
                   "drive.working_depth": "--working-depth", "wave_generator.beta_deg": "--beta-deg"}


def _cmd_suggest(args) -> int:
    from strainwave.design.pipeline import evaluate
    from strainwave.design.suggest import suggest_design, write_design
    check_writable(args.output, args.force)
    try:
        s = suggest_design(args.flexspline_teeth, args.circular_spline_teeth, args.module,
                           neutral_radius=args.neutral_radius, rim_thickness=args.rim_thickness,
                           max_radial_deformation=args.max_radial_deformation, working_depth=args.working_depth,
                           wave_generator=args.wave_generator, beta_deg=args.beta_deg, name=args.name)
        # Written only if it can be built: a starting design may fail checks, not the pipeline.
        evaluate(s.design, sensitivity=False)
    except DesignError as e:
        option = SUGGEST_OPTIONS.get(e.key)
        raise DesignError(f"{option} ({e.key})" if option else e.key, e.rule) from None
    write_design(s.design, args.output, s.comments,
                 header=("Starting design by the paper's selection rules (strainwave suggest).",
                         "Lengths in mm, angles in degrees; each comment says where the value came from."))
    print(f"wrote {args.output}")
    return 0



def wrapped(text: str, indent: str = "  ", bullet: str = "", hang: int = 0) -> str:
    """``text`` in lines of at most LINE_WIDTH characters, indented, the first after ``bullet``, the
    others ``hang`` spaces further in."""
    from strainwave.design.optimise.candidates import LINE_WIDTH
    return textwrap.fill(in_modules(text), LINE_WIDTH, initial_indent=indent + bullet,
                         subsequent_indent=indent + " " * (len(bullet) + hang), break_on_hyphens=False)


def checks_table(before, after) -> str:
    """The checks of two evaluations side by side (limits in modules written as m_n)."""
    from strainwave.design.optimise.candidates import LINE_WIDTH
    lines = [f"  {'check':22s} {'before':>13s} {'':4s} {'after':>13s} {'':4s} limit"]
    ok = {"pass": "ok", "FAIL": "FAIL", "n/a": "n/a"}
    for b, a in zip(before.checks, after.checks):
        head = (f"  {b.name:22s} {_fmt(b.value):>13s} {ok[b.verdict]:4s} "
                f"{_fmt(a.value):>13s} {ok[a.verdict]:4s} ")
        # The limit's words wrapped in their column, not cut off at the line width.
        rule = textwrap.wrap(in_modules(str(a.rule)), max(20, LINE_WIDTH - len(head)), break_on_hyphens=False)
        lines += [head + (rule[0] if rule else "")] + [" " * len(head) + more for more in rule[1:]]
    for key, label in (("meshing_area_percent", "meshing area %"), ("contact_percent", "contact %"),
                       ("max_clearance_in_meshing_zone_mm", "max clearance mm")):
        lines.append(f"  {label:22s} {_fmt(float(before.figures[key])):>13s} {'':4s} "
                     f"{_fmt(float(after.figures[key])):>13s}")
    return "\n".join(line[:LINE_WIDTH] if len(line) > LINE_WIDTH else line for line in lines)


def robustness_table(rob) -> str:
    """Each free parameter moved alone by +-its manufacturing tolerance: passes, margin, what fails."""
    from strainwave.design.optimise.candidates import LINE_WIDTH
    from strainwave.design.optimise.robustness import display_unit
    lines = ["Robustness (default accuracy): each free tooth parameter moved alone",
             f"  {'move':10s} {'tolerance':>10s} {'passes':>6s} {'margin':>10s}  fails beyond the margin"]
    for mg in rob.margins:
        unit, scale = display_unit(mg.unit)
        beyond = mg.failing or ("(none within reach)" if mg.complete else "(budget spent: a lower bound)")
        # A margin of 0 is "below the smallest move tried", which failed: say so, not "0".
        below = mg.margin == 0 and 0 < mg.smallest_failing < mg.tolerance
        margin = f"< {mg.smallest_failing * scale:.3g}" if below else f"{mg.margin * scale:.3g}"
        lines.append(f"  {mg.symbol + (' +' if mg.sign > 0 else ' -'):10s} {mg.tolerance * scale:8.3g} {unit:3s}"
                     f"{'yes' if mg.passes_at_tolerance else 'NO':>4s} {margin:>8s} {unit:3s}  {beyond}")
    lines.append(wrapped(rob.summary()))
    return "\n".join(line[:LINE_WIDTH] for line in lines[:-1]) + "\n" + lines[-1]


def codes_legend() -> str:
    """What the failure codes of the progress lines and of the paper loop's steps mean."""
    from strainwave.design.optimise import CHECK_CODES
    return wrapped("failure codes: " + ", ".join(f"{code} = {name}" for name, code in CHECK_CODES.items())
                   + "; \"all pass\": none fails")


def _cmd_optimise(args) -> int:
    from strainwave.design.budget import Budget
    from strainwave.design.optimise import Objective, Settings, describe, optimise_global, paper_loop
    from strainwave.design.pipeline import evaluate
    from strainwave.design.suggest import write_design
    if args.output.resolve() == args.file.resolve() and not args.force:
        raise UsageError(f"{args.output} is the input; pass --force to overwrite it")
    check_writable(args.output, args.force)
    from strainwave.design.files import design_from_file, read_design_file
    read = read_design_file(args.file)       # one read: the design optimised is the one hashed below
    design = design_from_file(read)
    if design.tooth.type != "double-circular-arc" and args.method == "paper":
        raise UsageError(f"--method paper works on the double-circular-arc rack; {design.tooth.type} is "
                         "optimised over its own free parameters (leave --method out)")
    # One budget for the whole command; its count is the one the progress lines and the report show.
    budget = Budget(args.max_evaluations)
    budget.spend()
    before = evaluate(design, sensitivity=False)
    weights = {k: getattr(args, f"weight_{k}") for k in ("area", "contact", "near_contact", "clearance", "gap")}
    objective = Objective(**{k: v for k, v in weights.items() if v is not None})
    if design.tooth.type != "double-circular-arc":
        from strainwave.design.family_optimise import optimise_family
        from strainwave.design.optimise.robustness import Tolerances
        result = optimise_family(design, args.seed, args.max_evaluations, objective, progress=not args.quiet,
                                 budget=budget, tolerances=Tolerances(args.tolerance_length, args.tolerance_angle))
        print(f"{design.tooth.type}: {budget.used} evaluations (at most {args.max_evaluations}) in "
              f"{result.seconds:.1f} s (seed {args.seed})")
        for note in result.notes:
            print(wrapped(note, bullet="note: "))
    elif args.method == "paper":
        result = paper_loop(design, progress=not args.quiet, budget=budget)
        print(f"paper loop: {len(result.steps)} iterations, {budget.used} evaluations "
              f"(at most {args.max_evaluations}, the start's at the default accuracy included)")
        for note in result.notes:
            print(wrapped(note, bullet="note: "))
        for s in result.steps:
            print(wrapped(f"{s.iteration:3d} [{s.stage}] {describe(s.outcome)} -> {s.action}", hang=6))
    else:
        settings = Settings(seed=args.seed, max_evaluations=args.max_evaluations, box=args.box, robust=args.robust,
                            objective=objective, progress=not args.quiet, require_robust=not args.no_robustness,
                            tolerance_length=args.tolerance_length, tolerance_angle_deg=args.tolerance_angle)
        result = optimise_global(design, settings, budget)
        print(f"global: {budget.used} evaluations (at most {args.max_evaluations}) in {result.seconds:.1f} s "
              f"(seed {args.seed})")
        for note in result.notes:
            print(wrapped(note, bullet="note: "))
    after = result.confirmed
    print("\nChecks (default accuracy)")
    print(checks_table(before, after))
    if result.robustness is not None:
        print("\n" + robustness_table(result.robustness))
    # The codes are in the progress lines (describe) and the paper loop's steps; the tables name checks.
    if not args.quiet or (args.method == "paper" and design.tooth.type == "double-circular-arc"):
        print(codes_legend())
    warnings = [w for w in after.warnings if "recommended" in w or "outside" in w]
    if warnings:
        print("\nRecommendations of the paper the result breaks")
        for w in warnings:
            print(wrapped(w, bullet="- "))
    from dataclasses import replace
    from strainwave.design.results import file_source
    source = file_source(read)
    failing = [c.name for c in after.checks if not c.passed]
    verdict = "all checks pass" if not failing else "NOT all checks pass: " + ", ".join(failing)
    header = (f"Optimised by strainwave optimise --method {args.method} from {args.file.name}"
              + (f" (seed {args.seed}, " if args.method == "global" else " (") + f"{budget.used} evaluations).",
              f"Derived from design {design.name!r}: {source.path}, SHA-256 {source.sha256}.",
              verdict + " (at the default accuracy).",
              *(("Robustness: " + result.robustness.summary(),) if result.robustness is not None else ()))
    # A new name, so that the result is never mistaken for the design it came from, and that design
    # recorded in the file (the report's provenance prints it as "derived from").
    origin = (f"{design.name} ({args.file.name}, SHA-256 {source.sha256[:16]}) by strainwave optimise "
              f"--method {args.method}" + (f" --seed {args.seed}" if args.method == "global" else ""))
    write_design(replace(result.best.design, name=f"{design.name}-optimised", origin=origin), args.output, header=header)
    robust = "\n" + wrapped(result.robustness.summary(), indent="") if result.robustness is not None else ""
    print(f"\n{verdict}{robust}\nwrote {args.output}")
    return EXIT_OK if after.passed else EXIT_NO_PASSING_DESIGN
