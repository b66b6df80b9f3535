"""The paper's design checks, and the figures they are judged on.

The criteria (paper, "The design for the basic rack tooth profile", a-f, and the optimisation loop):

* FS tip thickness (arc thickness on the FS tip circle) >= 0.2 m;
* meshing area > 30 %: the meshing start over 90 deg (docs/readings.md, "Meshing area");
* the CS addendum enveloped by the FS addendum (E_A) contains the one enveloped by the FS dedendum
  (E_D), and the largest gap between them is within a limit: the paper prints 0.001 m, which its own
  example (0.0027 mm = 0.0075 m) breaks, so the limit is a setting read as 0.01 m by default
  (docs/readings.md, misprint 5);
* no interference and no edge contact (the FS tip corner forming part of the CS tooth);
* transition (round) radii R_a, R_f > 0.4 m;
* no undercut of the generated FS tooth.

The paper's recommended parameter ranges are warnings, never failures (docs/readings.md: they are a
starting box, not a law). The double-envelope gap is ill-conditioned, so it is reported with its
sensitivity to the neutral radius r and the deformation w_0 (+-0.1 %).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from strainwave.meshing.circular_spline import reach
from strainwave.meshing.roots import solve_bracketed


@dataclass(frozen=True)
class Check:
    """One design criterion, judged on a number.

    ``id`` is stable (JSON consumers key on it); ``value`` is the figure and ``limit`` the number it is
    held against, both in ``unit``; ``margin`` is how far the value is from flipping the verdict, in the
    same unit (positive inside, negative outside; None where the criterion has no continuous measure);
    ``rule`` says the criterion in words for people.
    """

    id: str
    name: str
    value: object
    limit: float | None
    margin: float | None
    passed: bool
    rule: str
    unit: str = ""
    note: str = ""

    def as_dict(self) -> dict:
        return {"id": self.id, "name": self.name, "value": self.value, "limit": self.limit,
                "margin": self.margin, "unit": self.unit, "passed": bool(self.passed), "rule": self.rule,
                "note": self.note}


def at_least(id: str, name: str, value: float, limit: float, unit: str, rule: str, strict: bool = False) -> Check:
    """A check value >= limit (> with ``strict``); margin value - limit."""
    ok = value > limit if strict else value >= limit
    return Check(id, name, value, limit, value - limit, bool(ok), rule, unit)


def at_most(id: str, name: str, value: float, limit: float, unit: str, rule: str) -> Check:
    """A check value <= limit; margin limit - value."""
    return Check(id, name, value, limit, limit - value, bool(value <= limit), rule, unit)


SMOOTH_ADDENDUM_SOURCES = ("FS addendum",)
ADDENDUM_SOURCES = SMOOTH_ADDENDUM_SOURCES + ("FS tip corner",)
DEDENDUM_SOURCES = ("FS dedendum",)


@dataclass(frozen=True)
class EnvelopeGap:
    """Signed normal distances between E_A and E_D on the CS addendum zone (mm, R in mm)."""

    addendum_outside: float        # largest distance of E_A outside E_D (>= 0)
    addendum_outside_radius: float
    dedendum_outside: float        # largest distance of E_D outside E_A (>= 0): 0 when E_A contains E_D
    dedendum_outside_radius: float
    radius_range: tuple            # R range (mm) over which both envelopes exist in the zone
    theta: np.ndarray              # sample polar angles (rad)
    radius_a: np.ndarray
    radius_d: np.ndarray
    distance: np.ndarray           # signed normal distance E_A - E_D at each theta (mm)


#: Rounding slack (mm) of the gap zone's edges: the samples placed on an edge (the envelopes' solved
#: crossings of r_aG and r_G) lie on it only to rounding, and must count as inside whichever side it
#: rounds to, or the extreme that sits on the edge moves to the next sample.
ZONE_SLACK = 1e-9


def _crossings(cand, radii, t_lo: float, t_hi: float) -> list[float]:
    """Polar angles (rad) in [t_lo, t_hi] at which a candidate's R(theta) crosses each of ``radii`` (mm).

    Each knot interval where R - r changes sign is one bracket, all solved at once by the safeguarded
    bracketed solver (converged or ConvergenceError).
    """
    t = cand.radius.x
    R = np.append(cand.radius.c[0], cand.radius(t[-1]))     # values at the knots
    out = []
    for r in radii:
        k = np.nonzero((np.diff(np.sign(R - r)) != 0) & (t[1:] >= t_lo) & (t[:-1] <= t_hi))[0]
        if not k.size:
            continue
        x = solve_bracketed(lambda th: cand.radius(th) - r, t[k], t[k + 1], R[k] - r, R[k + 1] - r)
        out.extend(x.tolist())
    return out


#: The zooming search of :func:`nearest_distance`: rounds and samples per round.
NEAREST_ROUNDS, NEAREST_POINTS = 6, 17


def nearest_distance(radius, theta, cands, first_order) -> np.ndarray:
    """Distance (mm) from each polar point (``radius``, ``theta``) to the outer curve of ``cands``
    (their largest R at each polar angle, :func:`~strainwave.meshing.circular_spline.reach`).

    The nearest point lies no further than the point on the same ray, so within an angle of about
    ``first_order`` (an estimate of the distance, mm) over R either side: that window is searched by
    NEAREST_ROUNDS rounds of NEAREST_POINTS samples, each zooming 8-fold on the best (to 4e-6 of the
    window: a micrometre gap is then exact to ~1e-17 mm where the curve is smooth and to its slope
    times 4e-12 mm on a kink).
    """
    radius, theta = np.asarray(radius, float), np.asarray(theta, float)
    spread = 2.0 * np.maximum(np.asarray(first_order, float), 1e-9) / radius + 1e-12
    lo, hi = theta - spread, theta + spread
    steps = np.linspace(0.0, 1.0, NEAREST_POINTS)
    px, py = radius * np.sin(theta), radius * np.cos(theta)
    best = np.full(theta.shape, np.inf)
    rows = np.arange(theta.size)
    for _ in range(NEAREST_ROUNDS):
        t = lo[:, None] + (hi - lo)[:, None] * steps
        r = reach(cands, t.ravel())[0].reshape(t.shape)
        d = np.hypot(px[:, None] - r * np.sin(t), py[:, None] - r * np.cos(t))
        d[~np.isfinite(r)] = np.inf
        i = np.argmin(d, axis=1)
        best = np.minimum(best, d[rows, i])
        h = (hi - lo) / (NEAREST_POINTS - 1)
        lo, hi = t[rows, i] - h, t[rows, i] + h
    return best


def envelope_gap(cands, r_low: float, r_high: float, count: int = 801,
                 addendum_sources=ADDENDUM_SOURCES) -> EnvelopeGap:
    """Compare E_A (the FS addendum's envelope; with ``addendum_sources`` = ADDENDUM_SOURCES also its
    tip corner's path) with E_D (FS dedendum) for R in [r_low, r_high].

    Rays are compared where the outer of the two envelopes (the CS profile there) lies in the zone
    [r_low, r_high], the CS addendum from r_aG to r_G; the inner one may lie below r_aG, and how far
    is then the gap. The radius reported with each extreme is the outer envelope's
    (docs/readings.md, "E_A and E_D"). "Outside" means further into the CS material (larger R along
    the ray). The samples' distance (``distance``) is the radial difference times the radial component
    of E_D's unit normal (first order); each extreme is then the exact nearest-point distance from the
    envelope measured to the other, on a fine local resample of the interpolants.
    """
    cand_a = [c for c in cands if c.source in addendum_sources]
    cand_d = [c for c in cands if c.source in DEDENDUM_SOURCES]
    if not cand_a or not cand_d:
        nan = float("nan")
        e = np.empty(0)
        return EnvelopeGap(nan, nan, nan, nan, (nan, nan), e, e, e, e)
    lo = max(0.0, min(c.theta_min for c in cand_a + cand_d))
    hi = max(c.theta_max for c in cand_a + cand_d)
    theta = np.linspace(lo, hi, count * 4)
    ra, _ = reach(cand_a, theta)
    rd, wd = reach(cand_d, theta)
    outer = np.maximum(ra, rd)
    zone = np.isfinite(ra) & np.isfinite(rd) & (outer >= r_low) & (outer <= r_high)
    if not np.any(zone):
        nan = float("nan")
        e = np.empty(0)
        return EnvelopeGap(nan, nan, nan, nan, (nan, nan), e, e, e, e)
    # Resample the zone, with every candidate's ends in it (an extreme often sits at a branch end).
    # The coarse zone is widened by one step and clipped again on the fine samples.
    step = theta[1] - theta[0]
    t_lo, t_hi = theta[zone].min() - step, theta[zone].max() + step
    # Exact samples where an extreme may sit: candidates' ends and their crossings of the zone's edges.
    ends = np.array([e for c in cand_a + cand_d for e in (c.theta_min, c.theta_max)]
                    + [t for c in cand_a + cand_d for t in _crossings(c, (r_low, r_high), t_lo, t_hi)])
    theta = np.unique(np.concatenate([np.linspace(t_lo, t_hi, count), ends[(ends >= t_lo) & (ends <= t_hi)]]))
    ra, wa = reach(cand_a, theta)
    rd, wd = reach(cand_d, theta)
    ok = np.isfinite(ra) & np.isfinite(rd)
    ok[ok] &= (np.maximum(ra[ok], rd[ok]) >= r_low - ZONE_SLACK) & (np.maximum(ra[ok], rd[ok]) <= r_high + ZONE_SLACK)
    theta, ra, rd, wa, wd = theta[ok], ra[ok], rd[ok], wa[ok], wd[ok]

    def signed(th):
        """Signed normal distance E_A - E_D (NaN where the outer one is outside the zone) and the outer R."""
        r_a, _ = reach(cand_a, th)
        r_d, w = reach(cand_d, th)
        sl = np.empty(th.shape)
        for k in np.unique(w):
            sel = w == k
            sl[sel] = cand_d[k].radius(th[sel], 1)
        both = np.isfinite(r_a) & np.isfinite(r_d)          # -inf where an envelope does not reach
        outer = np.maximum(r_a, r_d)
        both[both] &= (outer[both] >= r_low - ZONE_SLACK) & (outer[both] <= r_high + ZONE_SLACK)
        dist = np.full(th.shape, np.nan)
        dist[both] = (r_a[both] - r_d[both]) * r_d[both] / np.sqrt(r_d[both] ** 2 + sl[both] ** 2)
        return dist, np.maximum(r_a, r_d)

    dist, _ = signed(theta)

    def extreme(sign):
        """Largest signed nearest-point distance of one envelope outside the other (sign +1: E_A outside
        E_D, -1: E_D outside E_A): the best first-order sample, then a 32-fold resample between its
        neighbours and a 16-fold one between the best resample's neighbours, on which each point of the
        envelope measured gets its exact nearest-point distance to the other (:func:`nearest_distance`),
        signed by which lies further out along its ray.

        The extreme may sit on a kink of E_A or E_D (where their winning branch changes), so no
        smoothness is assumed.
        """
        k = int(np.argmax(sign * dist))
        cand_from, cand_to = (cand_a, cand_d) if sign > 0 else (cand_d, cand_a)

        def measured(local):
            """(angles, signed exact distances, outer R) at ``local`` where both envelopes are in the zone."""
            d_loc, r_loc = signed(local)
            ok = np.isfinite(d_loc)
            local, d_loc, r_loc = local[ok], d_loc[ok], r_loc[ok]
            r_from, _ = reach(cand_from, local)
            exact = nearest_distance(r_from, local, cand_to, np.abs(d_loc))
            return local, np.where(sign * d_loc >= 0, exact, -exact), r_loc

        lo, hi = theta[max(k - 1, 0)], theta[min(k + 1, len(theta) - 1)]
        local, value, r_loc = measured(np.unique(np.concatenate([np.linspace(lo, hi, 33),
                                                                  theta[max(k - 1, 0):k + 2]])))
        if not local.size:
            return 0.0, float("nan")
        # Then 16-fold finer between the best's neighbours: the 256-fold resample of the grid step, in
        # two stages (the exact distance is the costly part).
        j = int(np.argmax(value))
        fine, fine_value, fine_r = measured(np.linspace(local[max(j - 1, 0)], local[min(j + 1, local.size - 1)], 33))
        if fine.size and fine_value.max() > value[j]:
            i = int(np.argmax(fine_value))
            return max(0.0, float(fine_value[i])), float(fine_r[i])
        return max(0.0, float(value[j])), float(r_loc[j])

    a_out, a_r = extreme(1.0)
    d_out, d_r = extreme(-1.0)
    rr = np.concatenate([ra, rd])
    return EnvelopeGap(a_out, a_r, d_out, d_r, (float(rr.min()), float(rr.max())), theta, ra, rd, dist)


def recommended_ranges(design, rack_derived: dict) -> list[str]:
    """The paper's recommended ranges ("The selection of the main tooth profile parameters"), as warnings."""
    out = []
    d, rack = design.drive, design.tooth
    m = d.module

    def check(label, value, lo, hi, unit, why):
        if not (lo - 1e-12 <= value <= hi + 1e-12):
            out.append(f"{label} = {value:.4g}{unit} is outside the paper's recommended {lo:.4g}-{hi:.4g}{unit} ({why})")

    check("h_n / m", d.working_depth / m, 1.4, 1.6, "", "working depth")
    ratio = d.ratio
    if not hasattr(rack, "pressure_angle"):       # a tooth without a rack: the paper's ranges are the rack's
        return out
    a0 = math.degrees(rack.pressure_angle)
    if 100 <= ratio <= 150:
        check("a_0", a0, 15, 17, " deg", f"ratio {ratio:.0f} in 100-150")
    elif 50 <= ratio < 100:
        check("a_0", a0, 17, 20, " deg", f"ratio {ratio:.0f} in 50-100")
    else:
        out.append(f"ratio {ratio:.0f} is outside the paper's 50-150; it recommends no pressure angle there")
    if getattr(rack, "type", "") == "double-circular-arc":
        check("rho_a / m", rack.convex_radius / m, 1.4, 1.6, "", "convex radius")
        check("rho_f / rho_a", rack.concave_radius / rack.convex_radius, 1.0, 1.05, "", "concave radius")
        check("l_a / m", rack_derived["convex_center_offset_exact_mm"] / m, 0.70, 0.75, "", "convex centre offset")
        lf = rack_derived["concave_center_offset_exact_mm"] / m
        if not 0.70 <= lf <= 0.75:
            out.append(f"l_f / m = {lf:.4g} is outside the paper's 0.70-0.75 (the range fits l_a, not l_f as "
                       "the paper's own example measures it: docs/readings.md, misprint 6)")
        check("e_a / m", rack.convex_center_shift / m, 0.1, 0.3, "", "convex centre shift")
        check("e_f / m", rack.concave_center_shift / m, 0.1, 0.3, "", "concave centre shift")
    return out
