"""IK layer sweeps: the commanded poses that make the dataset (docs/PAPER.md section 3).

The paper covers the workspace with "layer-by-layer linear motions" with the inverse
kinematics "assumed correct". Here a layer is a horizontal plane ``z = const``; in each layer
the commanded centre of mass runs back and forth along lines parallel to ``line_axis``
(a boustrophedon, so consecutive samples stay close, also across line ends), with the
commanded angles zero. Each layer is one sweep: its samples are settled in order, each
starting from the previous equilibrium (quasi-static continuation), and every sweep starts
afresh, so the result of a sweep does not depend on how sweeps are split into shards.

Cable lengths come from the robot's IK (eq. 1, with the attachments b_i).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model.robot import Robot

FloatArray = NDArray[np.float64]

_AXES = {"x": 0, "y": 1}


@dataclasses.dataclass(frozen=True)
class SweepParams:
    """Bounds and spacing of the layer sweeps (config section ``sweeps``).

    Attributes:
        x, y, z: ``(low, high)`` commanded centre-of-mass range along each axis, m (both ends
            included; ``z`` gives the lowest and highest layer).
        spacing: ``(dx, dy, dz)`` largest spacing between commanded points, m; each range is
            divided evenly, so the actual spacing is at most this.
        line_axis: ``"y"`` or ``"x"``: the axis the lines of a layer run along.
    """

    x: tuple[float, float]
    y: tuple[float, float]
    z: tuple[float, float]
    spacing: tuple[float, float, float]
    line_axis: str = "y"

    def __post_init__(self) -> None:
        for name in ("x", "y", "z"):
            lo_hi = tuple(float(v) for v in getattr(self, name))
            if len(lo_hi) != 2 or not all(map(math.isfinite, lo_hi)) or lo_hi[0] > lo_hi[1]:
                raise ValueError(f"sweeps.{name}: expected [low, high] with low <= high (m), "
                                 f"got {getattr(self, name)!r}")
            object.__setattr__(self, name, lo_hi)
        spacing = tuple(float(v) for v in self.spacing)
        if len(spacing) != 3 or not all(math.isfinite(v) and v > 0 for v in spacing):
            raise ValueError(f"sweeps.spacing: expected three positive values [dx, dy, dz] (m), "
                             f"got {self.spacing!r}")
        object.__setattr__(self, "spacing", spacing)
        if self.line_axis not in _AXES:
            raise ValueError(f"sweeps.line_axis: 'x' or 'y', got {self.line_axis!r}")

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> SweepParams:
        """Parameters from the ``sweeps`` config section."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(section) - known)
        if unknown:
            raise ValueError(f"sweeps: unknown keys {unknown}; known keys are {sorted(known)}")
        missing = sorted({"x", "y", "z", "spacing"} - set(section))
        if missing:
            raise ValueError(f"sweeps: missing keys {missing}")
        return cls(**dict(section))

    @property
    def n_sweeps(self) -> int:
        """Number of sweeps (layers)."""
        return axis_points(*self.z, self.spacing[2]).size

    @property
    def n_samples(self) -> int:
        """Number of commanded points over all sweeps."""
        nx = axis_points(*self.x, self.spacing[0]).size
        ny = axis_points(*self.y, self.spacing[1]).size
        return nx * ny * self.n_sweeps


def axis_points(low: float, high: float, step: float) -> FloatArray:
    """Evenly spaced points from ``low`` to ``high`` inclusive, at most ``step`` apart (m)."""
    if high == low:
        return np.array([float(low)])
    # The 1e-9 keeps a range that is a whole number of steps (up to rounding) from gaining
    # a point; a range wider than zero always keeps both ends.
    count = max(2, math.ceil((high - low) / step - 1e-9) + 1)
    return np.linspace(low, high, count)


def layer_path(params: SweepParams, z: float) -> FloatArray:
    """Commanded positions ``(k, 3)`` of one layer at height ``z``, in sweep order (m).

    Lines run along ``params.line_axis``, alternately forward and backward, stepping across.
    """
    along = _AXES[params.line_axis]
    across = 1 - along
    ranges = (params.x, params.y)
    a_pts = axis_points(*ranges[along], params.spacing[along])
    c_pts = axis_points(*ranges[across], params.spacing[across])
    rows = []
    for k, c in enumerate(c_pts):
        line = np.empty((a_pts.size, 3))
        line[:, along] = a_pts if k % 2 == 0 else a_pts[::-1]
        line[:, across] = c
        line[:, 2] = z
        rows.append(line)
    return np.concatenate(rows)


def commanded_poses(params: SweepParams,
                    sweeps: ArrayLike | None = None) -> tuple[FloatArray, NDArray[np.int64]]:
    """Commanded poses of the sweeps, in order, with zero angles.

    Args:
        params: sweep bounds and spacing.
        sweeps: indices of the sweeps (layers, from the lowest) to make; default all.

    Returns:
        ``(poses, sweep)``: ``(N, 6)`` poses ``[x, y, z, 0, 0, 0]`` (m, rad) and ``(N,)`` the
        sweep index of each.
    """
    layers = axis_points(*params.z, params.spacing[2])
    ids = np.arange(layers.size) if sweeps is None else np.asarray(sweeps, dtype=np.int64)
    if ids.size and (ids.min() < 0 or ids.max() >= layers.size):
        raise ValueError(f"sweeps: indices must lie in [0, {layers.size}), got {ids.tolist()}")
    paths = [layer_path(params, layers[k]) for k in ids]
    if not paths:
        return np.zeros((0, 6)), np.zeros(0, dtype=np.int64)
    pos = np.concatenate(paths)
    poses = np.concatenate([pos, np.zeros_like(pos)], axis=1)
    sweep = np.repeat(ids, [len(p) for p in paths])
    return poses, sweep


def sweep_lengths(robot: Robot, params: SweepParams, sweeps: ArrayLike | None = None
                  ) -> tuple[FloatArray, FloatArray, NDArray[np.int64]]:
    """Cable lengths of the commanded sweep poses by IK (eq. 1).

    Returns:
        ``(lengths, poses, sweep)``: ``(N, n)`` m, ``(N, 6)`` commanded poses, ``(N,)`` ids.
    """
    poses, sweep = commanded_poses(params, sweeps)
    return robot.ik(poses), poses, sweep


def within_angle_limit(poses: ArrayLike, limit_deg: float) -> NDArray[np.bool_]:
    """``(m,)`` True where every angle of ``(m, 6)`` poses is within ``limit_deg`` (NaN: False)."""
    p = np.asarray(poses, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.all(np.abs(p[..., 3:]) <= math.radians(limit_deg), axis=-1)
