"""Dump every figure and check of evaluate() for a fixed set of designs, or compare against a dump.

The designs: every examples/*.toml and the regression designs of tests/test_designs.py. A speed change
must not move any figure: ``compare`` reports the largest difference of every numeric leaf, in mm or
deg by its key's unit suffix, and fails above 1e-9 mm / 1e-7 deg (or exact for everything else).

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


def snapshot() -> dict:
    from strainwave.design.pipeline import evaluate
    from strainwave.design.results import jsonable
    out = {}
    for name, design in designs().items():
        try:
            ev = evaluate(design)
        except Exception as exc:              # a design that cannot be built is a figure too
            out[name] = {"error": f"{type(exc).__name__}: {exc}"}
            continue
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


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("action", choices=["dump", "compare"])
    parser.add_argument("file")
    args = parser.parse_args()
    now = snapshot()
    if args.action == "dump":
        Path(args.file).write_text(json.dumps(now, indent=1, sort_keys=True))
        print(f"{len(now)} designs written to {args.file}")
        return 0
    before = json.loads(Path(args.file).read_text())
    diffs = []
    _walk(before, now, "", diffs)
    bad = [d for d in diffs if d[2] > _limit(d[0])]
    for path, what, d in sorted(diffs, key=lambda t: -t[2])[:25]:
        print(f"{'FAIL' if d > _limit(path) else 'ok  '} {d:.3e}  {path}: {what}"[:240])
    print(f"{len(now)} designs, {len(diffs)} leaves differ, {len(bad)} beyond 1e-9 mm / 1e-7 deg")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
