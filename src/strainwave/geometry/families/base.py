"""The interface every tooth family implements, and what a built tooth hands to the method.

A :class:`Family` reads its design-file table (already checked for unknown keys and types against
``keys``), validates it into a small frozen parameter dataclass, writes it back (``to_table``), and
builds a :class:`ToothShape`: the FS tooth in its tooth frame r (origin on the undeformed neutral
curve, y along the tooth axis; :class:`~strainwave.geometry.generation.FSTooth`), and the rack that
generated it where there is one. Everything after (envelope, CS, contact, checks, figures, exports)
works on the ToothShape alone, so every family goes through the same machinery.

The FS parts named ``"FS addendum"`` and ``"FS dedendum"`` are the ones the double-envelope
comparison (E_A, E_D) looks at; ``ToothShape.double_envelope`` says whether that comparison is a
check for the family (a convex addendum arc and a concave dedendum arc that both envelope the CS
addendum) or not applicable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

from strainwave.errors import DesignError


@dataclass(frozen=True)
class FreeParameter:
    """A parameter the optimiser may move: its design-file key, symbol and box (its file's unit).

    ``unit`` is "mm", "deg" or "" for a ratio (whose manufacturing tolerance is the length tolerance
    over the module: a ratio here scales a height in modules, e.g. the S curve's kappa m)."""

    key: str
    symbol: str
    low: float
    high: float
    unit: str = "mm"


@dataclass(frozen=True)
class ToothShape:
    """A built tooth: the FS tooth, the generating rack (None for FS-defined families) and the
    values derived on the way (mm, ``*_deg`` in degrees), for summaries and reports.

    ``rounds`` holds the transition radii the round checks judge, as (check name, radius in mm);
    empty where the family has none (the check is then not applicable).
    """

    fs: object
    rack: object
    derived: dict = field(hash=False, compare=False)
    rounds: tuple = ()
    double_envelope: bool = False


@dataclass(frozen=True)
class Family:
    """One tooth family (see module doc).

    ``parse(values, drive, base_dir)`` turns the checked table into parameters (``base_dir`` is the
    design file's folder, for files a table names); ``build(params, drive, neutral_radius,
    check_undercut)`` makes the ToothShape; ``free_parameters(params, drive)`` the optimiser's
    variables and box. ``drive`` is any object with the attributes of
    :class:`strainwave.design.model.Drive`.
    """

    type: str
    section: str                    #: "rack" or "flexspline_tooth"
    summary: str                    #: one line: what the family is and where it comes from
    keys: dict                      #: design-file key -> int / float / str
    optional: frozenset
    parse: Callable
    to_table: Callable
    build: Callable
    free_parameters: Callable


def require_positive(section: str, values: dict, keys) -> None:
    for key in keys:
        if key in values and not values[key] > 0:
            raise DesignError(f"{section}.{key}", f"must be positive, got {values[key]}")


#: The largest height of the FS root circle above the neutral curve, as a share of r: the thin ring of
#: the wave generator's kinematics (an inextensible neutral curve, Eq. 2-4) has its neutral curve in
#: the rim just under the teeth (the paper's drive: 1.41 mm, 3 % of r; a printed rim 2 mm thick on
#: r = 20 mm, 5 %). A quarter of r (a rim half as thick as its radius) is no thin ring at all.
THIN_RIM_SHARE = 0.25


def require_rim(drive, root_depth: float, key: str) -> None:
    """The FS root, ``root_depth`` below the pitch circle, must lie outside the neutral curve, and at
    most :data:`THIN_RIM_SHARE` r above it."""
    root = drive.fs_pitch_radius - root_depth
    r = drive.neutral_radius
    if r >= root:
        raise DesignError("drive.neutral_radius",
                          f"r = {r} mm must lie inside the FS rim, below the FS root circle r2 - {key} = {root:.4f} mm")
    if root - r > THIN_RIM_SHARE * r:
        raise DesignError("drive.neutral_radius",
                          f"r = {r} mm lies {root - r:.4f} mm below the FS root circle r2 - {key} = {root:.4f} mm: "
                          f"the thin-ring kinematics need the neutral curve in the rim under the teeth, at most "
                          f"{THIN_RIM_SHARE:g} r below the root (r above {root / (1 + THIN_RIM_SHARE):.4f} mm)")


def degrees(angle: float) -> float:
    """Degrees of ``angle`` (rad), as short as still converts back to exactly ``angle``."""
    exact = math.degrees(angle)
    for digits in (6, 9, 12):
        short = round(exact, digits)
        if math.radians(short) == angle:
            return short
    return exact
