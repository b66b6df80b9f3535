"""The rules of an export's options, one copy for ``strainwave export`` and the Python API
(:meth:`strainwave.Result.export`, and the spacing of :meth:`strainwave.Result.profile`).

No equations, and no NumPy: the command line's help quotes these bounds (benchmarks/bench_startup.py).
Every rule raises :class:`~strainwave.errors.OptionError` naming the option by its Python name
(``lead_angle_deg``), which the command line writes ``--lead-angle-deg`` and the API names as its
argument.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping

from strainwave.errors import OptionError
from strainwave.outputs.drawings.options import PARTS, CutterOptions, DrawingOptions

FORMATS = ("dxf", "svg", "csv")
#: ``teeth``: CMM points of tooth (space) 0 only, or of every tooth.
TEETH = ("one", "all")
#: Parts that exist only where a rack generates the FS.
RACK_PARTS = ("rack", "hob-axial")
#: Defaults of the options that have no home in :mod:`strainwave.outputs.drawings.options`.
DEFAULT_SPACING = 0.01
DEFAULT_LEAD_ANGLE_DEG = 3.0

#: Bounds of the options: more rack teeth than MAX_PITCHES is no drawing, more CSV points than
#: MAX_POINTS (about 100 MB) no CMM program reads, and chords or points finer than 10 nm / 0.1 um lie
#: below what the profiles are computed to.
MAX_PITCHES = 500
MAX_POINTS = 2_000_000
MIN_CHORD_TOLERANCE = 1e-5
MIN_SPACING = 1e-4
#: Coarsest chord tolerance and spacing, in modules: beyond them a drawing or point list is no tooth.
MAX_COARSE_MODULES = 0.1
MAX_LEAD_ANGLE_DEG = 30.0

#: The options of an export by their Python names: their kinds and their defaults (the command's).
OPTIONS = {"chord_tolerance": (float, DrawingOptions.chord_tolerance), "spacing": (float, DEFAULT_SPACING),
           "teeth": (str, "one"), "pitches": (int, DrawingOptions.rack_pitches),
           "lead_angle_deg": (float, DEFAULT_LEAD_ANGLE_DEG), "cutter_teeth": (int, CutterOptions.teeth),
           "splines": (bool, False)}
#: How a kind of :data:`OPTIONS` is named in an error.
_KIND_WORDS = {float: "a number", int: "an integer", str: "a string", bool: "True or False"}


def shown(value: float) -> str:
    """``value`` as short as it reads back exactly: 1.0 as "1", but a refused 0.0360000001 not as the
    "0.036" of its bound (which ``:g`` would write)."""
    short = f"{value:g}"
    return short if float(short) == value or value != value else repr(value)


def check_kind(option: str, value: Any, kind: type) -> None:
    """Refuse a ``value`` of ``option`` that is not of ``kind`` (an int is a number; a bool is only a bool)."""
    if kind is bool:
        ok = isinstance(value, bool)
    else:
        ok = not isinstance(value, bool) and isinstance(value, (int, float) if kind is float else kind)
    if not ok:
        raise OptionError(option, f"must be {_KIND_WORDS[kind]}, got {value!r}")


def check_choice(option: str, value: Any, choices: tuple) -> None:
    if value not in choices:
        raise OptionError(option, f"must be one of {', '.join(choices)}, got {value!r}")


def check_spacing(spacing: float, module: float) -> None:
    """Refuse a point spacing (mm) finer than the profiles are computed to or coarser than 0.1 m_n."""
    coarse = MAX_COARSE_MODULES * module
    if not MIN_SPACING <= spacing <= coarse:       # NaN fails both comparisons, so it lands here too
        raise OptionError("spacing", f"must lie between {MIN_SPACING:g} mm and {MAX_COARSE_MODULES:g} m_n = "
                                     f"{coarse:.4g} mm, got {shown(spacing)}")


def require_rack(design, option: str, value: str) -> None:
    """Refuse ``value`` of ``option`` (a rack's part or figure) where no rack generates the FS tooth."""
    if design.rack is None:
        raise OptionError(option, f"{value!r} needs the generating rack, and {design.name}'s FS tooth is given "
                                  f"directly ([{design.family.section}] type = \"{design.tooth.type}\"): no "
                                  "rack or hob generates it")


def check_suffix(option: str, path, format: str) -> None:
    """Refuse a file name ending in another export format's suffix than ``format``'s (a DXF named
    x.csv); a ``format`` that is none of :data:`FORMATS` is :func:`check_choice`'s to refuse."""
    suffix = Path(path).suffix.lower()
    if format in FORMATS and suffix in {f".{f}" for f in FORMATS} and suffix != f".{format}":
        raise OptionError(option, f"{path} does not end in .{format}")


def check_splines(splines: bool, format: str) -> None:
    """SPLINE entities are DXF's; an SVG or a CMM list has none."""
    if splines and format != "dxf":
        raise OptionError("splines", "applies to the dxf format only")


def estimated_points(design, part: str, spacing: float, teeth: str, pitches: int, cutter_teeth: int) -> int:
    """An upper estimate of the CMM points of ``part``: a tooth's outline is shorter than a pitch plus
    four whole depths (the tooth's h_a + h_f where its family has them, else twice the working depth)."""
    d = design.drive
    depth = getattr(design.tooth, "addendum", 0.0) + getattr(design.tooth, "dedendum", 0.0) or 2 * d.working_depth
    per_tooth = math.pi * d.module + 4 * depth
    count = 1 if teeth == "one" else {"fs": d.flexspline_teeth, "cs": d.circular_spline_teeth,
                                      "cutter": cutter_teeth}.get(part, pitches)
    return int(count * per_tooth / spacing)


def check_export_options(design, parts, format: str, chord_tolerance: float, spacing: float, teeth: str,
                         pitches: int, lead_angle_deg: float, cutter_teeth: int) -> None:
    """Refuse export options that cannot be drawn, or not in sane size, naming the option (before any work)."""
    m = design.drive.module
    coarse = MAX_COARSE_MODULES * m
    if not MIN_CHORD_TOLERANCE <= chord_tolerance <= coarse:
        raise OptionError("chord_tolerance", f"must lie between {MIN_CHORD_TOLERANCE:g} mm and "
                                             f"{MAX_COARSE_MODULES:g} m_n = {coarse:.4g} mm, got {shown(chord_tolerance)}")
    check_spacing(spacing, m)
    if not 1 <= pitches <= MAX_PITCHES:
        raise OptionError("pitches", f"must lie between 1 and {MAX_PITCHES}, got {pitches}")
    if not 0 <= lead_angle_deg <= MAX_LEAD_ANGLE_DEG:
        raise OptionError("lead_angle_deg", f"must lie between 0 and {MAX_LEAD_ANGLE_DEG:g} deg, got {shown(lead_angle_deg)}")
    if "cutter" in parts and not 3 <= cutter_teeth < design.drive.circular_spline_teeth:
        raise OptionError("cutter_teeth", f"must lie between 3 and Z_G - 1 = {design.drive.circular_spline_teeth - 1}, "
                                          f"got {cutter_teeth}")
    if format == "csv":
        for part in parts:
            n = estimated_points(design, part, spacing, teeth, pitches, cutter_teeth)
            if n > MAX_POINTS:
                raise OptionError("spacing", f"{spacing:g} mm would give about {n:.3g} CMM points for {part} "
                                             f"(teeth {teeth}), more than {MAX_POINTS:.0e}: use a larger spacing")


def export_options(design, part: str, format: str, options: Mapping[str, Any]) -> dict:
    """Every option of an export of one ``part`` of ``design`` to ``format``, the ``options`` given
    (by their Python names) over the defaults, after every rule: the part and format, the rack a part
    needs, the names and kinds of the options and their bounds (:func:`check_export_options`)."""
    check_choice("format", format, FORMATS)
    check_choice("part", part, PARTS)
    if part in RACK_PARTS:
        require_rack(design, "part", part)
    for option, value in options.items():
        if option not in OPTIONS:
            raise OptionError(option, f"unknown export option; export takes {', '.join(OPTIONS)}")
        check_kind(option, value, OPTIONS[option][0])
    values = {option: options.get(option, default) for option, (_, default) in OPTIONS.items()}
    check_choice("teeth", values["teeth"], TEETH)
    check_splines(values["splines"], format)
    check_export_options(design, (part,), format, **{k: v for k, v in values.items() if k != "splines"})
    return values
