"""Sanity bounds of design-file values: what can be computed within a sane size and time, and which
tolerances still leave their check a meaning.

Applied by :mod:`strainwave.design.files` before any geometry is built; each refusal is one
:class:`~strainwave.errors.DesignError` naming the key, the bound and why it is there. Lengths mm.

Why these numbers:

* the evaluation's grids are fixed lengths (:class:`strainwave.design.pipeline.Accuracy`: u rows
  0.008 mm, FS samples 0.004 mm apart), so its work and memory grow with the module: the example
  (m = 0.36 mm) takes about 40 MB, scaled to m = 10.8 mm about 370 MB and 5 s, to m = 360 mm it
  runs out of memory; :data:`MAX_MODULE_MM` keeps a run within about a gigabyte;
* tooth numbers above :data:`MAX_TEETH` are no strain wave gear, and their radii lose the digits
  the micrometre figures need;
* a contact, containment or interference tolerance above :data:`MAX_TOLERANCE_MODULES` m is larger
  than the clearances it is meant to judge (the example's largest clearance while meshing is about
  0.01 m), so its check would pass or fail whatever the profile; one below
  :data:`MIN_TOLERANCE_MM` is within the numerical noise of the envelope (the zero-backlash
  example touches to about 2e-7 mm), so noise would decide it;
* a gap limit above :data:`MAX_GAP_LIMIT_MODULES` m is ten times the default and a hundred times the
  paper's 0.001 m: the double-envelope check would say nothing.
"""

from __future__ import annotations

import math

from strainwave.errors import DesignError

MAX_TEETH = 10_000
MAX_MODULE_MM = 20.0
#: Largest length (in modules) of a rack dimension, w_0 or h_n: a tooth is about 2 m_n high.
MAX_LENGTH_MODULES = 100.0
MAX_TOLERANCE_MODULES = 0.01
MIN_TOLERANCE_MM = 1e-6
MAX_GAP_LIMIT_MODULES = 0.1
#: As-built sections ([modification], [errors], [load]) and the face keys of [drive]: the largest
#: phase (deg), face length (in FS pitch radii) and load figures a drive can have.
MAX_PHASE_DEG = 360.0
MAX_FACE_RADII = 10.0
LOAD_BOUNDS = {"torque_nm": (0.0, 1e7, "N m"), "tooth_stiffness": (0.0, 1e9, "N/mm")}


def finite(value: int | float) -> bool:
    """A number is finite and of sane size (an integer of hundreds of digits overflows any float)."""
    if isinstance(value, int):
        return abs(value) < 2 ** 1000
    return math.isfinite(value)


def check_asbuilt(data: dict, drive, drive_table: dict) -> None:
    """Bounds of the as-built sections (already checked to be finite numbers) and the face keys."""
    for section in ("modification", "errors"):
        for key, value in data.get(section, {}).items():
            if key.endswith("_deg"):
                if abs(value) > MAX_PHASE_DEG:
                    raise DesignError(f"{section}.{key}", f"must lie between -{MAX_PHASE_DEG:g} and "
                                                          f"{MAX_PHASE_DEG:g} deg, got {value:.6g}")
            else:
                check_lengths(section, {key: abs(value)}, drive.module, (key,))
    load = data.get("load", {})
    check_lengths("load", load, drive.module, ("engaged_clearance",))
    for key, (_low, high, unit) in LOAD_BOUNDS.items():
        if key in load and load[key] > high:
            raise DesignError(f"load.{key}", f"must be at most {high:g} {unit}, got {load[key]:.6g} {unit}")
    longest = MAX_FACE_RADII * drive.fs_pitch_radius
    for key in ("face_width", "cup_length", "main_section"):
        value = drive_table.get(key)
        if value is not None and abs(value) > longest:
            raise DesignError(f"drive.{key}", f"must be at most {MAX_FACE_RADII:g} FS pitch radii = {longest:.6g} mm, "
                                              f"got {value:.6g} mm")


def _shown(number: int) -> str:
    """An integer as text, a huge one by its number of digits."""
    return str(number) if number < 10 ** 15 else f"a number of {len(str(number))} digits"


def check_drive(values: dict) -> None:
    """Bounds of the [drive] table (tooth numbers, module and the lengths that scale with it)."""
    for key in ("flexspline_teeth", "circular_spline_teeth"):
        if key in values and values[key] > MAX_TEETH:
            raise DesignError(f"drive.{key}", f"must be at most {MAX_TEETH}, got {_shown(values[key])}: "
                                              "no strain wave gear has that many teeth")
    module = values.get("module")
    if module is not None and module > MAX_MODULE_MM:
        raise DesignError("drive.module",
                          f"must be at most {MAX_MODULE_MM:g} mm, got {module:.6g} mm: the evaluation's grids "
                          "are fixed lengths (about 0.005 mm), so a larger module needs more memory and "
                          "time than a run should take")
    if module is not None:
        check_lengths("drive", values, module, ("max_radial_deformation", "working_depth"))


def check_lengths(section: str, values: dict, module: float, keys) -> None:
    """Lengths (mm) that must stay below :data:`MAX_LENGTH_MODULES` modules."""
    for key in keys:
        if key in values and values[key] > MAX_LENGTH_MODULES * module:
            raise DesignError(f"{section}.{key}",
                              f"must be at most {MAX_LENGTH_MODULES:g} m_n = {MAX_LENGTH_MODULES * module:.6g} mm, "
                              f"got {values[key]:.6g} mm: a tooth is about 2 m_n high")


def check_analysis(values: dict, module: float) -> None:
    """Bounds of the [analysis] tolerances and limits, relative to the module."""
    for key in ("near_contact_tolerance", "containment_tolerance", "interference_tolerance"):
        if key not in values:
            continue
        value, high = values[key], MAX_TOLERANCE_MODULES * module
        if value > high:
            raise DesignError(f"analysis.{key}",
                              f"must be at most {MAX_TOLERANCE_MODULES:g} m_n = {high:.4g} mm, got {value:.6g} mm: "
                              "a tolerance above the clearances it judges makes its check meaningless")
        if value < MIN_TOLERANCE_MM:
            raise DesignError(f"analysis.{key}",
                              f"must be at least {MIN_TOLERANCE_MM:g} mm, got {value:.6g} mm: below that the "
                              "envelope's numerical noise, not the profile, decides the check")
    gap = values.get("gap_limit_modules")
    if gap is not None and gap > MAX_GAP_LIMIT_MODULES:
        raise DesignError("analysis.gap_limit_modules",
                          f"must be at most {MAX_GAP_LIMIT_MODULES:g} (modules), got {gap:.6g}: the paper's "
                          "limit is 0.001 m_n and the default 0.01 m_n; a larger one makes the gap check meaningless")
