"""Several profile segments evaluated at once (no equations of their own: Eq. 1 is
:mod:`strainwave.geometry.generation`'s, the arcs and lines :mod:`strainwave.geometry.curves`').

The solvers move points of many segments at once (every vertex of every envelope, every end of every
conjugate stretch). Evaluating them segment by segment costs a few dozen small array operations per
segment and step; :class:`SegmentSet` evaluates points of any of its members in one pass: the rack
arcs' and lines' parameters are gathered per point, Eq. 1 runs once over all generated points, and
any other kind of segment (an S-curve, a spline, a modified flank) is evaluated by its own method.
Every value is computed by the members' own operations in the same order, so the results are the
members' own, bit for bit (tests/test_generation.py checks it).
"""

from __future__ import annotations

import numpy as np

from strainwave.geometry.curves import Arc, Line
from strainwave.geometry.generation import GeneratedSegment, rolled

#: How a member is evaluated: a rack arc or line rolled by Eq. 1, a plain arc or line, its own method.
_ROLLED_ARC, _ROLLED_LINE, _ARC, _LINE, _OWN = range(5)
#: By kind: the curve evaluated (0 arc, 1 line, 2 the segment's own method) and whether Eq. 1 follows.
_CURVE = np.array([0, 1, 0, 1, 2])
_ROLLS = np.array([True, True, False, False, False])


def _kind(segment) -> int:
    if type(segment) is GeneratedSegment:
        rack = segment.rack_segment
        return {Arc: _ROLLED_ARC, Line: _ROLLED_LINE}.get(type(rack), _OWN)
    return {Arc: _ARC, Line: _LINE}.get(type(segment), _OWN)


class SegmentSet:
    """``members`` evaluated together: ``components(u, member)`` is (x, y, n_x, n_y) of
    ``members[member].point_normal(u)`` at each u (1-D arrays of equal length)."""

    def __init__(self, members):
        self.members = tuple(members)
        self._kinds = np.array([_kind(s) for s in self.members], dtype=int)
        count = len(self.members)
        # Per-member parameters, gathered per point: arcs (centre, radius, normal sense), lines (start,
        # direction, the constant normal), generated segments (t/2, r2, r). Unused entries stay 0.
        self._arc = np.zeros((4, count))
        self._line = np.zeros((6, count))
        self._roll = np.zeros((3, count))
        for g, (seg, kind) in enumerate(zip(self.members, self._kinds)):
            curve = seg.rack_segment if kind in (_ROLLED_ARC, _ROLLED_LINE) else seg
            if kind in (_ROLLED_ARC, _ARC):
                self._arc[:, g] = (*curve.center, curve.radius, 1.0 if curve.convex else -1.0)
            elif kind in (_ROLLED_LINE, _LINE):
                x, y, nx, ny = curve.components(0.0)
                self._line[:, g] = (*curve.start, *curve.direction, nx, ny)
            if kind in (_ROLLED_ARC, _ROLLED_LINE):
                self._roll[:, g] = (seg.half_pitch, seg.pitch_radius, seg.neutral_radius)
        rolled_members = np.isin(self._kinds, (_ROLLED_ARC, _ROLLED_LINE))
        # One FS tooth's segments share t/2, r2 and r: then they are used as floats, as each member does.
        self._shared_roll = None
        if rolled_members.any():
            values = self._roll[:, rolled_members]
            if np.all(values == values[:, :1]):
                self._shared_roll = tuple(float(v) for v in values[:, 0])

    def components(self, u, member):
        u = np.asarray(u, dtype=float)
        member = np.asarray(member, dtype=int)
        kinds = self._kinds[member]
        first = int(kinds[0]) if kinds.size else _ARC
        if (kinds == first).all():
            return self._of_kind(first, u, member)
        # Mixed kinds: each kind of curve's coordinates, then Eq. 1 once over every rolled point.
        out = [np.empty(u.shape) for _ in range(4)]
        curve = _CURVE[kinds]
        for c in np.unique(curve):
            sel = curve == c
            for o, part in zip(out, self._curve(int(c), u[sel], member[sel])):
                o[sel] = part
        roll = _ROLLS[kinds]
        if roll.any():
            for o, part in zip(out, self._rolled(*(o[roll] for o in out), member[roll])):
                o[roll] = part
        return tuple(out)

    def point_normal(self, u, member):
        """Points and outward normals ((n, 2) arrays), as ``members[member].point_normal(u)``."""
        x, y, nx, ny = self.components(u, member)
        p, n = np.empty(np.shape(x) + (2,)), np.empty(np.shape(x) + (2,))
        p[..., 0], p[..., 1], n[..., 0], n[..., 1] = x, y, nx, ny
        return p, n

    def _of_kind(self, kind: int, u, member):
        x, y, nx, ny = self._curve(int(_CURVE[kind]), u, member)
        return self._rolled(x, y, nx, ny, member) if _ROLLS[kind] else (x, y, nx, ny)

    def _curve(self, curve: int, u, member):
        """(x, y, n_x, n_y) of the arcs (0), lines (1) or own-method segments (2) among the members."""
        if curve == 2:
            return self._own(u, member)
        if curve == 0:
            cx, cy, radius, sense = self._arc[:, member]
            c, s = np.cos(u), np.sin(u)
            return cx + radius * c, cy + radius * s, c * sense, s * sense
        sx, sy, dx, dy, nx, ny = self._line[:, member]
        return sx + u * dx, sy + u * dy, nx, ny

    def _rolled(self, x, y, nx, ny, member):
        half_pitch, pitch_radius, neutral_radius = self._shared_roll or self._roll[:, member]
        return rolled(half_pitch - x, -y, nx, ny, pitch_radius, neutral_radius)

    def _own(self, u, member):
        out = [np.empty(u.shape) for _ in range(4)]
        for g in np.unique(member):
            sel = member == g
            p, n = self.members[g].point_normal(u[sel])
            for o, part in zip(out, (p[..., 0], p[..., 1], n[..., 0], n[..., 1])):
                o[sel] = part
        return tuple(out)
