"""An evaluation as plain, versioned data: the JSON that ``strainwave design --json`` writes.

:func:`evaluation_dict` turns an :class:`~strainwave.design.pipeline.Evaluation` into a dict of
JSON types (NaN and +-infinity become ``null``, which strict JSON has no other word for; NumPy scalars
become Python numbers). Beside the ``figures`` and
``checks`` it records where the numbers came from: the schema version, the strainwave version, the
input (path and SHA-256), the command line and the accuracy and analysis settings. The layout is
written down as a JSON Schema shipped with the package (:func:`schema_path`, ``data/result.schema.json``);
:data:`SCHEMA_VERSION` changes with it (the major number when a key is removed or changes meaning,
the minor one when keys are added).

No equations here: this module only reports what :mod:`strainwave.design.pipeline` computed.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from strainwave.design.files import DesignFile

#: Version of the layout of :func:`evaluation_dict` (and of ``data/result.schema.json``).
SCHEMA_VERSION = "1.4"
#: The ``$id``-like name of the layout, written as ``"schema"`` in every result.
SCHEMA_NAME = "strainwave-design-result"
#: The accuracy of the key figures, by unit: what a run with every grid refined 4x agrees to
#: (benchmarks/bench_evaluate.py); a meshing area in % is start / 90 deg. Two designs' figures closer
#: than this are equal as far as strainwave can tell.
FIGURE_ACCURACY = {"mm": 1e-6, "deg": 1e-4, "%": 1e-4 / 90 * 100}


#: Accuracy fields written with their unit in the name (the rest carry it already or are counts).
_ACCURACY_NAMES = {"envelope_u_spacing": "envelope_u_spacing_mm", "contact_spacing": "contact_spacing_mm"}


@dataclass(frozen=True)
class InputSource:
    """Where a design came from: ``path`` (None for a design built in Python) and the SHA-256 of
    what was hashed, ``hashed`` saying which: ``"file bytes"`` for a file read unchanged, else
    ``"design-file dict"`` (the canonical JSON, keys sorted, of the design-file data)."""

    path: str | None
    sha256: str
    hashed: str


def file_source(read: DesignFile) -> InputSource:
    """The :class:`InputSource` of a design file: the SHA-256 of the bytes of the read the design was
    parsed from (not of a second read, which a file changed meanwhile would make of other bytes)."""
    return InputSource(str(read.path), hashlib.sha256(read.raw).hexdigest(), "file bytes")


def dict_source(data: dict, path: str | Path | None = None) -> InputSource:
    """The :class:`InputSource` of design-file data (a dict in the design-file schema)."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return InputSource(None if path is None else str(path), hashlib.sha256(text.encode("utf-8")).hexdigest(),
                       "design-file dict")


def jsonable(value: Any) -> Any:
    """``value`` with NaN and +-inf as None, tuples as lists and NumPy scalars and arrays as Python
    numbers/lists."""
    if isinstance(value, float):
        return float(value) if math.isfinite(value) else None      # float(): a NumPy float64 too
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist"):            # NumPy scalars and arrays
        return jsonable(value.tolist())
    return value


def check_counts(checks) -> tuple[int, int, int]:
    """(passed, applicable, n/a) of ``checks``: an n/a check neither passes nor fails."""
    applicable = [c for c in checks if c.applicable]
    return sum(bool(c.passed) for c in applicable), len(applicable), len(checks) - len(applicable)


def failed_checks_phrase(checks) -> str:
    """How many of ``checks`` fail, counted among those that apply (:func:`check_counts`): "2 of 9
    checks fail", "3 of the 4 checks that apply fail (5 n/a)"."""
    passed, applicable, na = check_counts(checks)
    failed = applicable - passed
    if not na:
        return f"{failed} of {len(checks)} checks fail"
    return f"{failed} of the {applicable} checks that apply fail ({na} n/a)"


def strainwave_version() -> str:
    """The installed strainwave version."""
    from strainwave import __version__
    return __version__


def settings_dict(ev) -> dict:
    """The accuracy (grid steps) and analysis settings (tolerances and limits) of an evaluation."""
    a = ev.design.analysis
    analysis = {"gap_limit_modules": a.gap_limit_modules, "near_contact_tolerance_mm": a.near_contact_tolerance,
                "conjugate_tolerance_mm": a.conjugate_tolerance,
                "containment_tolerance_mm": a.containment_tolerance,
                "interference_tolerance_mm": a.interference_tolerance,
                "normal": "exact" if a.exact_normal else "linear"}
    accuracy = {_ACCURACY_NAMES.get(k, k): v for k, v in asdict(ev.accuracy).items()}
    return {"accuracy": {**accuracy, "sensitivity": bool(ev.gap_sensitivity)}, "analysis": analysis}


def evaluation_dict(ev, source: InputSource | None = None, command: list[str] | None = None) -> dict:
    """Everything machine-readable about an evaluation, in the layout of ``data/result.schema.json``.

    ``source`` says where the design came from (None: not recorded) and ``command`` is the command
    line that produced it (None from Python).
    """
    from strainwave.design.suggest import design_to_dict
    d = ev.design
    written = design_to_dict(d)
    return jsonable({
        "schema": SCHEMA_NAME,
        "schema_version": SCHEMA_VERSION,
        "strainwave_version": strainwave_version(),
        "input": None if source is None else asdict(source),
        "command": None if command is None else list(command),
        **settings_dict(ev),
        "name": d.name,
        "derived_from": d.origin,
        "drive": written["drive"],
        "wave_generator": written["wave_generator"],
        # The tooth as given (so that designs made by with_values differ in their JSON) and as derived.
        d.family.section: {**written.get(d.family.section, {}), "type": d.tooth.type, **ev.tooth.derived},
        "fs_segments": [s.name for s in ev.fs.flank],
        "cs_composition": ev.composition,
        "figures": ev.figures,
        "checks": [c.as_dict() for c in ev.checks],
        "passed": ev.passed,
        "warnings": ev.warnings,
    })


def schema_path() -> Path:
    """Path of the JSON Schema of :func:`evaluation_dict` shipped with strainwave."""
    return Path(__file__).resolve().parent.parent / "data" / "result.schema.json"


def load_schema() -> dict:
    """The JSON Schema of :func:`evaluation_dict`, as a dict."""
    return json.loads(schema_path().read_text(encoding="utf-8"))
