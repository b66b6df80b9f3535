"""The exaggerated-deviation view: micrometre deviations drawn on the millimetre profile.

Left: the CS addendum as E_A (the envelope of the FS addendum) at its true shape, and E_D (of the FS
dedendum) drawn off E_A by their signed normal distance times a stated factor. Right: the CS right
wall at its true shape and, along it, the FS tooth's closest approach over the quarter wave: the
clearance at each phi, drawn off the wall point nearest to the FS (the ``radius`` of
:class:`strainwave.meshing.contact.Clearance`) along the wall's normal into the space, times the
stated factor. The factors are chosen so that the largest deviation shows as about a quarter of the
panel and are printed in the titles; lengths in mm, deviations in um where printed.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from strainwave.outputs.figure_common import CS_COLOUR, PART_COLOURS, new_figure

UM = 1e3


def nice_factor(extent: float, deviation: float, share: float = 0.25) -> float:
    """A round factor (1, 2 or 5 times a power of ten) that shows ``deviation`` as ``share`` of ``extent``."""
    if not deviation > 0 or not extent > 0:
        return 1.0
    raw = share * extent / deviation
    power = 10 ** math.floor(math.log10(raw))
    return max(m * power for m in (1, 2, 5) if m * power <= raw)


def deviation_figure(ev) -> Figure:
    """E_A / E_D and the clearance along the CS flank, deviations exaggerated (see module doc)."""
    fig = new_figure(12.0, 6.2)
    ax_gap, ax_cl = fig.subplots(1, 2)
    d = ev.design.drive
    cs_name = d.mating_spline
    gap = ev.gap
    if gap.theta.size:
        s, c = np.sin(gap.theta), np.cos(gap.theta)
        e_a = np.column_stack([gap.radius_a * s, gap.radius_a * c])
        out = ev.wall.points(gap.theta)[1]                  # unit normals into the CS material
        extent = float(np.ptp(gap.radius_a))
        k = nice_factor(extent, float(np.max(np.abs(gap.distance))))
        # gap.distance = E_A - E_D along the normal into the CS material.
        e_d = e_a - (k * gap.distance)[:, None] * out
        ax_gap.plot(e_a[:, 0], e_a[:, 1], color=PART_COLOURS["FS addendum"], lw=2.0, gid="E_A",
                    label="$E_A$ (true shape)")
        ax_gap.plot(e_d[:, 0], e_d[:, 1], color=PART_COLOURS["FS dedendum"], lw=1.4, ls="--", gid="E_D exaggerated",
                    label=f"$E_D$: its normal distance from $E_A$ × {k:g}")
        a = ev.design.analysis
        contain, limit = a.containment_tolerance, a.gap_limit_modules * d.module
        band = e_a + k * contain * out
        ax_gap.plot(band[:, 0], band[:, 1], color="#b22222", lw=0.9, ls=":", gid="containment limit",
                    label=f"$E_D$ outside $E_A$ by the containment tolerance {contain * UM:g} µm (× {k:g}): beyond fails")
        band = e_a - k * limit * out
        ax_gap.plot(band[:, 0], band[:, 1], color="#ff7f0e", lw=0.9, ls=":", gid="gap limit",
                    label=f"$E_D$ inside $E_A$ by the gap limit {limit * UM:.3g} µm (× {k:g}): beyond fails")
        ax_gap.set_title(f"{cs_name} addendum: $E_D$ against $E_A$, normal deviations × {k:g}")
        ax_gap.set_aspect("equal")
        ax_gap.legend(loc="lower left", fontsize=8, framealpha=0.9)
    else:
        ax_gap.text(0.5, 0.5, f"E_A and E_D do not both reach the {cs_name} addendum", ha="center",
                    transform=ax_gap.transAxes)
    # The clearance along the CS flank, where the FS tooth reaches the CS tooth's radial zone.
    wall = ev.wall
    theta = np.linspace(0.0, ev.cs_tip_theta, 400)
    wall_pts, into_cs = wall.points(theta)
    ax_cl.plot(wall_pts[:, 0], wall_pts[:, 1], color=CS_COLOUR, lw=2.0, gid="cs wall", label=f"{cs_name} right wall (true shape)")
    right = ev.meshing.right
    keep = right.reaches & np.isfinite(right.clearance) & (right.radius <= float(wall.radius(0.0)))
    keep &= right.radius >= d.cs_tip_radius
    if np.any(keep):
        R, cl, phi = right.radius[keep], right.clearance[keep], right.phi[keep]
        th = np.array([wall.theta_at_radius(float(r)) for r in R])
        p, n_cs = wall.points(th)
        k2 = nice_factor(float(np.ptp(wall_pts[:, 1])), float(np.max(np.abs(cl))))
        shown = p - (k2 * cl)[:, None] * n_cs
        dots = ax_cl.scatter(shown[:, 0], shown[:, 1], c=np.degrees(phi), cmap="viridis", s=6, gid="clearance exaggerated",
                             label=f"FS closest approach: clearance × {k2:g} off the wall")
        fig.colorbar(dots, ax=ax_cl, label="φ (deg) of the FS tooth", shrink=0.6)
        i = int(np.argmax(cl))
        ax_cl.annotate(f"largest {cl[i] * UM:.2f} µm at φ = {math.degrees(phi[i]):.1f}°", shown[i], xytext=(0.04, 0.45),
                       textcoords="axes fraction", fontsize=8,   # inside the panel, left of the flank
                       bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="0.7", alpha=0.9),
                       arrowprops=dict(arrowstyle="-", lw=0.6, color="0.4"))
        ax_cl.set_title(f"clearance along the {cs_name} flank (right flank, φ in [0°, 90°]) × {k2:g}")
    ax_cl.set_aspect("equal")
    ax_cl.legend(loc="lower left", fontsize=8, framealpha=0.9)
    for a in (ax_gap, ax_cl):
        a.set_xlabel("$x_g$ (mm)")
        a.set_ylabel(f"$y_g$ (mm), from the {cs_name} centre")
    fig.suptitle("Exaggerated deviations: micrometres drawn on the true profile (factors in the titles)")
    return fig
