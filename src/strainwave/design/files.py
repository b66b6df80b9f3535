"""The design file: a drive, its wave generator and its tooth family ([rack] or [flexspline_tooth],
:mod:`strainwave.geometry.families`), read from TOML and validated.

Lengths are mm and angles degrees in the file (``*_deg`` keys); inside, angles are radians. Every
problem is one :class:`~strainwave.errors.DesignError` naming the key and the rule. The paper's worked
example ("90 type") ships as ``examples/paper-90.toml`` and is :func:`paper_example`.

The data made here (:class:`~strainwave.design.model.Design`, ``Drive``, ``Material``,
``AnalysisSettings``, importable from here too) are :mod:`strainwave.design.model`'s, with the paper's
reading of the drive's radii (docs/readings.md).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from strainwave.design import limits
from strainwave.design.asbuilt_files import parse_asbuilt
# The design's data, read by every stage; here they are made from a file (and importable from here).
from strainwave.design.model import AnalysisSettings, Design, Drive, Material
from strainwave.errors import DesignError
from strainwave.geometry.families import SECTIONS, family_named
from strainwave.geometry.families.base import require_positive as _positive
from strainwave.geometry.profile_csv import ProfilePoints, read_profile
from strainwave.drive.generators import generator_module, registry
from strainwave.drive.kinematics import READINGS

#: Relative disagreement of w_0 with m (Z_G - Z_R)/2 above which a warning is given.
DEFORMATION_WARN_FRACTION = 0.05
#: Smallest w_0 taken, as a share of m (Z_G - Z_R)/2: below it the teeth hardly disengage (and the envelope
#: degenerates: w_0 = 1e-9 mm failed inside its contour tracing).
MIN_DEFORMATION_FRACTION = 0.1


_DRIVE_KEYS = {
    "flexspline_teeth": int, "circular_spline_teeth": int, "module": float, "neutral_radius": float,
    "max_radial_deformation": float, "working_depth": float, "rim_thickness": float, "dynamic_spline": bool,
    "face_width": float, "cup_length": float, "main_section": float,
}
_DRIVE_OPTIONAL = {"max_radial_deformation", "rim_thickness", "dynamic_spline", "face_width", "cup_length",
                   "main_section"}
_MATERIAL_KEYS = {"youngs_modulus": float}
#: Largest Young's modulus (MPa) taken: above any engineering material's, so a value in Pa is caught.
MAX_YOUNGS_MODULUS = 1e7
#: E (MPa) below which the summary warns that the value may be in GPa (nylon is about 1000-3000 MPa).
LOW_YOUNGS_MODULUS = 1000.0
_ANALYSIS_KEYS = {"gap_limit_modules": float, "near_contact_tolerance": float, "containment_tolerance": float,
                  "interference_tolerance": float, "normal": str, "conjugate_tolerance": float, "kinematics": str}


def _table(data: dict, section: str, keys: dict, optional: set, required: bool = True, which: str = "") -> dict:
    if section not in data:
        if required:
            raise DesignError(section, f"the [{section}] table is missing")
        return {}
    table = data[section]
    if not isinstance(table, dict):
        raise DesignError(section, f"[{section}] must be a table")
    for key in table:
        if key not in keys:
            raise DesignError(f"{section}.{key}",
                              f"unknown key; [{section}]{which} takes {', '.join(sorted(keys))}")
    out = {}
    for key, kind in keys.items():
        if table.get(key) is None:          # None (from a dict, never from TOML) is a key left out
            if key not in optional and key != "type":
                raise DesignError(f"{section}.{key}", f"missing required key{which.replace(' with', ' for')}")
            continue
        value = table[key]
        if kind is int:
            if isinstance(value, bool) or not isinstance(value, int):
                raise DesignError(f"{section}.{key}", f"must be an integer, got {value!r}")
        elif kind is float:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise DesignError(f"{section}.{key}", f"must be a number, got {value!r}")
            if isinstance(value, int) and abs(value) > 2 ** 1000:
                raise DesignError(f"{section}.{key}", f"must be a number of sane size, got an integer of "
                                                      f"{len(str(abs(value)))} digits")
            value = float(value)
            if not math.isfinite(value):
                raise DesignError(f"{section}.{key}", f"must be finite, got {value}")
        elif kind is str and not isinstance(value, str):
            raise DesignError(f"{section}.{key}", f"must be a string, got {value!r}")
        elif kind is bool and not isinstance(value, bool):
            raise DesignError(f"{section}.{key}", f"must be true or false, got {value!r}")
        elif kind is list and not isinstance(value, list):
            raise DesignError(f"{section}.{key}", f"must be a list, got {value!r}")
        out[key] = value
    return out


def _wave_generator(data: dict, base_dir):
    """The spec of [wave_generator] (its module's keys and rules, strainwave.drive.generators)."""
    if "wave_generator" not in data or not isinstance(data["wave_generator"], dict):
        raise DesignError("wave_generator", "the [wave_generator] table is missing")
    wg_type = data["wave_generator"].get("type", "four-force")
    module = generator_module(wg_type) if isinstance(wg_type, str) else None
    if module is None:
        raise DesignError("wave_generator.type", "must be one of " + ", ".join(f'"{t}"' for t in registry())
                          + f", got {wg_type!r}")
    for key in data["wave_generator"]:
        if key != "type" and key not in module.KEYS:
            owners = [t for t, m in registry().items() if key in m.KEYS]
            takes = ", ".join(["type", *module.KEYS])
            raise DesignError(f"wave_generator.{key}", f"unknown key for type = \"{wg_type}\", which takes {takes}"
                              + (f"; {key} belongs to " + ", ".join(f'"{t}"' for t in owners) if owners else ""))
    values = _table(data, "wave_generator", {"type": str, **module.KEYS}, set(module.KEYS) - module.REQUIRED,
                    which=f" with type = \"{wg_type}\"")
    return module, module.spec_from_table(values, base_dir)


def design_from_dict(data: dict, name_default: str = "design", base_dir: Path | None = None) -> Design:
    """Validate a parsed design file; raise :class:`DesignError` on the first problem.

    ``base_dir`` is the folder relative file names in the file (an imported profile, a measured
    wave-generator curve) are read from.
    """
    for key in data:
        if key not in ("name", "derived_from", "drive", "wave_generator", "rack", "flexspline_tooth", "circular_spline",
                       "analysis", "material", "modification", "errors", "load"):
            raise DesignError(key, "unknown top-level key; a design file has name (and derived_from), [drive], "
                                   "[wave_generator], [rack] or [flexspline_tooth], and optionally "
                                   "[circular_spline], [analysis], [material], [modification], [errors] and [load]")
    name = data.get("name", name_default)
    if not isinstance(name, str):
        raise DesignError("name", f"must be a string, got {name!r}")
    origin = data.get("derived_from")
    if origin is not None and not (isinstance(origin, str) and origin.strip()):
        raise DesignError("derived_from", f"must be a non-empty string (the design this one was made from), got {origin!r}")
    warnings = []

    d = _table(data, "drive", _DRIVE_KEYS, _DRIVE_OPTIONAL)
    _positive("drive", d, ["flexspline_teeth", "circular_spline_teeth", "module", "neutral_radius",
                           "max_radial_deformation", "working_depth", "rim_thickness"])
    limits.check_drive(d)
    zr, zg = d["flexspline_teeth"], d["circular_spline_teeth"]
    diff = zg - zr
    if diff <= 0 or diff % 2:
        raise DesignError("drive.circular_spline_teeth",
                          f"Z_G - Z_R = {diff} must be a positive even number (two waves take an even "
                          "tooth difference, usually 2)")
    nominal = d["module"] * diff / 2.0
    wg_module, spec = _wave_generator(data, base_dir)
    own = spec.deformation_of(d["neutral_radius"])
    if own is not None and "max_radial_deformation" in d and abs(d["max_radial_deformation"] - own) > 1e-9 * own:
        raise DesignError("drive.max_radial_deformation",
                          f"the {spec.type} wave generator sets w_0 = {own:.9g} mm; leave this key out "
                          f"(it is {d['max_radial_deformation']})")
    w0 = own if own is not None else d.get("max_radial_deformation", nominal)
    # w_0 <= 0: the generator says why (its major axis is not at 0 deg) in its own validate().
    if 0 < w0 < MIN_DEFORMATION_FRACTION * nominal:
        raise DesignError(spec.deformation_key, f"w_0 = {w0:.6g} mm is below {MIN_DEFORMATION_FRACTION:g} m (Z_G - Z_R)/2 = "
                               f"{MIN_DEFORMATION_FRACTION * nominal:.6g} mm: the FS teeth would hardly leave the CS "
                               "spaces (drives use about 0.8-1.3 times m (Z_G - Z_R)/2)")
    if abs(w0 - nominal) > DEFORMATION_WARN_FRACTION * nominal:
        warnings.append(
            f"drive.max_radial_deformation: w_0 = {w0:.9g} mm differs from m (Z_G - Z_R)/2 = {nominal:.4g} mm "
            f"by {100 * (w0 / nominal - 1):+.1f} % (more than {100 * DEFORMATION_WARN_FRACTION:.0f} %): the FS "
            "pitch point does not reach the CS pitch circle at the major axis")
    drive = Drive(zr, zg, d["module"], d["neutral_radius"], w0, d["working_depth"], d.get("rim_thickness"),
                  d.get("dynamic_spline", False))
    if drive.rim_thickness is not None and drive.rim_thickness >= drive.neutral_radius:
        raise DesignError("drive.rim_thickness", f"s = {drive.rim_thickness:.6g} mm must be below the neutral "
                          f"radius r = {drive.neutral_radius} mm (the rim is a thin ring around it)")
    if drive.neutral_radius >= drive.fs_pitch_radius:
        raise DesignError("drive.neutral_radius",
                          f"r = {drive.neutral_radius} mm must lie inside the FS pitch circle "
                          f"r2 = m Z_R/2 = {drive.fs_pitch_radius:.4f} mm (it is the rim's neutral curve)")

    spec.validate(drive.neutral_radius, w0)
    warnings += spec.warnings(drive.neutral_radius)

    tooth = _tooth(data, drive, base_dir)

    if "contact_tolerance" in (data.get("analysis") if isinstance(data.get("analysis"), dict) else {}):
        raise DesignError("analysis.contact_tolerance", "no longer used: contact is conjugate contact on the "
                          "envelope (docs/figures.md); the clearance band is analysis.near_contact_tolerance")
    a = _table(data, "analysis", _ANALYSIS_KEYS, set(_ANALYSIS_KEYS), required=False)
    _positive("analysis", a, ["gap_limit_modules", "near_contact_tolerance", "containment_tolerance",
                              "interference_tolerance", "conjugate_tolerance"])
    limits.check_analysis(a, drive.module)
    if a.get("conjugate_tolerance", 0.0) > 5e-5:
        raise DesignError("analysis.conjugate_tolerance", "must be at most 5e-5 mm (0.05 um): it is a numerical "
                          "tolerance for a point on the CS boundary, not an engineering clearance")
    normal = a.get("normal", "linear")
    if normal not in ("linear", "exact"):
        raise DesignError("analysis.normal", f"must be \"linear\" (the paper's mu = -w'/r) or \"exact\", got {normal!r}")
    kinematics = a.get("kinematics")
    if kinematics is not None and kinematics not in READINGS:
        raise DesignError("analysis.kinematics", f"must be \"paper\" (small displacement, Eq. 4) or \"exact\" "
                          f"(arc length on the exact curve), got {kinematics!r}")
    if "normal" in a and (kinematics or wg_module.DEFAULT_KINEMATICS) == "exact":
        raise DesignError("analysis.normal", "applies to the paper's reading only; the exact reading "
                          f"(the {spec.type} generator's{' default' if kinematics is None else ''}) takes the "
                          "curve's own normal")
    defaults = AnalysisSettings()
    settings = AnalysisSettings(
        a.get("gap_limit_modules", defaults.gap_limit_modules),
        a.get("near_contact_tolerance", defaults.near_contact_tolerance),
        a.get("containment_tolerance", defaults.containment_tolerance),
        a.get("interference_tolerance", defaults.interference_tolerance),
        normal == "exact",
        a.get("conjugate_tolerance", defaults.conjugate_tolerance), kinematics)
    cs = _circular_spline(data, base_dir)
    m = _table(data, "material", _MATERIAL_KEYS, set(), required=False)
    _positive("material", m, ["youngs_modulus"])
    if m.get("youngs_modulus", 0.0) > MAX_YOUNGS_MODULUS:
        raise DesignError("material.youngs_modulus", f"must be at most {MAX_YOUNGS_MODULUS:g} MPa (diamond is "
                          f"about 1.2e6), got {m['youngs_modulus']:.6g}: the unit is MPa")
    if 0 < m.get("youngs_modulus", LOW_YOUNGS_MODULUS) < LOW_YOUNGS_MODULUS:
        # Not refused: a TPU flexspline has 10-100 MPa. But 207 for steel in GPa reads as 207 MPa.
        warnings.append(f"material.youngs_modulus: E = {m['youngs_modulus']:.6g} MPa is below every metal and rigid "
                        f"polymer (nylon about 1000-3000 MPa, steel about 206000): the unit is MPa (steel's 207 GPa "
                        "is 207000 MPa)")
    material = Material(m["youngs_modulus"]) if m else None
    return Design(name, drive, spec, tooth, settings, tuple(warnings), *parse_asbuilt(data, drive, d), cs, material,
                  origin)


def _circular_spline(data: dict, base_dir: Path | None) -> ProfilePoints | None:
    """An imported CS profile ([circular_spline] type = "imported", file = CSV), or None (the envelope)."""
    c = _table(data, "circular_spline", {"type": str, "file": str}, set(), required=False)
    if not c:
        return None
    if c.get("type") != "imported":
        raise DesignError("circular_spline.type", f"must be \"imported\" (leave the table out for the "
                                                  f"envelope of the FS), got {c.get('type')!r}")
    return read_profile(c["file"], base_dir, "circular_spline.file")


def _tooth(data: dict, drive: Drive, base_dir: Path | None):
    """The tooth family's parameters from the one [rack] or [flexspline_tooth] table."""
    given = [s for s in SECTIONS if s in data]
    if not given:
        raise DesignError("rack", "the [rack] table is missing (or give the FS tooth directly in [flexspline_tooth])")
    if len(given) > 1:
        raise DesignError("rack", "a design file has exactly one of [rack] (a rack generates the FS tooth) "
                                  "and [flexspline_tooth] (the FS tooth given directly), not both")
    section = given[0]
    if not isinstance(data[section], dict):
        raise DesignError(section, f"[{section}] must be a table")
    default = "double-circular-arc" if section == "rack" else None
    type_name = data[section].get("type", default)
    if type_name is None:
        raise DesignError(f"{section}.type", "missing required key")
    if not isinstance(type_name, str):
        raise DesignError(f"{section}.type", f"must be a string (a tooth family's name), got {type_name!r}")
    family = family_named(type_name, section)
    values = _table(data, section, family.keys, set(family.optional))
    limits.check_lengths(section, {k: abs(v) for k, v in values.items() if isinstance(v, float)}, drive.module,
                         [k for k, kind in family.keys.items() if kind is float and not k.endswith("_deg")])
    return family.parse(values, drive, base_dir)


@dataclass(frozen=True)
class DesignFile:
    """One read of a design file: its bytes and the table parsed from them. Whatever is derived from a
    file (the validated design, the SHA-256 recorded as its provenance) comes from one read, so that a
    file changed meanwhile cannot give a hash of other bytes than those evaluated."""

    path: Path
    raw: bytes = field(repr=False)
    table: dict = field(repr=False)


def read_design_file(path: str | Path) -> DesignFile:
    """Read a design file once (UTF-8, with or without a byte-order mark) and parse it; DesignError if
    it is unreadable or not TOML."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise DesignError("", f"design file {path} does not exist") from None
    except IsADirectoryError:
        raise DesignError("", f"design file {path} is a folder") from None
    except OSError as exc:
        raise DesignError("", f"cannot read design file {path}: {exc}") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise DesignError("", f"cannot read design file {path}: {exc}") from None
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DesignError("", f"{path} is not valid TOML: {exc}") from None
    return DesignFile(path, raw, table)


def design_from_file(read: DesignFile) -> Design:
    """Validate a read design file (name defaulting to the file's stem, relative file names read from
    its folder)."""
    return design_from_dict(read.table, name_default=read.path.stem, base_dir=read.path.parent)


def load_design(path: str | Path) -> Design:
    """Read and validate a design file."""
    return design_from_file(read_design_file(path))


def read_design_table(path: str | Path) -> dict:
    """The parsed, not yet validated, table of a design file (what :func:`design_from_dict` takes)."""
    return read_design_file(path).table


def example_path() -> Path:
    """Path of the shipped paper example (``examples/paper-90.toml``, packaged with strainwave)."""
    return Path(__file__).resolve().parent.parent / "data" / "paper-90.toml"


def paper_example() -> Design:
    return load_design(example_path())
