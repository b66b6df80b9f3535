"""The clearance the figures draw: the nearest-point distance between the FS outline and the CS,
checked against a brute-force distance to a dense polyline of the wall and, near contact, against the
first-order clearance solved over the outline (the two must agree where the gap is small)."""

import math

import numpy as np
import pytest

from strainwave.drive.kinematics import to_cs
from strainwave.meshing.contact import WALL_SEARCH, outline_clearance, solid_clearance


def _polyline_distance(wall, tip_theta, points):
    """Distance from each point to a polyline of the wall at 0.1 um spacing (|t| <= tip_theta)."""
    t = np.linspace(-tip_theta, tip_theta, 800001)
    r = wall.radius(np.abs(t))
    W = np.stack([r * np.sin(t), r * np.cos(t)], axis=1)
    out = np.empty(len(points))
    for j, q in enumerate(points):
        i = int(np.argmin(np.hypot(*(W - q).T)))
        best = math.inf
        for a, b in ((W[max(i - 1, 0)], W[i]), (W[i], W[min(i + 1, len(W) - 1)])):
            ab = b - a
            u = np.clip(np.dot(q - a, ab) / max(np.dot(ab, ab), 1e-300), 0.0, 1.0)
            best = min(best, float(np.hypot(*(q - a - u * ab))))
        out[j] = best
    return out


def test_exact_wall_distance_is_the_nearest_point_distance(example):
    ev = example
    half = math.pi / ev.design.drive.circular_spline_teeth
    rng = np.random.default_rng(7)
    phi = np.radians(rng.uniform(-90.0, 90.0, 6))
    P = to_cs(ev.samples.points[None], ev.motion.state(phi).per_point()).reshape(-1, 2)
    th, R = np.abs(np.arctan2(P[:, 0], P[:, 1])), np.hypot(P[:, 0], P[:, 1])
    over = (th < ev.cs_tip_theta) & (R >= ev.wall.tip_radius)
    Q = np.stack([R[over] * np.sin(th[over]), R[over] * np.cos(th[over])], axis=1)
    Q = Q[rng.choice(len(Q), 60, replace=False)]
    exact = solid_clearance(ev.wall, ev.cs_tip_theta, half, Q, exact=WALL_SEARCH)
    tip = ev.wall.tip_radius
    corner = np.hypot(Q[:, 0] - tip * math.sin(ev.cs_tip_theta), Q[:, 1] - tip * math.cos(ev.cs_tip_theta))
    sign = np.sign(ev.wall.radius(np.arctan2(Q[:, 0], Q[:, 1])) - np.hypot(*Q.T))
    brute = sign * np.minimum(_polyline_distance(ev.wall, ev.cs_tip_theta, Q), corner)
    assert np.max(np.abs(exact - brute)) < 5e-8          # the polyline's own error is ~1e-8 at the kinks
    first = solid_clearance(ev.wall, ev.cs_tip_theta, half, Q)
    assert np.max(first - exact) > 1e-3                   # the first-order estimate is far off deep in the space


def test_nearest_clearance_agrees_with_the_outline_clearance_near_contact(example):
    ev = example
    right, left = ev.nearest_clearance()
    phi = ev.meshing.phi
    half = math.pi / ev.design.drive.circular_spline_teeth
    solved = outline_clearance(ev.samples, ev.motion, ev.wall, np.concatenate([phi, -phi]), ev.cs_tip_theta, half)
    nearest = np.concatenate([right, left])
    # They differ at second order in the gap (g^2 times the curvatures): ~1 nm at 0.1 um, 1e-9 nm at 10 nm.
    near, touching = np.abs(solved) < 1e-4, np.abs(solved) < 1e-5
    assert touching.sum() > 50
    assert np.max(np.abs(nearest[near] - solved[near])) < 3e-6
    assert np.max(np.abs(nearest[touching] - solved[touching])) < 5e-9
