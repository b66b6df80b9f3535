"""The as-built sections of a design file: ``[modification]``, ``[errors]`` and ``[load]``.

Lengths are mm, angles degrees in the file (``*_deg``), radians inside; every key is optional and
defaults to the ideal, unloaded drive (all zero). The analysis that uses them is
:mod:`strainwave.asbuilt`; docs/asbuilt.md states what each means and its first-order effect.

``[modification]`` (intended departures from the ideal pair, applied to the CS wall and FS outline):
  root_clearance           radial gap between the FS tip and the CS root at the major axis (the CS
                           root deepened by this much)
  fs_thickness_allowance   FS tooth thinned by this arc length on its pitch circle r2 = m Z_R / 2
  cs_thickness_allowance   CS tooth thinned by this arc length on its pitch circle r_G = m Z_G / 2
  tip_relief               material removed normal to the FS flank at the tip corner, falling
                           parabolically to zero ``tip_relief_height`` (radially) below the FS tip circle
  tip_relief_height        default: h_n / 4; given without tip_relief it has no effect (accepted,
                           and the summaries say so: strainwave.cli.analyse.modification_notes)

``[errors]`` (manufacturing and assembly errors, each signed or with a phase):
  cam_amplitude            error of w_0 (the cam's radial deformation), mm
  wg_runout, wg_runout_phase_deg   eccentricity of the wave generator's cam, turning with it; the
                           phase is measured from the major axis
  cs_runout, cs_runout_phase_deg   eccentricity of the CS teeth about the drive axis (fixed)
  misalignment, misalignment_phase_deg   offset of the wave generator's axis from the CS's (fixed)
                           (the three ring offsets together stay below w_0 / 2, as cam_amplitude)
  fs_thickness, cs_thickness       tooth-thickness errors on the pitch circles (+ = thicker)

``[load]``:
  torque_nm                output torque for the load sharing (N m); 0 = unloaded
  engaged_clearance        teeth within this clearance (along the line of action) count as engaged
  poisson_ratio            of the flexspline (Young's modulus is ``[material] youngs_modulus``, MPa:
                           one key for the rim stress and the load sharing; ``[load] youngs_modulus``
                           is refused, naming it)
  tooth_stiffness          per-tooth mesh stiffness (N/mm); left out: computed from the FS tooth
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from strainwave.design import limits
from strainwave.errors import DesignError


@dataclass(frozen=True)
class Face:
    """The teeth across the face ([drive] keys, mm): z is measured from the diaphragm."""

    face_width: float | None = None     #: b, axial length of the teeth
    cup_length: float | None = None     #: diaphragm to the teeth's rear face
    main_section: float | None = None   #: z_main, the section the profile is designed at (mid-face)


@dataclass(frozen=True)
class Modification:
    root_clearance: float = 0.0
    fs_thickness_allowance: float = 0.0
    cs_thickness_allowance: float = 0.0
    tip_relief: float = 0.0
    tip_relief_height: float | None = None

    @property
    def any(self) -> bool:
        return any((self.root_clearance, self.fs_thickness_allowance, self.cs_thickness_allowance,
                    self.tip_relief))


@dataclass(frozen=True)
class Errors:
    cam_amplitude: float = 0.0
    wg_runout: float = 0.0
    wg_runout_phase: float = 0.0
    cs_runout: float = 0.0
    cs_runout_phase: float = 0.0
    misalignment: float = 0.0
    misalignment_phase: float = 0.0
    fs_thickness: float = 0.0
    cs_thickness: float = 0.0

    @property
    def any(self) -> bool:
        """True when some error is given (the drive as built differs from the design)."""
        return bool(self.cam_amplitude or self.offsets or self.fs_thickness or self.cs_thickness)

    @property
    def offsets(self) -> bool:
        """True when the FS ring is off the CS axis somewhere in the turn (the turn loses its tooth period)."""
        return bool(self.wg_runout or self.cs_runout or self.misalignment)


@dataclass(frozen=True)
class LoadSettings:
    torque_nm: float = 0.0
    engaged_clearance: float = 0.002
    poisson_ratio: float = 0.3
    tooth_stiffness: float | None = None


_NON_NEGATIVE = {"root_clearance", "fs_thickness_allowance", "cs_thickness_allowance", "tip_relief",
                 "wg_runout", "cs_runout", "misalignment", "torque_nm"}
_POSITIVE = {"tip_relief_height", "engaged_clearance", "tooth_stiffness"}
#: Keys that moved, and where to: refused with one line naming the successor.
_MOVED = {"load.youngs_modulus": "[material] youngs_modulus (MPa), the one Young's modulus of the flexspline "
                                 "(rim stress and load sharing)"}


def section_keys(cls) -> dict[str, str]:
    """{file key: field name} of an as-built section's dataclass (a ``*_phase`` field is the file's
    ``*_phase_deg``, in degrees); the browser's form lists the same keys."""
    return {f.name + "_deg" if f.name.endswith("_phase") else f.name: f.name for f in fields(cls)}


#: The as-built sections and the dataclass each is read into.
ASBUILT_SECTIONS = {"modification": Modification, "errors": Errors, "load": LoadSettings}


def _section(data: dict, name: str, cls):
    table = data.get(name, {})
    if not isinstance(table, dict):
        raise DesignError(name, f"[{name}] must be a table")
    keys = section_keys(cls)
    values = {}
    for key, value in table.items():
        if f"{name}.{key}" in _MOVED:
            raise DesignError(f"{name}.{key}", f"no longer read: use {_MOVED[f'{name}.{key}']}")
        if key not in keys:
            raise DesignError(f"{name}.{key}", f"unknown key; [{name}] takes {', '.join(sorted(keys))}")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not limits.finite(value):
            raise DesignError(f"{name}.{key}", f"must be a finite number, got {value!r}")
        attr = keys[key]
        if attr in _NON_NEGATIVE and value < 0:
            raise DesignError(f"{name}.{key}", f"must be zero or positive, got {value}")
        if attr in _POSITIVE and not value > 0:
            raise DesignError(f"{name}.{key}", f"must be positive, got {value}")
        values[attr] = math.radians(value) if key.endswith("_deg") else float(value)
    return cls(**values)


def parse_asbuilt(data: dict, drive, drive_table: dict) -> tuple[Modification, Errors, LoadSettings, Face]:
    """The three sections of ``data`` (a parsed design file) checked against ``drive``, and the face
    keys of ``drive_table`` (the checked [drive] values)."""
    mod = _section(data, "modification", Modification)
    err = _section(data, "errors", Errors)
    load = _section(data, "load", LoadSettings)
    limits.check_asbuilt(data, drive, drive_table)
    if not 0 <= load.poisson_ratio < 0.5:
        raise DesignError("load.poisson_ratio", f"must lie in [0, 0.5), got {load.poisson_ratio}")
    if abs(err.cam_amplitude) >= 0.5 * drive.max_radial_deformation:
        raise DesignError("errors.cam_amplitude", f"|{err.cam_amplitude}| mm must stay below half of "
                                                  f"w_0 = {drive.max_radial_deformation} mm")
    _check_offsets(err, drive.max_radial_deformation)
    pitch = math.pi * drive.module
    for key, value in (("modification.fs_thickness_allowance", mod.fs_thickness_allowance - err.fs_thickness),
                       ("modification.cs_thickness_allowance", mod.cs_thickness_allowance - err.cs_thickness)):
        if abs(value) >= 0.25 * pitch:
            raise DesignError(key, f"thinning (allowance minus error) {value} mm must stay below a quarter "
                                   f"pitch, pi m / 4 = {0.25 * pitch:.4f} mm")
    if mod.tip_relief_height is not None and mod.tip_relief_height >= drive.working_depth:
        raise DesignError("modification.tip_relief_height",
                          f"must be below the working depth h_n = {drive.working_depth} mm")
    if mod.tip_relief > 0.1 * drive.module:
        raise DesignError("modification.tip_relief", f"{mod.tip_relief} mm exceeds 0.1 m_n = {0.1 * drive.module:.4f} mm")
    if mod.root_clearance > 0.1 * drive.module:
        raise DesignError("modification.root_clearance",
                          f"{mod.root_clearance} mm exceeds 0.1 m_n = {0.1 * drive.module:.4f} mm")
    return mod, err, load, _face(drive_table)


#: The ring offsets (mm, [errors]): the FS ring off the CS axis, entered to first order.
RING_OFFSETS = ("wg_runout", "cs_runout", "misalignment")


def _check_offsets(err: Errors, w0: float) -> None:
    """The ring offsets together below w_0 / 2, the bound of cam_amplitude (docs/asbuilt.md, Errors).

    Their sum is the largest offset of the FS ring from the CS axis at some phase; the first-order
    model moves each closure by the offset against a wave of amplitude w_0, so an offset of the
    order of w_0 is no small error (the contact zones themselves move) and is refused, naming the
    largest of them."""
    total = sum(getattr(err, k) for k in RING_OFFSETS)
    if total < 0.5 * w0:
        return
    key = max(RING_OFFSETS, key=lambda k: getattr(err, k))
    given = [k for k in RING_OFFSETS if getattr(err, k)]
    what = (f"{getattr(err, key):g} mm" if len(given) == 1 else
            f"the ring offsets {' + '.join(given)} = {total:g} mm (the FS ring's largest offset from the CS axis)")
    raise DesignError(f"errors.{key}", f"{what} must stay below w_0 / 2 = {0.5 * w0:g} mm (a first-order "
                                       "error, as cam_amplitude: docs/asbuilt.md)")


def _face(d: dict) -> Face:
    """The [drive] face-width keys: positive, both or neither, main section inside the face."""
    fw, cup, main = d.get("face_width"), d.get("cup_length"), d.get("main_section")
    for key, value in (("face_width", fw), ("cup_length", cup)):
        if value is not None and not value > 0:
            raise DesignError(f"drive.{key}", f"must be positive, got {value}")
    if (fw is None) != (cup is None):
        raise DesignError("drive.face_width" if fw is None else "drive.cup_length",
                          "face_width and cup_length go together (coning needs both)")
    if main is not None and (fw is None or not cup <= main <= cup + fw):
        raise DesignError("drive.main_section", "must lie on the face, between cup_length and "
                                                "cup_length + face_width (mm from the diaphragm)")
    return Face(fw, cup, main)
