"""The lowest point of an intersection of balls, exactly: the settler's feasible start.

At zero angles attachment ``i`` sits at ``c + b_i``, so a centre of mass ``c`` that keeps
every cable no longer than its length lies in the ball of radius ``L_i`` about ``a_i - b_i``;
the lowest such ``c`` is where :mod:`cablefk.physics.sim` starts settling. Any pose at all needs the
outer balls of eq. 6 (radius ``L_i + |b_i|`` about ``a_i``, :func:`outer_radii`) to meet.

Vectorised over samples, no solver: the candidates (ball bottoms, circle bottoms, three-sphere
points) are enumerated in closed form. Units SI (m).
"""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model.robot import Robot

FloatArray = NDArray[np.float64]

#: Absolute tolerance (m) of "inside a ball" when looking for a feasible start.
_BALL_TOL = 1e-9


def outer_radii(robot: Robot, lengths: ArrayLike) -> FloatArray:
    """Radii ``L_i + |b_i|`` (m) of the outer balls of eq. 6, ``(..., n)`` like ``lengths``.

    Every reachable centre of mass lies within ``L_i + |b_i|`` of anchor ``a_i`` (the EE in
    line with the cable); ``lengths`` are taken as given (validate them first).
    """
    return lengths + np.linalg.norm(robot.attachments, axis=1)


def lowest_point_in_balls(centres: ArrayLike, radii: ArrayLike) -> tuple[FloatArray, NDArray]:
    """Lowest point of the intersection of balls, exactly, vectorised over samples.

    The minimum of ``z`` over an intersection of balls in 3-D lies at the bottom of one ball,
    at the bottom of the circle where two spheres meet, or at a point where three meet; the
    function enumerates these candidates and keeps the lowest one inside every ball.

    Args:
        centres: ``(n, 3)`` or ``(m, n, 3)`` ball centres, m.
        radii: ``(n,)`` or ``(m, n)`` radii, m.

    Returns:
        ``(points, feasible)``: ``(m, 3)`` (or ``(3,)``) lowest points, NaN where the
        intersection is empty, and the ``(m,)`` (or scalar) bool ``feasible``.
    """
    r = np.asarray(radii, dtype=float)
    single = r.ndim == 1
    r = np.atleast_2d(r)
    c = np.broadcast_to(np.asarray(centres, dtype=float), r.shape + (3,))
    n = r.shape[1]
    cands = [c - r[..., None] * np.array([0.0, 0.0, 1.0])]
    if n >= 2:
        i, j = np.array(list(itertools.combinations(range(n), 2))).T
        cands.append(_circle_bottoms(c[:, i], r[:, i], c[:, j], r[:, j]))
    if n >= 3:
        i, j, k = np.array(list(itertools.combinations(range(n), 3))).T
        cands.append(_three_sphere_points(c[:, i], r[:, i], c[:, j], r[:, j], c[:, k], r[:, k]))
    pts = np.concatenate(cands, axis=1)  # (m, K, 3), NaN where a candidate does not exist
    gap = np.linalg.norm(pts[:, :, None, :] - c[:, None, :, :], axis=-1) - r[:, None, :]
    inside = np.all(gap <= _BALL_TOL, axis=-1) & np.all(np.isfinite(pts), axis=-1)
    z = np.where(inside, pts[..., 2], np.inf)
    best = np.argmin(z, axis=1)
    feasible = np.isfinite(z[np.arange(len(z)), best])
    out = np.where(feasible[:, None], pts[np.arange(len(z)), best], np.nan)
    return (out[0], bool(feasible[0])) if single else (out, feasible)


def _circle_bottoms(c1: FloatArray, r1: FloatArray, c2: FloatArray,
                    r2: FloatArray) -> FloatArray:
    """Lowest points of the circles where pairs of spheres meet (NaN where they do not)."""
    d_vec = c2 - c1
    d = np.linalg.norm(d_vec, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        nrm = d_vec / d[..., None]
        a = (d**2 + r1**2 - r2**2) / (2 * d)
        rho = np.sqrt(r1**2 - a**2)  # NaN where the spheres do not meet
        centre = c1 + a[..., None] * nrm
        down = np.array([0.0, 0.0, -1.0]) - nrm * (-nrm[..., 2:3])
        size = np.linalg.norm(down, axis=-1, keepdims=True)
        # A horizontal circle (vertical axis) is equally low everywhere: take any point on it.
        horiz = np.cross(nrm, [1.0, 0.0, 0.0])
        down = np.where(size > 1e-12, down / size, horiz / np.linalg.norm(horiz, axis=-1,
                                                                         keepdims=True))
    return centre + rho[..., None] * down


def _three_sphere_points(c1, r1, c2, r2, c3, r3) -> FloatArray:
    """Both points where triples of spheres meet, ``(m, 2 T, 3)``, NaN where they do not."""
    with np.errstate(invalid="ignore", divide="ignore"):
        ex = c2 - c1
        d = np.linalg.norm(ex, axis=-1)
        ex = ex / d[..., None]
        t = c3 - c1
        i = np.einsum("...k,...k->...", ex, t)
        ey = t - i[..., None] * ex
        j = np.linalg.norm(ey, axis=-1)
        ey = ey / j[..., None]
        ez = np.cross(ex, ey)
        x = (r1**2 - r2**2 + d**2) / (2 * d)
        y = (r1**2 - r3**2 + i**2 + j**2 - 2 * i * x) / (2 * j)
        z = np.sqrt(r1**2 - x**2 - y**2)
        base = c1 + x[..., None] * ex + y[..., None] * ey
        return np.concatenate([base + z[..., None] * ez, base - z[..., None] * ez], axis=1)


def default_start(robot: Robot, lengths: ArrayLike) -> tuple[FloatArray, NDArray, NDArray]:
    """Feasible rest starts: the lowest zero-angle pose with every cable within its length.

    At zero angles attachment ``i`` sits at ``c + b_i``, so ``c`` lies in the ball of radius
    ``L_i`` about ``a_i - b_i``. Also checks the necessary condition for any pose to exist: the
    balls of radius ``L_i + |b_i|`` about ``a_i`` meet (eq. 6).

    Args:
        robot: the robot.
        lengths: ``(n,)`` or ``(m, n)`` cable lengths, m (validated).

    Returns:
        ``(poses, has_start, possible)``: ``(m, 6)`` start poses (NaN rows without a start),
        ``(m,)`` bool a zero-angle start exists, ``(m,)`` bool the outer balls meet.
    """
    L = np.atleast_2d(robot.check_lengths(lengths))
    point, has_start = lowest_point_in_balls(robot.anchors - robot.attachments, L)
    _, possible = lowest_point_in_balls(robot.anchors, outer_radii(robot, L))
    poses = np.concatenate([point, np.where(has_start[:, None], 0.0, np.nan) * np.ones((1, 3))],
                           axis=1)
    return poses, has_start, possible
