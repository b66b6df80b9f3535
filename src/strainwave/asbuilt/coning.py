"""Sections across the face width of a cup or hat flexspline (references 3a).

A cup's wall bends about its diaphragm, so the radial deformation of the section at axial distance z
from the diaphragm is w_0(z) = w_0 z / z_main (US 9,534,681 claim 1; Liu's straight generatrix), z_main
the section the profile was designed at (``[drive] main_section``, the middle of the face by default).
The teeth span z in [cup_length, cup_length + face_width]: the rear face is nearest the diaphragm.
Each section meshes the same FS tooth (as built) with the CS built for the main section; at z_main
the section is the plane analysis itself.

The suggested longitudinal relief is, per section, the interference depth beyond the main section's
(radial micrometres to remove from the FS tooth there, docs/asbuilt.md); a relief cannot restore lost
contact, which is flagged with its clearance instead.
"""

from __future__ import annotations

import numpy as np


def section_positions(face, count: int) -> tuple[np.ndarray, float]:
    """(z of ``count`` sections evenly rear to front, with z_main among them, z_main) in mm from the
    diaphragm. z_main is added where the even spacing misses it (an even count, or a main_section off
    the spacing): every section's relief is measured against the main section's interference, so
    that section is always solved and a section's relief does not depend on how many others there are."""
    rear, width = face.cup_length, face.face_width
    main = face.main_section if face.main_section is not None else rear + width / 2
    if count == 1:
        return np.array([main]), main
    z = np.linspace(rear, rear + width, count)
    # An even spacing that lands on z_main up to rounding is snapped to it (the main flag is exact).
    z = np.where(np.abs(z - main) < 1e-9 * max(width, 1.0), main, z)
    return np.union1d(z, [main]), main


def relief_fit(z, relief, main) -> dict:
    """Least-squares relief (um) linear in |z - z_main| and parabolic in (z - z_main)^2, both faces."""
    z, relief = np.asarray(z, float), np.asarray(relief, float)
    u = np.abs(z - main)
    out = {"linear_um_per_mm": 0.0, "parabolic_um_per_mm2": 0.0}
    if np.any((u > 0) & (relief > 0)):
        out["linear_um_per_mm"] = float(np.dot(u, relief) / np.dot(u, u))
        out["parabolic_um_per_mm2"] = float(np.dot(u**2, relief) / np.dot(u**2, u**2))
    return out
