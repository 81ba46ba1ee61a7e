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


#: Extra radius (m) of every ball in :func:`no_pose_fits`, so that rounding in the closed-form
#: candidates cannot turn a sliver of an intersection into a proof of emptiness.
PROOF_MARGIN = 1e-7


def no_pose_fits(robot: Robot, lengths: ArrayLike, max_cells: int = 20_000,
                 min_radius: float = 1e-3) -> NDArray:
    """``(m,)`` bool: a proof that no pose keeps every cable within its length.

    The outer balls of eq. 6 (:func:`outer_radii`) prove it only when they do not meet; for
    lengths just too short for the rigid EE they do meet. This covers the rotations instead:
    every rotation is ``exp(w)`` with ``|w| <= pi``; a cube of rotation vectors with centre
    ``w0`` and half-diagonal ``r`` holds only rotations within angle ``r`` of ``R0 = exp(w0)``
    (``exp`` is 1-Lipschitz on SO(3)), which move attachment ``i`` by at most ``r |b_i|``. So
    if the balls of radius ``L_i + r |b_i|`` about ``a_i - R0 b_i`` do not meet, no pose with a
    rotation in the cube fits; a cube that is not excluded is split in eight. The proof holds
    when every cube is excluded; it is abandoned (False) past ``max_cells`` cubes or below a
    half-diagonal of ``min_radius`` rad.

    Args:
        robot: the robot; lengths: ``(n,)`` or ``(m, n)`` cable lengths, m (one set gives a
            ``(1,)`` answer).
        max_cells: most cubes tested per length set; min_radius: smallest cube, rad.
    """
    L = np.atleast_2d(np.asarray(lengths, dtype=float))
    return np.array([_no_pose_fits_one(robot, row, max_cells, min_radius) for row in L])


def _no_pose_fits_one(robot: Robot, L: FloatArray, max_cells: int, min_radius: float) -> bool:
    """:func:`no_pose_fits` of one ``(n,)`` length set."""
    from cablefk.physics.kkt import _expm_so3  # the Rodrigues map of the Newton steps
    arm = np.linalg.norm(robot.attachments, axis=1)
    h = 2 * np.pi / 6
    axis = -np.pi + h * (np.arange(6) + 0.5)
    centres = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1).reshape(-1, 3)
    half = h / 2
    tested = 0
    while len(centres):
        radius = half * np.sqrt(3.0)
        # Cubes entirely outside |w| <= pi hold no rotation vector that is needed.
        centres = centres[np.linalg.norm(centres, axis=1) - radius <= np.pi]
        tested += len(centres)
        if tested > max_cells or radius < min_radius:
            return False
        rot = _expm_so3(centres)
        balls = robot.anchors[None] - np.einsum("kij,nj->kni", rot, robot.attachments)
        radii = np.broadcast_to(L + radius * arm + PROOF_MARGIN, balls.shape[:2])
        _, meet = lowest_point_in_balls(balls, radii)
        half /= 2
        offsets = half * np.array(list(itertools.product((-1.0, 1.0), repeat=3)))
        centres = (centres[meet][:, None, :] + offsets[None]).reshape(-1, 3)
    return True

