"""What the web server does with a design, free of any web framework: validate, evaluate, write.

Every design the browser sends is a design-file dict and goes through the design-file parser
(:func:`strainwave.design.files.design_from_dict`), so it is validated exactly like a file; a
problem is a :class:`~strainwave.errors.DesignError` whose ``key`` names the field. The live view
evaluates without the gap's sensitivity runs (they double the time and change no verdict); the
report and the saved file's figures use the full evaluation, like ``strainwave design``.
"""

from __future__ import annotations

import re
import tempfile
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from strainwave.design.files import Design, design_from_dict
from strainwave.design.pipeline import evaluate
from strainwave.design.results import jsonable
from strainwave.design.suggest import write_design
from strainwave.errors import DesignError, GeometryError
from strainwave.web.plotdata import plot_data
from strainwave.web.schema import PARAMS, sliders, starting

#: Largest design text accepted from the page (bytes): a design file is about 1 KiB.
MAX_DESIGN_TEXT = 64 * 1024

#: Figures the page lists as key figures, with their labels and units (figures dict keys).
KEY_FIGURES = (
    ("fs_tip_thickness_mm", "FS tip thickness", "mm"),
    ("meshing_start_deg", "meshing start φ", "deg"),
    ("meshing_area_percent", "meshing area", "%"),
    ("contact_percent", "contact, share of the quarter wave", "%"),
    ("min_clearance_mm", "smallest clearance", "mm"),
    ("max_clearance_in_meshing_zone_mm", "largest clearance while meshing", "mm"),
    ("gap_addendum_outside_mm", "E_A outside E_D (gap)", "mm"),
    ("gap_dedendum_outside_mm", "E_D outside E_A", "mm"),
    ("edge_contact_radial_extent_mm", "edge contact, radial extent", "mm"),
    ("cs_tip_radius_mm", "CS tip radius r_aG", "mm"),
    ("cs_root_radius_mm", "CS root radius", "mm"),
)


def file_keys(data) -> dict[str, str]:
    """{"section.key": value} of the keys that name a file (``file``, ``*_file``) in a design dict."""
    if not isinstance(data, dict):
        return {}
    return {f"{section}.{key}": value for section, table in data.items() if isinstance(table, dict)
            for key, value in table.items() if key == "file" or key.endswith("_file")}


@dataclass(frozen=True)
class FileRule:
    """The only files a design from the page may name: those the server's own design file names,
    found relative to that file's folder (the page never reaches any other path)."""

    base_dir: Path
    allowed: dict = field(default_factory=dict)


def design_of(data, files: FileRule | None = None) -> Design:
    """A design from a design-file dict sent by the page; DesignError names the first bad key."""
    if not isinstance(data, dict):
        raise DesignError("", "the design must be a table of sections (a JSON object)")
    named = file_keys(data)
    allowed = files.allowed if files is not None else {}
    for key, value in named.items():
        if allowed.get(key) != value:
            shown = f" ({allowed[key]!r}, as the server's design file says)" if key in allowed else ""
            raise DesignError(key, "the page cannot name files: only the one the design file given to "
                                   f"strainwave serve names{shown}; to edit a design that names "
                                   f"{value!r}, start `strainwave serve` with its design file")
    if named:
        return design_from_dict(data, base_dir=files.base_dir)
    return design_from_dict(data)


def parse_design_text(text) -> dict:
    """A design file's text (an upload) -> its design-file dict, validated."""
    if not isinstance(text, str):
        raise DesignError("", "the design file must be text")
    if len(text.encode("utf-8")) > MAX_DESIGN_TEXT:
        raise DesignError("", f"a design file is at most {MAX_DESIGN_TEXT // 1024} KiB")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DesignError("", f"not valid TOML: {exc}") from None
    design_of(data)
    return data


def _check_row(check) -> dict:
    row = check.as_dict()
    row["margin"] = getattr(check, "margin", None)
    return row


def live_view(data, files: FileRule | None = None) -> dict:
    """The page's update for a design dict: checks, key figures, warnings, derived radii, plot data."""
    t0 = time.perf_counter()
    design = design_of(data, files)
    ev = evaluate(design, sensitivity=False)
    seconds = time.perf_counter() - t0
    d = design.drive
    figures = ev.figures
    out = jsonable({
        "name": design.name,
        "passed": ev.passed,
        "checks": [_check_row(c) for c in ev.checks],
        "key_figures": [{"key": k, "label": label, "unit": unit, "value": figures[k]}
                        for k, label, unit in KEY_FIGURES if k in figures],
        "contact_intervals_deg": figures["contact_intervals_deg"],
        "derived": {"ratio": d.ratio, "r2": d.fs_pitch_radius, "r_aR": d.fs_tip_radius,
                    "r_G": d.cs_pitch_radius, "r_aG": d.cs_tip_radius,
                    "nominal_w0": d.nominal_deformation},
        "tooth_derived": {k: v for k, v in ev.tooth.derived.items() if isinstance(v, float)},
        "warnings": ev.warnings,
        "sliders": sliders(data),
        "starting": starting(data),
        "evaluate_ms": 1e3 * seconds,
    })
    out["plots"] = plot_data(ev)            # already plain lists of rounded numbers (None for NaN)
    out["server_ms"] = 1e3 * (time.perf_counter() - t0)
    return out


def gap_sensitivity(data, files: FileRule | None = None) -> dict:
    """The double-envelope gap with r and w_0 moved by -+0.1 % (the full evaluation's sensitivity runs).

    Asked for by the page once the edits pause: the gap is ill-conditioned, and these say how far to
    trust its verdict, but they double an evaluation's time and change no check.
    """
    ev = evaluate(design_of(data, files))
    return jsonable({"gap_addendum_outside_mm": ev.figures["gap_addendum_outside_mm"],
                      "gap_dedendum_outside_mm": ev.figures["gap_dedendum_outside_mm"],
                      "sensitivity": ev.figures["gap_sensitivity"]})


def sensitivity_answer(data, files: FileRule | None = None) -> tuple[int, dict]:
    """:func:`gap_sensitivity`'s answer as (HTTP status, JSON body), a design that cannot be built
    included: it runs in a worker process, which passes back values, not the exceptions raised."""
    try:
        return 200, gap_sensitivity(data, files)
    except (DesignError, GeometryError) as exc:
        return 422, error_view(exc)


def error_view(exc: Exception) -> dict:
    """The one-line reason a design cannot be built, with the design-file key it names ('' if none)."""
    if isinstance(exc, DesignError):
        return {"error": {"key": exc.key, "message": exc.rule, "line": str(exc)}}
    if isinstance(exc, GeometryError):
        return {"error": {"key": "", "message": f"the geometry cannot be built: {exc}",
                          "line": f"the geometry cannot be built: {exc}"}}
    raise TypeError(f"not a user error: {exc!r}")


def key_comments() -> dict[str, str]:
    """Trailing comments of a saved file: each key's symbol, unit and what it is."""
    out = {}
    for name, p in PARAMS.items():
        parts = [p.symbol] if p.symbol else []
        parts.append(p.label + (f" ({p.unit})" if p.unit else ""))
        out[name] = ": ".join(parts) if p.symbol else parts[0]
    return out


def toml_text(design: Design, data: dict | None = None, header: tuple[str, ...] = ()) -> str:
    """The design as a commented TOML design file, written from the page's design dict ``data`` when
    given (so every section the user has, as-built ones too, is kept); the writer checks that it
    reads back to an equal design."""
    with tempfile.TemporaryDirectory(prefix="strainwave-web-") as tmp:
        path = write_design(design, Path(tmp) / "design.toml", key_comments(),
                            header=header or ("Saved by strainwave serve. Lengths in mm, angles in degrees.",),
                            data=data)
        return path.read_text(encoding="utf-8")


def safe_stem(name: str) -> str:
    """A file stem made of the design name: letters, digits, '.', '-' and '_' only, never a path."""
    stem = re.sub(r"[^A-Za-z0-9._-]+", "-", name).strip(".-") or "design"
    return stem[:80]
