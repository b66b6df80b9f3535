"""Outlines traced into contours of vertices and bulges within the chord tolerance.

Exact lines and arcs stay exact (a bulge is an exact circular arc in DXF LWPOLYLINE and SVG paths
alike); generated profiles become chords chosen by bisection on their actual deviation from the
computed profile, so that no point of the computed profile is farther than the chord tolerance from
the drawing; the achieved largest deviation is reported. The same vertices feed the DXF and the SVG.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, replace

import numpy as np

from strainwave.errors import GeometryError
from strainwave.geometry.curves import Arc, Line
from strainwave.outputs.drawings.options import DrawingOptions
from strainwave.outputs.drawings.outlines import PartOutline, Piece

#: Largest gap (mm) accepted between consecutive pieces of an outline: anything larger is a bug.
_JOIN_TOLERANCE = 1e-7


@dataclass(frozen=True)
class Contour:
    """A traced outline: ``vertices`` (n, 2) and ``bulges`` (n,) in the part's frame (mm).

    ``bulges[i]`` is tan(sweep / 4) of the span from vertex i to i + 1 (0: a straight span; the last
    one closes a closed contour), in the unstretched frame: with ``stretch`` != 1 the x coordinates of
    the vertices are already stretched and every arc span is the stretched circle, an ellipse.
    ``deviation`` is the largest measured distance (mm) of the computed profile from its chords;
    ``chords`` counts the spans that approximate generated profiles.
    """

    part: str
    title: str
    vertices: np.ndarray
    bulges: np.ndarray
    closed: bool
    stretch: float
    deviation: float
    chords: int
    pitch_radius: float | None = None
    frame: str = ""

    def spans(self):
        """(start, end, bulge) of every span, closing span included."""
        n = len(self.vertices)
        last = n if self.closed else n - 1
        for i in range(last):
            yield self.vertices[i], self.vertices[(i + 1) % n], float(self.bulges[i])


def _chord_deviation(segment, a, b, probes: int):
    """Largest distance of the segment's points on (a, b) from the chord between its ends, per interval."""
    s = np.linspace(0.0, 1.0, probes + 2)[1:-1]
    u = a[:, None] + (b - a)[:, None] * s
    p = segment.point(u)
    pa, pb = segment.point(a), segment.point(b)
    d = (pb - pa)[:, None, :]
    w = p - pa[:, None, :]
    length2 = np.maximum(np.sum(d * d, axis=-1), 1e-300)
    t = np.clip(np.sum(w * d, axis=-1) / length2, 0.0, 1.0)
    return np.max(np.linalg.norm(w - t[..., None] * d, axis=-1), axis=1)


def chord_parameters(segment, tolerance: float, probes: int = 32) -> tuple[np.ndarray, float]:
    """Parameters of the chord ends on ``segment``: bisect every chord whose measured deviation from
    the segment exceeds ``tolerance``. Returns (u values from u_start to u_end, largest deviation)."""
    a, span = segment.u_start, segment.u_end - segment.u_start
    s = np.linspace(0.0, 1.0, 5)          # fractions of the parameter range (u may run downwards)
    for _ in range(60):
        u = a + span * s
        dev = _chord_deviation(segment, u[:-1], u[1:], probes)
        bad = dev > tolerance
        if not np.any(bad):
            return u, float(dev.max())
        s = np.sort(np.concatenate([s, 0.5 * (s[:-1] + s[1:])[bad]]))
    raise GeometryError(f"{segment.name}: the chords do not converge to {tolerance} mm")


def _trace_piece(piece: Piece, tolerance: float, probes: int):
    """(vertices, bulges, probes per span, deviation, chords) of one piece in traversal order (mirror
    and reverse applied). The probes of a span are points of the computed profile inside it."""
    seg = piece.segment
    if isinstance(seg, (Arc, Line)):
        u = np.array([seg.u_start, seg.u_end])
        b = np.array([math.tan((seg.u_end - seg.u_start) / 4.0) if isinstance(seg, Arc) else 0.0, 0.0])
        dev, chords = 0.0, 0
    else:
        u, dev = chord_parameters(seg, tolerance, probes)
        b = np.zeros(len(u))
        chords = len(u) - 1
    v = seg.point(u)
    s = np.linspace(0.0, 1.0, probes + 2)[1:-1]
    inner = seg.point(u[:-1, None] + (u[1:] - u[:-1])[:, None] * s)          # (spans, probes, 2)
    if piece.mirror:
        v, inner, b = v * [-1.0, 1.0], inner * [-1.0, 1.0], -b
    if piece.reverse:
        # Span i of the reversed chain is span n-2-i of the original run backwards.
        v, inner = v[::-1], inner[::-1, ::-1]
        b = np.concatenate([-b[:-1][::-1], [0.0]])
    return v, b, inner, dev, chords


def _span_circle(p0, p1, bulge: float):
    """(centre, radius, start angle, signed sweep) of an arc span (angles rad, counter-clockwise)."""
    sweep = 4.0 * math.atan(bulge)
    chord = p1 - p0
    half = 0.5 * float(np.linalg.norm(chord))
    radius = half / abs(math.sin(sweep / 2.0))
    # The centre lies off the chord's midpoint, to the left of p0 -> p1 for a counter-clockwise arc
    # of less than half a turn.
    left = np.array([-chord[1], chord[0]]) / (2.0 * half)
    centre = 0.5 * (p0 + p1) + left * radius * math.cos(sweep / 2.0) * math.copysign(1.0, sweep)
    return centre, radius, math.atan2(p0[1] - centre[1], p0[0] - centre[0]), sweep


def span_points(p0, p1, bulge: float, count: int) -> np.ndarray:
    """``count`` points along the span from p0 to p1 (a chord, or the arc of that bulge), ends included."""
    s = np.linspace(0.0, 1.0, count)
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    if bulge == 0.0:
        return p0 + s[:, None] * (p1 - p0)
    centre, radius, a0, sweep = _span_circle(p0, p1, bulge)
    a = a0 + s * sweep
    return centre + radius * np.column_stack([np.cos(a), np.sin(a)])


def distance_to_span(points, p0, p1, bulge: float) -> np.ndarray:
    """Distance of each of ``points`` from the span from p0 to p1 (the chord, or the arc of that bulge)."""
    points, p0, p1 = np.asarray(points, float), np.asarray(p0, float), np.asarray(p1, float)
    ends = np.minimum(np.linalg.norm(points - p0, axis=-1), np.linalg.norm(points - p1, axis=-1))
    if bulge == 0.0:
        d = p1 - p0
        t = np.clip((points - p0) @ d / max(float(d @ d), 1e-300), 0.0, 1.0)
        return np.linalg.norm(points - p0 - t[:, None] * d, axis=-1)
    centre, radius, a0, sweep = _span_circle(p0, p1, bulge)
    w = points - centre
    # Angle from the arc's start in its sense of sweep: inside the arc when within [0, |sweep|].
    a = (np.arctan2(w[:, 1], w[:, 0]) - a0) * math.copysign(1.0, sweep) % (2 * math.pi)
    on_arc = np.abs(np.linalg.norm(w, axis=-1) - radius)
    return np.where(a <= abs(sweep), on_arc, ends)


def _merged_bulges(p0, p1, p2, b01: float, b12: float) -> list[float]:
    """Candidate bulges of one span from p0 to p2 replacing the spans p0 p1 (bulge b01) and p1 p2:
    the chord when both are straight; else the arc through the three points and the arcs of each
    neighbour's radius (a tiny span beside a round is absorbed by the round)."""
    if b01 == 0.0 and b12 == 0.0:
        return [0.0]
    out = [_three_point_bulge(p0, p1, p2)]
    half = 0.5 * float(np.linalg.norm(p2 - p0))
    for q0, q1, bulge in ((p0, p1, b01), (p1, p2, b12)):
        if bulge != 0.0:
            radius = _span_circle(q0, q1, bulge)[1]
            if half < radius:
                out.append(math.copysign(math.tan(math.asin(half / radius) / 2.0), bulge))
    return out


def _three_point_bulge(p0, p1, p2) -> float:
    """Bulge of the arc from p0 through p1 to p2 (0 when they are collinear)."""
    a, b = np.asarray(p1, float) - p0, np.asarray(p2, float) - p0
    cross = a[0] * b[1] - a[1] * b[0]
    if abs(cross) <= 1e-15 * (np.dot(a, a) + np.dot(b, b)):
        return 0.0
    # The inscribed angle at p1 over the chord p0 p2 is pi - sweep / 2.
    inscribed = math.atan2(abs(cross), float(np.dot(p0 - np.asarray(p1), np.asarray(p2) - p1)))
    return math.copysign(math.tan((math.pi - inscribed) / 2.0), cross)


def merge_short_spans(v, b, probes, closed: bool, tolerance: float, shortest: float):
    """Merge every span shorter than ``shortest`` with a neighbour where the merged span (a chord when
    both are straight, else the arc through the three vertices) keeps every probe point of the
    computed profile within ``tolerance``. Shortest spans first; returns (v, b, largest deviation of
    the merged spans). Tiny pieces (a root land of 15 nm between two rounds) vanish this way, kinks
    and spans that carry real shape stay."""
    n = len(b) if closed else len(b) - 1                # spans; span i runs from vertex i to i + 1
    nxt = [(i + 1) % len(v) for i in range(len(v))]
    prv = [(i - 1) % len(v) for i in range(len(v))]
    alive = np.ones(len(v), bool)
    b = b.copy()
    pts = {i: probes[i] for i in range(n)}
    dev = 0.0

    def length(i):
        return float(np.linalg.norm(v[nxt[i]] - v[i]))

    queue = [(length(i), i) for i in range(n) if length(i) < shortest]
    heapq.heapify(queue)
    last = len(v) - 1
    while queue:
        size, i = heapq.heappop(queue)
        if not alive[i] or size != length(i):
            continue                                     # merged away, or queued before a merge
        # Merge span j with the span after it, for j the span before i or i itself; the ends of an
        # open contour stay.
        options = [j for j in (prv[i], i) if closed or (j != last and nxt[j] != last and not (j == prv[i] and i == 0))]
        options.sort(key=lambda j: length(j) + length(nxt[j]))
        for j in options:
            k, m = nxt[j], nxt[nxt[j]]
            probe = np.concatenate([pts[j], pts[k], v[k][None]])
            d, bulge = min((float(distance_to_span(probe, v[j], v[m], c).max()), c)
                           for c in _merged_bulges(v[j], v[k], v[m], b[j], b[k]))
            if d <= tolerance:
                alive[k] = False
                nxt[j], prv[m] = m, j
                b[j], pts[j] = bulge, probe
                dev = max(dev, d)
                if length(j) < shortest:
                    heapq.heappush(queue, (length(j), j))
                break
    keep = np.flatnonzero(alive)
    return v[keep], b[keep], dev


def trace(outline: PartOutline, options: DrawingOptions = DrawingOptions()) -> Contour:
    """Trace every period of ``outline`` into one :class:`Contour` (see module doc)."""
    verts, bulges, probes = [], [], []
    deviation, chords = 0.0, 0
    for piece in outline.pieces:
        v, b, inner, dev, n = _trace_piece(piece, options.chord_tolerance, options.probes)
        deviation, chords = max(deviation, dev), chords + n
        if verts:
            gap = float(np.linalg.norm(verts[-1][-1] - v[0]))
            if gap > _JOIN_TOLERANCE:
                raise GeometryError(f"{outline.part}: pieces do not join ({gap:.3g} mm before {piece.segment.name})")
            verts[-1], bulges[-1] = verts[-1][:-1], bulges[-1][:-1]
        verts.append(v)
        bulges.append(b)
        probes.append(inner)
    period = np.concatenate(verts)
    period_b = np.concatenate(bulges)
    period_probes = np.concatenate(probes)
    # Placed without the stretch: bulges are arcs of the unstretched frame; the stretch comes last.
    flat = replace(outline, stretch=1.0)
    all_v, all_b, all_p = [], [], []
    for k in range(outline.first, outline.first + outline.count):
        p, _ = flat.place(period, None, k)
        q, _ = flat.place(period_probes.reshape(-1, 2), None, k)
        if all_v:
            # Consecutive periods share their end and start vertex: keep it once, with the bulge of
            # the span that leaves it (the next period's first; the last vertex of a period has none).
            all_v[-1], all_b[-1] = all_v[-1][:-1], all_b[-1][:-1]
        all_v.append(p)
        all_b.append(period_b)
        all_p.append(q.reshape(period_probes.shape))
    v, b, inner = np.concatenate(all_v), np.concatenate(all_b), np.concatenate(all_p)
    if outline.closed:
        if np.linalg.norm(v[-1] - v[0]) > _JOIN_TOLERANCE:
            raise GeometryError(f"{outline.part}: the outline does not close")
        # Drop the repeated first vertex; the bulge before it becomes the closing span's.
        v, b = v[:-1], b[:-1]
    v, b, merged = merge_short_spans(v, b, inner, outline.closed, options.chord_tolerance, options.chord_tolerance)
    v = v * [outline.stretch, 1.0]
    return Contour(outline.part, outline.title, v, b, outline.closed, outline.stretch, max(deviation, merged),
                   chords * outline.count, outline.pitch_radius, outline.frame)


def circle_of_span(p0, p1, bulge: float, stretch: float):
    """(centre, radius, start angle, end angle) in the unstretched frame, angles (rad) counter-clockwise."""
    from ezdxf.math import bulge_to_arc
    scale = np.array([1.0 / stretch, 1.0])
    a, b = p0 * scale, p1 * scale
    if bulge < 0:
        # bulge_to_arc describes the arc counter-clockwise: a clockwise span is the same arc backwards.
        a, b, bulge = b, a, -bulge
    centre, start, end, radius = bulge_to_arc(tuple(a), tuple(b), bulge)
    return np.array([centre.x, centre.y]), radius, start, end
