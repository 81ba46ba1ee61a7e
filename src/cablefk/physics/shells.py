"""Cable shells of a hanging cable robot (eq. 6, Figs. 4-5) and their intersection.

With cable ``i`` taut at length ``L_i`` and its attachment at distance ``|b_i|`` from the
centre of mass (COM), the COM lies in a spherical shell about the anchor ``a_i`` with radii
``L_i - |b_i|`` (EE folded onto the cable) to ``L_i + |b_i|`` (EE in line with it), eq. 6.
With slack cables allowed, the COM lies in the outer balls; an equilibrium exists only if
they intersect, and the COM rests at the lowest reachable point (docs/PAPER.md sec. 2-1).

Units SI: m, rad.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model.robot import Robot
from cablefk.physics.balls import outer_radii

FloatArray = NDArray[np.float64]


def shell_radii(robot: Robot, lengths: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Inner and outer radii ``(n,)`` of each taut cable's COM shell (eq. 6), m.

    The inner radius is clipped at 0 (an attachment farther from the COM than the cable is
    long lets the COM reach the anchor itself).
    """
    lengths = robot.check_lengths(lengths)
    arm = np.linalg.norm(robot.attachments, axis=1)
    return np.maximum(lengths - arm, 0.0), outer_radii(robot, lengths)


def shell_count(robot: Robot, lengths: ArrayLike, points: ArrayLike,
                taut: bool = True) -> NDArray[np.int_]:
    """How many cables' COM sets contain each point: ``(..., 3) -> (...)``.

    Args:
        taut: count the shells of eq. 6 (every cable taut); ``False`` counts the outer balls
            (cables may be slack).
    """
    pts = np.asarray(points, dtype=float)
    if pts.shape[-1:] != (3,):
        raise ValueError(f"points: expected shape (..., 3), got {pts.shape}")
    inner, outer = shell_radii(robot, lengths)
    dist = np.linalg.norm(pts[..., None, :] - robot.anchors, axis=-1)
    inside = dist <= outer
    if taut:
        inside &= dist >= inner
    return inside.sum(axis=-1)


def intersection_box(robot: Robot, lengths: ArrayLike, points_per_axis: int = 48,
                     taut: bool = True, below_anchors: bool = True
                     ) -> tuple[FloatArray, FloatArray] | None:
    """Bounding box ``(lo, hi)`` (m) of the intersection of all shells, or None if empty.

    With ``below_anchors`` only the part below the lowest anchor counts (a hanging EE).

    Found by sampling a grid over the outer balls' bounding box, then padded by one grid step
    (the intersection can be thinner than a step: use enough points).
    """
    _, outer = shell_radii(robot, lengths)
    lo = (robot.anchors - outer[:, None]).max(axis=0)
    hi = (robot.anchors + outer[:, None]).min(axis=0)
    if below_anchors:  # the hanging branch; the mirror image above the anchors is not
        hi[2] = min(hi[2], robot.anchors[:, 2].min())
    if np.any(lo > hi):
        return None
    axes = [np.linspace(lo[k], hi[k], points_per_axis) for k in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    inside = shell_count(robot, lengths, grid, taut) == robot.n_cables
    if not inside.any():
        return None
    pts = grid[inside]
    step = (hi - lo) / (points_per_axis - 1)
    return np.maximum(pts.min(axis=0) - step, lo), np.minimum(pts.max(axis=0) + step, hi)


def points_inside(robot: Robot, lengths: ArrayLike, box: tuple[FloatArray, FloatArray],
                  points_per_axis: int) -> FloatArray:
    """``(k, 3)`` points (m) of a regular grid over ``box`` that lie inside every shell."""
    axes = [np.linspace(box[0][k], box[1][k], points_per_axis) for k in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return grid[shell_count(robot, lengths, grid) == robot.n_cables]


def vertical_slice(robot: Robot, lengths: ArrayLike, y: float, x_range: Sequence[float],
                   z_range: Sequence[float], points: int = 200,
                   taut: bool = True) -> tuple[FloatArray, FloatArray, NDArray[np.int_]]:
    """Shell counts on the vertical plane ``y = const``: ``(x (p,), z (p,), count (p, p))``.

    ``count[j, k]`` is the number of shells holding the point ``(x[k], y, z[j])``.
    """
    x = np.linspace(*x_range, points)
    z = np.linspace(*z_range, points)
    xx, zz = np.meshgrid(x, z)
    pts = np.stack([xx, np.full_like(xx, y), zz], axis=-1)
    return x, z, shell_count(robot, lengths, pts, taut)
