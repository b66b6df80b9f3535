"""Dump every figure and check of evaluate() for a fixed set of designs, or compare against a dump.

The designs: every examples/*.toml and the regression designs of tests/test_designs.py. A speed change
must not move any figure: ``compare`` reports the largest difference of every numeric leaf, in mm or
deg by its key's unit suffix, and fails above 1e-9 mm / 1e-7 deg (or exact for everything else).

The angles of the clearance extremes are "an angle at which the extreme is reached" (docs/figures.md):
where the clearance is flat to within CLEARANCE_TOLERANCE_MM of its extreme over a range of phi, any
angle of it is correct. Such an angle (and the FS part and radius read at it) that moved is verified
by value: the exact tooth clearance at the new angle (meshing.contact.tooth_outline_clearance) must be
within CLEARANCE_TOLERANCE_MM of the extreme reported now, and the part and radius those of the
clearance at the new angle; the extremes' values themselves are compared as every other leaf.

    .venv/bin/python benchmarks/figures_snapshot.py dump before.json
    .venv/bin/python benchmarks/figures_snapshot.py compare before.json
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))


def designs():
    from strainwave.design.files import load_design
    from test_designs import cases
    out = {p.stem: load_design(p) for p in sorted((ROOT / "examples").glob("*.toml"))}
    out.update({f"regression:{k}": v for k, v in cases().items()})
    return out


#: Angle keys verified by value when they move: key -> the extreme's value key.
VALUE_VERIFIED = {"min_clearance_phi_deg": "min_clearance_mm",
                  "max_clearance_in_meshing_zone_phi_deg": "max_clearance_in_meshing_zone_mm"}
#: Keys read at the smallest clearance's angle: they follow it when it moves.
AT_MIN_ANGLE = ("min_clearance_part", "min_clearance_radius_mm")
CLEARANCE_TOLERANCE_MM = 1e-9


def snapshot(evaluations: dict | None = None) -> dict:
    """Every design's figures, checks, warnings and composition; ``evaluations`` collects the evaluations."""
    from strainwave.design.pipeline import evaluate
    from strainwave.design.results import jsonable
    out = {}
    for name, design in designs().items():
        try:
            ev = evaluate(design)
        except Exception as exc:              # a design that cannot be built is a figure too
            out[name] = {"error": f"{type(exc).__name__}: {exc}"}
            continue
        if evaluations is not None:
            evaluations[name] = ev
        out[name] = jsonable({"figures": ev.figures, "checks": [c.as_dict() for c in ev.checks],
                              "warnings": ev.warnings, "composition": ev.composition})
    return out


def _walk(a, b, path, diffs):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                diffs.append((path + "/" + k, "missing on one side", math.inf))
            else:
                _walk(a[k], b[k], path + "/" + str(k), diffs)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            diffs.append((path, f"length {len(a)} vs {len(b)}", math.inf))
        else:
            for i, (x, y) in enumerate(zip(a, b)):
                _walk(x, y, f"{path}[{i}]", diffs)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        d = abs(a - b)
        if d > 0:
            diffs.append((path, f"{a!r} vs {b!r}", d))
    elif a != b:
        diffs.append((path, f"{a!r} vs {b!r}", math.inf))


def _limit(path: str) -> float:
    key = path.split("/")[-1].split("[")[0]
    if "deg" in key or "deg" in path:
        return 1e-7
    return 1e-9


def verify_angles(ev) -> dict:
    """For each value-verified angle key of ``ev``: None if the exact clearance at the reported angle is
    within CLEARANCE_TOLERANCE_MM of the reported extreme (and, for the smallest, the part and radius are
    those at that angle), else why not."""
    import numpy as np
    from strainwave.meshing.contact import clearance, tooth_outline_clearance
    f, half = ev.figures, math.pi / ev.design.drive.circular_spline_teeth
    out = {}
    for key, value_key in VALUE_VERIFIED.items():
        if not isinstance(f.get(key), float) or not math.isfinite(f[key]):
            continue
        phi = math.radians(f[key])
        at = float(tooth_outline_clearance(ev.samples, ev.motion, ev.wall, ev.cs_tip_theta, half, [phi])[0])
        why = None
        if not abs(at - f[value_key]) <= CLEARANCE_TOLERANCE_MM:
            why = f"clearance {at!r} mm at {f[key]!r} deg is not within {CLEARANCE_TOLERANCE_MM} mm of {f[value_key]!r}"
        elif key == "min_clearance_phi_deg":
            c = clearance(ev.samples, ev.motion, ev.wall, np.array([phi, -phi]), ev.cs_tip_theta, half)
            side = int(np.argmin(c.clearance))
            if (str(c.part[side]), float(c.radius[side])) != (f["min_clearance_part"], f["min_clearance_radius_mm"]):
                why = f"part/radius at {f[key]!r} deg are {c.part[side]}/{float(c.radius[side])!r}"
        out[key] = why
    return out


def _verified_by_value(bad, evaluations):
    """The failing leaves that value verification clears, with a line each."""
    cleared, lines = set(), []
    for name in sorted({path.split("/")[1] for path, _, _ in bad}):
        keys = {path.split("/")[-1]: path for path, _, _ in bad if path.split("/")[1] == name
                and path.split("/")[-2] == "figures"}
        moved = [k for k in VALUE_VERIFIED if k in keys]
        if not moved or name not in evaluations:
            continue
        verdict = verify_angles(evaluations[name])
        for key in moved:
            why = verdict.get(key)
            follow = [k for k in AT_MIN_ANGLE if k in keys] if key == "min_clearance_phi_deg" else []
            if why is None:
                cleared.update(keys[k] for k in [key] + follow)
            lines.append(f"{'ok  ' if why is None else 'FAIL'} {name}/{key} (with {', '.join(follow) or 'nothing else'}) "
                         f"moved: {'verified by value' if why is None else why}")
    return cleared, lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("action", choices=["dump", "compare"])
    parser.add_argument("file")
    args = parser.parse_args()
    evaluations = {}
    now = snapshot(evaluations)
    if args.action == "dump":
        Path(args.file).write_text(json.dumps(now, indent=1, sort_keys=True))
        print(f"{len(now)} designs written to {args.file}")
        return 0
    before = json.loads(Path(args.file).read_text())
    diffs = []
    _walk(before, now, "", diffs)
    bad = [d for d in diffs if d[2] > _limit(d[0])]
    cleared, lines = _verified_by_value(bad, evaluations)
    for path, what, d in sorted(diffs, key=lambda t: -t[2])[:25]:
        mark = "FAIL" if d > _limit(path) and path not in cleared else ("val " if path in cleared else "ok  ")
        print(f"{mark} {d:.3e}  {path}: {what}"[:240])
    for line in lines:
        print(line)
    failed = [d for d in bad if d[0] not in cleared]
    print(f"{len(now)} designs, {len(diffs)} leaves differ, {len(bad)} beyond 1e-9 mm / 1e-7 deg, "
          f"{len(cleared)} of them angles (and what is read at them) verified by value, {len(failed)} fail")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
