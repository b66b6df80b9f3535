"""Figures and CSV curves of the drive as built (:mod:`strainwave.asbuilt.analysis`).

Each figure function takes an :class:`~strainwave.asbuilt.analysis.AsBuilt` and returns a matplotlib
figure; angles are drawn in arcseconds at the output, the wave-generator angle in degrees.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from strainwave.asbuilt import ARCSEC


def _figure(**kw):
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    return Figure(figsize=kw.get("size", (7.5, 4.2)), layout="constrained")


def backlash_map(result):
    """Backlash of every tooth against the generator angle (both flanks closed), arcsec."""
    t = result.turn
    fig = _figure()
    ax = fig.add_subplot()
    play = t.tooth_backlash * ARCSEC
    both = np.isfinite(play)
    shown = np.where(both, play, np.nan)
    # No tooth with both flanks closed (a zero-backlash pair touching each flank in its own zone):
    # an empty map, said in the title, with no colour scale to take from all-NaN data.
    low, top = (float(np.min(play[both])), float(np.percentile(play[both], 60))) if both.any() else (0.0, 1.0)
    im = ax.imshow(shown.T, aspect="auto", origin="lower", cmap="viridis", vmin=low, vmax=max(top, low),
                   extent=(0, 360, -0.5, shown.shape[1] - 0.5))
    fig.colorbar(im, ax=ax, label="tooth backlash (arcsec); blank: a flank open")
    ax.set_xlabel("wave-generator angle (deg)")
    ax.set_ylabel("FS tooth number")
    ax.set_title("Backlash of every tooth (delta+ - delta-)" if both.any() else
                 "Backlash of every tooth: none measured (no tooth closes on both flanks)")
    return fig


def transmission_error(result):
    """TE+ and TE- over one generator turn and the drive side's spectrum."""
    t = result.turn
    fig = _figure(size=(7.5, 6.0))
    ax, sp = fig.subplots(2, 1)
    deg = np.degrees(t.psi)
    ax.plot(deg, t.drive * ARCSEC, label="drive side TE+ (first pair closing forward)")
    ax.plot(deg, t.reverse * ARCSEC, label="reverse side TE-")
    ax.fill_between(deg, t.reverse * ARCSEC, t.drive * ARCSEC, alpha=0.15, label="dead band (backlash)")
    ax.set_xlabel("wave-generator angle (deg)")
    ax.set_ylabel("output angle - ideal (arcsec)")
    ax.legend(fontsize=8)
    spec = 2 * np.abs(np.fft.rfft(t.drive - t.drive.mean())) / t.drive.size * ARCSEC
    orders = np.arange(spec.size)
    sp.stem(orders[1:], spec[1:], markerfmt=" ", basefmt=" ")
    sp.set_xlabel("order per wave-generator turn")
    sp.set_ylabel("TE+ amplitude (arcsec)")
    return fig


def engaged_teeth(result):
    t = result.turn
    fig = _figure()
    ax = fig.add_subplot()
    deg = np.degrees(t.psi)
    ax.step(deg, t.engaged_plus, where="mid", label="drive side")
    ax.step(deg, t.engaged_minus, where="mid", label="reverse side")
    ax.set_xlabel("wave-generator angle (deg)")
    ax.set_ylabel(f"teeth within {t.engaged_clearance * 1e3:g} um of contact")
    ax.legend()
    return fig


def sections(result):
    """Smallest flank clearance and suggested FS relief of each face-width section (um)."""
    fig = _figure()
    ax = fig.add_subplot()
    z = [s["z_mm"] for s in result.sections]
    ax.plot(z, [s["min_clearance_um"] for s in result.sections], "o-",
            label="smallest clearance (negative: interference)")
    ax.plot(z, [s["suggested_relief_um"] for s in result.sections], "s--",
            label="suggested FS relief (interference beyond the main section's)")
    main = next(s["z_mm"] for s in result.sections if s["main"])
    ax.axvline(main, color="0.5", lw=0.8, ls=":", label=f"main section z_main = {main:g} mm")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_xlabel("axial position z from the diaphragm (mm)")
    ax.set_ylabel("clearance / radial relief (um)")
    ax.set_title("Face-width sections: smallest clearance and suggested relief")
    ax.legend(fontsize=8)
    return fig


def load_per_tooth(result):
    f = np.asarray(result.load["forces_at_psi0_n"])
    fig = _figure()
    ax = fig.add_subplot()
    ax.bar(np.arange(f.size), f)
    ax.axhline(result.load["uniform_estimate_normal_n"], color="C3", lw=1,
               label="uniform estimate pi T / (Z_R L), L the mean lever")
    ax.set_xlabel("FS tooth number (generator at 0 deg)")
    ax.set_ylabel("normal load (N)")
    ax.set_title(f"Load per tooth at T = {result.load['torque_nm']:g} N m")
    ax.legend()
    return fig


def figures(result) -> list[tuple[str, object]]:
    """(name, figure function) of every as-built figure that has data."""
    out = [("asbuilt_backlash", backlash_map), ("asbuilt_transmission_error", transmission_error),
           ("asbuilt_engaged_teeth", engaged_teeth)]
    if result.sections:
        out.append(("asbuilt_sections", sections))
    if result.load.get("forces_at_psi0_n"):
        out.append(("asbuilt_load_per_tooth", load_per_tooth))
    return out


def write_curves(result, folder: Path) -> list[Path]:
    """CSV files of the turn curves and of the per-tooth backlash (arcsec; blank = open)."""
    t = result.turn
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    path = folder / "asbuilt_turn.csv"
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["wg_angle_deg", "te_drive_arcsec", "te_reverse_arcsec", "backlash_arcsec",
                    "engaged_drive", "engaged_reverse"])
        for k in range(t.psi.size):
            w.writerow([f"{math.degrees(t.psi[k]):.6f}", f"{t.drive[k] * ARCSEC:.6f}", f"{t.reverse[k] * ARCSEC:.6f}",
                        f"{t.backlash[k] * ARCSEC:.6f}", int(t.engaged_plus[k]), int(t.engaged_minus[k])])
    paths.append(path)
    path = folder / "asbuilt_tooth_backlash.csv"
    play = t.tooth_backlash * ARCSEC
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["wg_angle_deg"] + [f"tooth_{j}" for j in range(play.shape[1])])
        for k in range(t.psi.size):
            w.writerow([f"{math.degrees(t.psi[k]):.6f}"] + ["" if not np.isfinite(v) else f"{v:.5f}" for v in play[k]])
    paths.append(path)
    if result.sections:
        path = folder / "asbuilt_sections.csv"
        keys = list(result.sections[0])
        with path.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(keys)
            for s in result.sections:
                w.writerow(["" if s[k] is None else s[k] for k in keys])      # blank: not measured
        paths.append(path)
    return paths


def write_figures(result, folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, function in figures(result):
        fig = function(result)
        for ext in ("png", "svg"):
            path = folder / f"{name}.{ext}"
            fig.savefig(path, dpi=120)
            paths.append(path)
    return paths
