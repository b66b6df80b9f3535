"""Wave generators, one module each, behind one interface (:mod:`.base`), and their registry.

Adding a generator = adding a module with ``TYPE``, ``KEYS``, ``REQUIRED``, ``DEFAULT_KINEMATICS``,
``spec_from_table`` and a spec class (see :mod:`.base`), and listing it in :data:`MODULES`.
"""

from __future__ import annotations

import importlib
import math

#: The generator modules, in the order the documentation lists them.
MODULES = ("four_force", "two_roller", "cosine", "elliptical_cam", "fourier", "measured")


def registry() -> dict:
    """{type: module} of every wave generator."""
    out = {}
    for name in MODULES:
        module = importlib.import_module(f"strainwave.drive.generators.{name}")
        out[module.TYPE] = module
    return out


def generator_module(type_name: str):
    """The module of ``[wave_generator] type``, or None."""
    return registry().get(type_name)


def degrees_for_file(angle: float) -> float:
    """Degrees of ``angle`` (rad), as short as still converts back to exactly ``angle``."""
    exact = math.degrees(angle)
    for digits in (6, 9, 12):
        short = round(exact, digits)
        if math.radians(short) == angle:
            return short
    return exact
