"""Envelope of a moving profile: the conjugate profile of Eq. 5, for any planar motion.

Symbols, frames, signs and units
--------------------------------
* A profile segment is given in the moving (tooth) frame r by its point p(u) and unit normal n(u)
  pointing out of the moving body's material, u its parameter (see :mod:`strainwave.geometry.curves`).
* A motion (:mod:`strainwave.drive.kinematics`) places frame r in the fixed frame g at parameter phi (rad):
  P(u, phi) = Rot(Phi) p(u) + o(phi), Rot turning from the y axis towards x (the sense of Eq. 5).
* Lengths are mm, angles rad. Points returned are in frame g.

The envelope condition
----------------------
Eq. 5's Jacobian condition dP/du x dP/dphi = 0 says that the velocity of the profile point is
tangent to the profile. With dRot/dPhi = Rot J, J = [[0, 1], [-1, 0]], it reads

    f(u, phi) = Phi'(phi) c(u) + n_x(u) a(phi) + n_y(u) b(phi) = 0,
    c = n_x p_y - n_y p_x,    (a, b) = Rot(Phi)^T o'(phi).

f is a sum of three products of a function of u and a function of phi, so it is evaluated on a whole
(u, phi) grid as one small matrix product. Its zero set has several branches per segment (one FS point
meets the CS at several phi, and the FS involute is conjugate almost all at once at one phi), so the
solver does not run one Newton iteration per point: it traces every branch of f = 0 on the grid by
marching squares (contourpy) and then moves every vertex exactly onto f = 0 along the grid edge it
lies on (a safeguarded bracketed root solve, :mod:`strainwave.meshing.roots`, in phi at fixed u, or in u
at fixed phi) to machine precision. Each
branch comes back with the exact points, the envelope's unit tangent (the profile's tangent turned
by Phi: the envelope touches the profile) and normal, and the (u, phi) that made every point.

The path of a sharp corner of the moving profile (the FS tip corner) is returned by
:func:`corner_path`; with the envelopes it bounds the swept region.

The closed form beside it: an involute moved by :class:`strainwave.drive.kinematics.GearPairMotion`
envelopes the involute of the mating gear (tests/test_envelope.py checks that to 1e-9 mm).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import contourpy

from strainwave.drive.kinematics import MotionState, joint_state, to_cs, vectors_to_cs
from strainwave.errors import ConvergenceError
from strainwave.geometry.segment_set import SegmentSet
from strainwave.meshing.roots import shifted_grid, solve_bracketed


@dataclass(frozen=True)
class Branch:
    """One traced branch of an envelope, or a corner path, in the fixed frame g.

    ``source`` names the moving segment (``"FS addendum"``) or ``"FS tip corner"``; ``u`` and ``phi``
    are the profile parameter and motion parameter of each point (u is NaN on a corner path);
    ``point``, ``tangent`` and ``normal`` are (n, 2) arrays, the normal pointing out of the moving
    body (into the enveloped body's material).
    """

    source: str
    u: np.ndarray
    phi: np.ndarray
    point: np.ndarray
    tangent: np.ndarray
    normal: np.ndarray


def _condition_terms(state: MotionState):
    """(Phi', a, b) of the envelope condition at each motion state."""
    c, s = state.rotation
    ox, oy = state.origin_rate[..., 0], state.origin_rate[..., 1]
    return state.turn_rate, c * ox - s * oy, s * ox + c * oy


def _profile_terms(profiles: SegmentSet, u, member):
    """(c, n_x, n_y) of the envelope condition at each u of its member of ``profiles``."""
    x, y, nx, ny = profiles.components(u, member)
    return nx * y - ny * x, nx, ny


def _node_roots(f_lo, f_hi, scale: float):
    """End values of the brackets contourpy found, a rounding-level value at a grid node read as its zero.

    A contour through a grid node comes with a bracket whose ends may share a sign by rounding
    (|f| ~ 1e-17); that node is the root. Anything larger without a sign change is an error.
    """
    f_lo, f_hi = f_lo.copy(), f_hi.copy()
    same = np.sign(f_lo) * np.sign(f_hi) > 0
    if np.any(same):
        lo_small = np.abs(f_lo) <= np.abs(f_hi)
        small = np.where(lo_small, np.abs(f_lo), np.abs(f_hi))
        if np.any(small[same] > 1e-12 * scale):
            raise ConvergenceError("envelope: a traced contour vertex lies on a grid edge without a sign change")
        f_lo[same & lo_small] = 0.0
        f_hi[same & ~lo_small] = 0.0
    return f_lo, f_hi


#: Quad columns without a crossing that separate two traced windows of a grid (fewer are traced through).
_WINDOW_GAP = 8


def _serial_lines(grid, x, y, mask) -> list:
    """contourpy's serial lines of ``grid == 0`` at coordinates (x, y), made with the arguments
    ``contourpy.contour_generator`` would give (its masked-array set-up costs more than the tracing here)."""
    rows, cols = grid.shape
    gen = contourpy.SerialContourGenerator(
        x, y, grid, mask, corner_mask=True, line_type=contourpy.LineType.Separate,
        fill_type=contourpy.FillType.OuterOffset, quad_as_tri=False, z_interp=contourpy.ZInterp.Linear,
        x_chunk_size=cols - 1, y_chunk_size=rows - 1)
    return gen.lines(0.0)


def _zero_lines(grid: np.ndarray, scale: float) -> list:
    """The lines of ``grid == 0`` in index coordinates (column, row), exactly as contourpy traces them on
    the whole grid, but traced only over the columns of quads the lines cross. ``scale`` is the largest
    |value| (not finite where some value is not: those are masked, as contourpy masks them).

    A line passes only through quads whose corners are not all on one side (contourpy's side: z > 0),
    so the runs of such quad columns hold every line. Runs further apart than ``_WINDOW_GAP`` are traced
    as one grid with a masked column between them: no line reaches a cut (its edge has no crossing),
    the quads keep their row-major order, and every vertex is interpolated from the same values and
    coordinates, so the lines and their order are the whole grid's (tests/test_envelope.py checks it).
    """
    rows, cols = grid.shape
    if not np.isfinite(scale):
        finite = np.isfinite(grid)
        x, y = np.meshgrid(np.arange(cols, dtype=float), np.arange(rows, dtype=float))
        return _serial_lines(grid, x, y, ~finite)
    above = grid > 0.0
    edge_flip = (above[1:] != above[:-1]).any(axis=0)
    crossed = np.flatnonzero((above[:, 1:] != above[:, :-1]).any(axis=0) | edge_flip[:-1] | edge_flip[1:])
    if not crossed.size:
        return []
    breaks = np.flatnonzero(crossed[1:] - crossed[:-1] > _WINDOW_GAP)
    starts = np.concatenate([[crossed[0]], crossed[breaks + 1]])
    ends = np.concatenate([crossed[breaks], [crossed[-1]]]) + 2       # point columns [start, end)
    # The windows' columns, each followed by one masked column (the next one, never traced) but the last.
    sizes = ends - starts + 1
    columns = (np.repeat(starts - np.concatenate([[0], np.cumsum(sizes)[:-1]]), sizes) + np.arange(sizes.sum()))[:-1]
    mask = None
    if starts.size > 1:
        cut = np.zeros(columns.size, dtype=bool)
        cut[np.cumsum(sizes)[:-1] - 1] = True
        mask = np.broadcast_to(cut, (rows, columns.size)).copy()
    x = np.empty((rows, columns.size))
    y = np.empty((rows, columns.size))
    x[:] = columns
    y[:] = np.arange(rows, dtype=float)[:, None]
    return _serial_lines(np.ascontiguousarray(grid[:, columns]), x, y, mask)


def _grouped(values, groups: np.ndarray, keys: np.ndarray, evaluate):
    """``evaluate(group, values[sel])`` for each group among ``groups[keys]``, gathered in place (one call
    when every open bracket belongs to one group, the common case)."""
    g = groups[keys]
    first = g[0]
    if (g == first).all():
        return evaluate(first, values)
    out = None
    for grp in np.unique(g):
        sel = g == grp
        part = evaluate(grp, values[sel])
        if out is None:
            out = np.empty(part.shape[:-1] + values.shape)
        out[..., sel] = part
    return out


def _grid_terms(jobs, motions, motion_of, grids, grid_of, grid_states) -> dict:
    """Each (motion, grid) pair's condition terms on its grid, once: {(motion, grid) index: terms}. The
    states not in ``grid_states`` are added to it, evaluated in one call where the motions allow
    (:func:`~strainwave.drive.kinematics.joint_state`: the sensitivity runs', two grids each)."""
    todo = {}           # the pairs whose states are not given: {(motion, grid) index: their key}
    for job, (_seg, mot, _n, given) in enumerate(jobs):
        if (id(mot), id(given)) not in grid_states:
            todo.setdefault((motion_of[job], grid_of[job]), (id(mot), id(given)))
    terms = {}
    if len(todo) > 1:
        joint = joint_state(motions, np.concatenate([grids[g] for _m, g in todo]),
                            np.concatenate([np.full(grids[g].size, m) for m, g in todo]))
        if joint is not None:
            joint_terms = _condition_terms(joint)
            at = 0
            for (m, g), key in todo.items():
                part = slice(at, at + grids[g].size)
                at = part.stop
                grid_states[key] = joint.part(part)
                terms[m, g] = tuple(t[part] for t in joint_terms)
    for job, (_seg, mot, _n, given) in enumerate(jobs):
        pair = (motion_of[job], grid_of[job])
        if pair not in terms:
            if (id(mot), id(given)) not in grid_states:
                grid_states[id(mot), id(given)] = mot.state(grids[grid_of[job]])
            terms[pair] = _condition_terms(grid_states[id(mot), id(given)])
    return terms


def envelope_batch(jobs, phi_grid=None, u_shift: float = 0.0, grid_states=None) -> list[list[Branch]]:
    """:func:`envelope` of several (segment, motion, u_count) ``jobs`` over one ``phi_grid`` at once, or
    of (segment, motion, u_count, phi_grid) jobs each over its own grid.

    Each job is traced on its own grid, then the vertices of every job are moved onto f = 0 by one
    bracketed solve in all (in phi at fixed u and in u at fixed phi) instead of two per job, and
    each distinct motion (by identity) is evaluated once per solver step (all of them in one
    evaluation where they allow it, :func:`~strainwave.drive.kinematics.joint_state`) and once on each grid. Every
    vertex gets the same arithmetic as when it is solved alone, so the branches equal :func:`envelope`'s.
    ``grid_states`` ({(id(motion), id(grid)): state}) may give the motions' states on the grids
    already evaluated; the ones evaluated here are added to it.
    """
    if not jobs:
        return []
    jobs = [job if len(job) == 4 else (*job, phi_grid) for job in jobs]

    def distinct(items):
        """The distinct objects among ``items`` (by identity) and each item's index among them."""
        seen, index = [], []
        for item in items:
            k = next((i for i, s in enumerate(seen) if s is item), None)
            if k is None:
                seen.append(item)
                k = len(seen) - 1
            index.append(k)
        return seen, index

    motions, motion_of = distinct([job[1] for job in jobs])
    segments, segment_of = distinct([job[0] for job in jobs])
    grids, grid_of = distinct([job[3] for job in jobs])
    grids = [np.asarray(g, dtype=float) for g in grids]
    grid_states = {} if grid_states is None else grid_states
    grid_terms = _grid_terms(jobs, motions, motion_of, grids, grid_of, grid_states)
    profiles = SegmentSet(segments)
    # Every job's u rows, and the profile terms on all of them at once.
    rows = [shifted_grid(segment.u_start, segment.u_end, u_count, u_shift) for segment, _mot, u_count, _g in jobs]
    row_terms = _profile_terms(profiles, np.concatenate(rows),
                               np.concatenate([np.full(u.size, segment_of[job]) for job, u in enumerate(rows)]))
    row_start = np.concatenate([[0], np.cumsum([u.size for u in rows])])
    # One grid buffer and one for its terms, reused by every job (fresh arrays of this size cost page
    # faults each time).
    scratch = np.empty(2 * max(u.size for u in rows) * max(g.size for g in grids))
    traced = []
    # Brackets of the two solves, one list entry per job: (job or motion, coefficients, ends, end values).
    p_rows, u_rows = [], []
    for job, u in enumerate(rows):
        phi = grids[grid_of[job]]
        c_u, nx_u, ny_u = (t[row_start[job]:row_start[job + 1]] for t in row_terms)
        k_phi, a_phi, b_phi = grid_terms[motion_of[job], grid_of[job]]
        # grid = outer(c, Phi') + outer(n_x, a) + outer(n_y, b), summed in that order.
        n = u.size * phi.size
        grid, term = scratch[:n].reshape(u.size, phi.size), scratch[n:2 * n].reshape(u.size, phi.size)
        np.multiply(c_u[:, None], k_phi, out=grid)
        np.multiply(nx_u[:, None], a_phi, out=term)
        grid += term
        np.multiply(ny_u[:, None], b_phi, out=term)
        grid += term
        scale = max(float(grid.max()), -float(grid.min()))          # max |grid|, NaN if any is NaN
        lines = [ln for ln in _zero_lines(grid, scale) if len(ln) >= 2]
        if not lines:
            traced.append(None)
            continue
        verts = np.concatenate(lines)
        col, row = verts[:, 0], verts[:, 1]
        on_row = np.abs(row - np.round(row)) < 1e-9         # vertex on an edge of fixed u: solve in phi
        # Vertices on a fixed-u edge: bracket [phi_j, phi_j+1].
        i = np.round(row[on_row]).astype(int)
        j = np.minimum(np.floor(col[on_row]).astype(int), phi.size - 2)
        p_rows.append((np.full(i.size, motion_of[job]), c_u[i], nx_u[i], ny_u[i], phi[j], phi[j + 1],
                       *_node_roots(grid[i, j], grid[i, j + 1], scale)))
        u_on_row = u[i]
        # Vertices on a fixed-phi edge: bracket [u_i, u_i+1].
        off = ~on_row
        j = np.round(col[off]).astype(int)
        i = np.minimum(np.floor(row[off]).astype(int), u.size - 2)
        u_rows.append((np.full(i.size, segment_of[job]), k_phi[j], a_phi[j], b_phi[j], u[i], u[i + 1],
                       *_node_roots(grid[i, j], grid[i + 1, j], scale)))
        traced.append((on_row, u_on_row, phi[j], [len(ln) for ln in lines]))

    def joined(rows):
        return [np.concatenate([r[n] for r in rows]) if rows else np.empty(0) for n in range(8)]

    m_idx, ci, xi, yi, *phi_brackets = joined(p_rows)
    s_idx, kj, aj, bj, *u_brackets = joined(u_rows)

    def f_phi(z, k):
        state = motions[0].state(z) if len(motions) == 1 else joint_state(motions, z, m_idx[k])
        if state is not None:
            kk, aa, bb = _condition_terms(state)
        else:
            kk, aa, bb = _grouped(z, m_idx, k, lambda m, zz: np.stack(_condition_terms(motions[m].state(zz))))
        return ci[k] * kk + xi[k] * aa + yi[k] * bb

    def f_u(z, k):
        cc, xx, yy = _profile_terms(profiles, z, s_idx[k])
        return cc * kj[k] + xx * aj[k] + yy * bj[k]

    # Both solves as one: brackets in phi first, then in u. The solver treats every bracket on its own,
    # so each root is the one its own solve finds; the open brackets stay in order, so a split point
    # separates the two kinds in each step.
    n_phi = phi_brackets[0].size

    def f_both(z, k):
        split = int(k.searchsorted(n_phi))
        out = np.empty(z.shape)
        if split:
            out[:split] = f_phi(z[:split], k[:split])
        if split < k.size:
            out[split:] = f_u(z[split:], k[split:] - n_phi)
        return out

    roots = solve_bracketed(f_both, *(np.concatenate(pair) for pair in zip(phi_brackets, u_brackets)),
                            indexed=True)
    phi_roots, u_roots = roots[:n_phi], roots[n_phi:]

    # Scatter the roots back to their jobs, then one state evaluation per motion.
    solved = []
    p_at = u_at = 0
    for job, t in enumerate(traced):
        if t is None:
            solved.append(None)
            continue
        on_row, u_on_row, phi_off, sizes = t
        n_on, n_off = int(on_row.sum()), int((~on_row).sum())
        u_out, phi_out = np.empty(on_row.size), np.empty(on_row.size)
        phi_out[on_row], u_out[on_row] = phi_roots[p_at:p_at + n_on], u_on_row
        u_out[~on_row], phi_out[~on_row] = u_roots[u_at:u_at + n_off], phi_off
        p_at, u_at = p_at + n_on, u_at + n_off
        solved.append((u_out, phi_out, sizes))
    out = [[] for _ in jobs]

    def place(mine, phi_all, state):
        """The branches of the jobs ``mine``: one profile and frame evaluation for all their points."""
        u_all = np.concatenate([solved[job][0] for job in mine])
        p_out, n_out = profiles.point_normal(u_all, np.concatenate([np.full(solved[job][0].size, segment_of[job])
                                                                     for job in mine]))
        point = to_cs(p_out, state)
        normal = vectors_to_cs(n_out, state)
        # The envelope touches the moving profile: its tangent is the profile's, turned by Phi.
        tangent = vectors_to_cs(np.stack([-n_out[:, 1], n_out[:, 0]], axis=-1), state)
        start = 0
        for job in mine:
            for size in solved[job][2]:
                sl = slice(start, start + size)
                start += size
                out[job].append(Branch(jobs[job][0].name, u_all[sl], phi_all[sl], point[sl], tangent[sl], normal[sl]))

    # One state evaluation for every job's points where the motions share one, else one per motion.
    done = [job for job, s in enumerate(solved) if s is not None]
    if len(motions) > 1 and done:
        phi_all = np.concatenate([solved[job][1] for job in done])
        joint = joint_state(motions, phi_all, np.concatenate([np.full(solved[job][1].size, motion_of[job])
                                                              for job in done]))
        if joint is not None:
            place(done, phi_all, joint)
            return out
    for m in range(len(motions)):
        mine = [job for job in done if motion_of[job] == m]
        if mine:
            phi_all = np.concatenate([solved[job][1] for job in mine])
            place(mine, phi_all, motions[m].state(phi_all))
    return out


def envelope(segment, motion, phi_grid, u_count: int, u_shift: float = 0.0) -> list[Branch]:
    """All branches of the envelope of ``segment`` moved by ``motion`` over ``phi_grid`` (rad).

    ``u_count`` rows of u span the segment (interior rows moved by ``u_shift`` steps, for grid tests);
    ``phi_grid`` must be increasing. Branches shorter than two points are dropped.
    """
    return envelope_batch([(segment, motion, u_count)], phi_grid, u_shift)[0]


def corner_path(corner, normals, motion, phi_grid, source: str = "FS tip corner", state=None) -> Branch:
    """Path of a sharp corner ``corner`` (tooth frame) over ``phi_grid``.

    ``normals`` is the pair of outward normals of the two segments that meet at the corner; the
    returned normal is their bisector (the corner has no normal of its own), the tangent is the
    direction of the corner's velocity. ``state`` may give the motion's state on ``phi_grid`` already.
    """
    phi = np.asarray(phi_grid, dtype=float)
    state = motion.state(phi) if state is None else state
    p = np.broadcast_to(np.asarray(corner, dtype=float), phi.shape + (2,))
    point = to_cs(p, state)
    # Velocity: Phi' Rot J p + o'.
    jp = np.array([corner[1], -corner[0]])
    vel = state.turn_rate[:, None] * vectors_to_cs(np.broadcast_to(jp, p.shape), state) + state.origin_rate
    tangent = vel / np.linalg.norm(vel, axis=-1, keepdims=True)
    bis = np.asarray(normals[0], dtype=float) + np.asarray(normals[1], dtype=float)
    bis = bis / np.linalg.norm(bis)
    normal = vectors_to_cs(np.broadcast_to(bis, p.shape), state)
    return Branch(source, np.full(phi.shape, np.nan), phi, point, tangent, normal)
