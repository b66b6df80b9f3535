"""Wave generators, one module each, behind one interface (:mod:`.base`), and their registry.

Adding a generator = adding a module with ``TYPE``, ``KEYS``, ``REQUIRED``, ``DEFAULT_KINEMATICS``,
``spec_from_table`` and a spec class (see :mod:`.base`), and listing it in :data:`MODULES`.
"""

from __future__ import annotations

import importlib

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
