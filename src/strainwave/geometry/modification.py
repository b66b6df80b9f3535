"""The FS tooth as built: thinned and tip-relieved, exactly (design file ``[modification]``).

Both modifications turn each point of the FS right flank about the FS centre (0, -r) towards the
tooth axis, so every point keeps its radius rho and the tip corner stays on the tip circle r_aR:

* **thinning** by an arc length t on the FS pitch circle r2 (a tooth-thickness allowance): every flank
  point turned by eps = t / (2 r2);
* **tip relief** Delta over a height h: a further turn by delta(rho) / rho with
  delta(rho) = Delta ((rho - (r_aR - h)) / h)^2 for rho > r_aR - h, i.e. Delta of arc length along the
  circle rho removed at the tip circle, falling parabolically to zero h below it (normal to the flank
  that is Delta cos(angle between the flank and the radius)).

The modified flank is a :class:`ModifiedSegment` per generated segment: it evaluates the original
exactly and turns it, so exports and clearances never interpolate. Where the thinned tooth leaves the
space axis, a land on the root circle (``"FS root land (thinned FS)"``) closes the outline. The tip
land is rebuilt between the turned tip corners. Lengths mm, angles rad (rotation sense of
:func:`strainwave.geometry.curves.rotate`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from strainwave.errors import DesignError
from strainwave.geometry.curves import Arc, rotate

#: Name of the root land a thinned FS tooth gains between the space axis and its turned flank.
THINNED_ROOT = "FS root land (thinned FS)"


@dataclass(frozen=True)
class ModifiedSegment:
    """``base`` (a flank segment in the FS tooth frame) turned about (0, -r) by -(thinning + delta/rho)."""

    base: object
    neutral_radius: float
    thinning: float            #: eps (rad), the same for every point
    relief: float              #: Delta (mm of arc at the tip circle)
    relief_start: float        #: r_aR - h (mm): the relief is zero below this radius
    relief_height: float       #: h (mm)

    def __getattr__(self, name):
        # What the base was made from (rack segment, roll angle, pitch radius) stays readable.
        if name == "base":
            raise AttributeError(name)
        return getattr(self.base, name)

    @property
    def name(self) -> str:
        return self.base.name

    @property
    def u_start(self) -> float:
        return self.base.u_start

    @property
    def u_end(self) -> float:
        return self.base.u_end

    def _angle(self, rho):
        """Turn (rad, negative: towards the tooth axis) and its derivative d/d rho at radii ``rho``."""
        if not self.relief:
            return np.full_like(rho, -self.thinning), np.zeros_like(rho)
        x = np.clip((rho - self.relief_start) / self.relief_height, 0.0, None)
        delta, d_delta = self.relief * x * x, 2 * self.relief * x / self.relief_height
        return -(self.thinning + delta / rho), -(d_delta / rho - delta / rho**2)

    def _relative(self, u):
        p = self.base.point(u)
        p[..., 1] += self.neutral_radius
        return p

    def point(self, u) -> np.ndarray:
        p = self._relative(u)
        a, _ = self._angle(np.hypot(p[..., 0], p[..., 1]))
        out = rotate(p, a)
        out[..., 1] -= self.neutral_radius
        return out

    def tangent(self, u) -> np.ndarray:
        p, t0 = self._relative(u), self.base.tangent(u)
        rho = np.hypot(p[..., 0], p[..., 1])
        a, da = self._angle(rho)
        turned = rotate(p, a)
        # d/ds rotate(p, a(rho)) = rotate(t0, a) + a'(rho) (p . t0 / rho) (Y, -X), (X, Y) = rotate(p, a).
        rate = da * np.einsum("...i,...i->...", p, t0) / rho
        t = rotate(t0, a) + rate[..., None] * np.stack([turned[..., 1], -turned[..., 0]], axis=-1)
        return t / np.linalg.norm(t, axis=-1, keepdims=True)

    def normal(self, u) -> np.ndarray:
        t0, n0 = self.base.tangent(u), self.base.normal(u)
        # The base's normal is its tangent turned by +-90 deg; the modified normal keeps that side.
        side = np.sign(-t0[..., 1] * n0[..., 0] + t0[..., 0] * n0[..., 1])
        t = self.tangent(u)
        return side[..., None] * np.stack([-t[..., 1], t[..., 0]], axis=-1)

    def point_normal(self, u) -> tuple[np.ndarray, np.ndarray]:
        return self.point(u), self.normal(u)


def modified_fs(fs, thinning: float, relief: float = 0.0, relief_height: float | None = None):
    """The FS tooth ``fs`` (a :class:`strainwave.geometry.generation.FSTooth`) thinned by ``thinning``
    (rad, eps = t / (2 r2); negative thickens, as a thickness error does) and tip-relieved by ``relief``
    (mm) over ``relief_height`` (mm, radially below the tip circle); see the module doc."""
    if not thinning and not relief:
        return fs
    r, tip = fs.neutral_radius, fs.tip_radius
    height = relief_height if relief_height is not None else 1.0
    flank = [ModifiedSegment(s, r, thinning, relief, tip - height, height) for s in fs.flank]
    root = fs.flank[0].point(np.array(fs.flank[0].u_start))
    root_angle = math.atan2(float(root[0]), float(root[1]) + r)     # from the tooth axis, towards +x
    if thinning > 0:
        # Arc angles run from +x towards +y: the space-side end is at pi/2 - root_angle.
        start = math.pi / 2 - root_angle
        flank.insert(0, Arc(THINNED_ROOT, (0.0, -r), math.hypot(float(root[0]), float(root[1]) + r),
                            start, start + thinning, True))
    corner = tuple(float(c) for c in flank[-1].point(np.array(flank[-1].u_end)))
    alpha = math.atan2(corner[0], corner[1] + r)
    if alpha <= 0:
        raise DesignError("modification.fs_thickness_allowance",
                          "the thinned or relieved FS tooth has no tip land left (pointed tooth)")
    land = Arc(fs.tip_land.name, (0.0, -r), tip, math.pi / 2 - alpha, math.pi / 2 + alpha, True)
    return replace(fs, flank=tuple(flank), tip_land=land, corner=corner)
