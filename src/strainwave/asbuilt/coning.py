"""Sections across the face width of a cup or hat flexspline (references 3a).

A cup's wall bends about its diaphragm, so the radial deformation of the section at axial distance z
from the diaphragm is w_0(z) = w_0 z / z_main (US 9,534,681 claim 1; Liu's straight generatrix), z_main
the section the profile was designed at (``[drive] main_section``, the middle of the face by default).
The teeth span z in [cup_length, cup_length + face_width]: the rear face is nearest the diaphragm.
Each section meshes the same FS tooth (as built) with the CS built for the main section; at z_main
the section is the plane analysis itself.

The suggested longitudinal relief is, per section, the interference depth beyond the main section's
(radial micrometres to remove from the FS tooth there, docs/asbuilt.md); a relief cannot restore lost
contact, which is flagged with its clearance instead. The relief is fitted per face, rear (z < z_main)
and front (z > z_main) apart, because the two faces differ: w_0(z) grows towards the front, so the
front meshes deeper and the rear shallower (on a cup the rear may need nothing and lose contact while
the front needs tens of micrometres). On each face, with u = |z - z_main| and x = u (a straight
relief, slope c um/mm) or x = u^2 (a crowned one, coefficient c um/mm^2), through zero at z_main,
c = sum x_i r_i / sum x_i^2: the normal equation of the least squares min_c sum (c x_i - r_i)^2 over
that face's sections (one unknown, no intercept).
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


#: (face, side of z_main it lies on): the rear face is nearest the diaphragm.
FACES = (("rear", -1.0), ("front", 1.0))
#: (shape, power of u = |z - z_main|, name of the fitted coefficient with its unit).
SHAPES = (("linear", 1, "slope_um_per_mm"), ("parabolic", 2, "coefficient_um_per_mm2"))


def relief_per_face(z_mm, relief_um, contact_lost, main_mm: float, edges_mm: tuple[float, float]) -> dict:
    """Suggested FS relief fitted per face through zero at z_main (module doc), flat keys per face:

    ``{face}_linear_slope_um_per_mm`` and ``{face}_parabolic_coefficient_um_per_mm2`` (the fits),
    ``{face}_{shape}_edge_relief_um`` (what the fit removes at that face's edge, ``edges_mm`` = (rear,
    front) z), ``{face}_{shape}_max_misfit_um`` (largest |fit - section relief| on the face), and
    ``{face}_section_count``, ``{face}_edge_z_mm``, ``{face}_needs_relief`` (a section of the face
    needs relief; else every fit is 0), ``{face}_contact_lost`` (a section of the face has lost
    contact, which no relief restores). ``face`` is rear or front; the main section is on neither."""
    z, relief = np.asarray(z_mm, float), np.asarray(relief_um, float)
    lost = np.asarray(contact_lost, bool)
    out = {}
    for (face, side), edge in zip(FACES, edges_mm):
        on = side * (z - main_mm) > 0
        u, r = np.abs(z[on] - main_mm), relief[on]
        needs = bool(np.any(r > 0))
        out.update({f"{face}_section_count": int(on.sum()), f"{face}_edge_z_mm": float(edge),
                    f"{face}_needs_relief": needs, f"{face}_contact_lost": bool(np.any(lost[on]))})
        for shape, power, coefficient in SHAPES:
            x = u**power
            # needs: some r_i > 0, so some x_i > 0 (u > 0 off the main section) and sum x_i^2 > 0.
            c = float(np.dot(x, r) / np.dot(x, x)) if needs else 0.0
            out[f"{face}_{shape}_{coefficient}"] = c
            out[f"{face}_{shape}_edge_relief_um"] = c * abs(edge - main_mm) ** power
            out[f"{face}_{shape}_max_misfit_um"] = float(np.max(np.abs(c * x - r), initial=0.0))
    return out
