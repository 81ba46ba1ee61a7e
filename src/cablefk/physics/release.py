"""Releases of the physical model at fixed cable lengths (the paper's Fig. 6 experiment).

The physical model (real mass and inertia, the config's free-joint damping, no fictitious
masses) is released at rest from random poses inside every cable length and simulated for a
while; every release should come to rest at the lowest point. Units SI: m, rad, s, J.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from cablefk.model.robot import Robot
from cablefk.physics import sim

FloatArray = NDArray[np.float64]


def release_poses(robot: Robot, lengths: FloatArray, rest: FloatArray, cfg: Mapping[str, Any],
                  rng: np.random.Generator, tries: int = 100_000) -> FloatArray:
    """``(releases, 6)`` random poses around ``rest`` with every cable within its length.

    Rejection sampling: positions uniform within ``release_offset`` (m) of the rest COM on
    each axis, angles uniform within ``release_angle_deg``; ``cfg`` is the
    ``figures.settling`` section.

    Raises:
        ValueError: if fewer than ``releases`` poses are feasible after ``tries`` draws.
    """
    poses = []
    for _ in range(tries):
        pose = np.r_[rest[:3] + rng.uniform(-1, 1, 3) * cfg["release_offset"],
                     np.radians(rng.uniform(-1, 1, 3) * cfg["release_angle_deg"])]
        if np.all(robot.ik(pose) <= lengths):
            poses.append(pose)
            if len(poses) == cfg["releases"]:
                return np.array(poses)
    raise ValueError("figures.settling: too few feasible release poses; lower "
                     "release_offset or release_angle_deg")


def physical_model(robot: Robot, params: sim.SimParams, lengths: FloatArray) -> mujoco.MjModel:
    """The physical model (speedup 1) with every tendon limited to its length, m."""
    model = sim.build_model(robot, params)
    model.tendon_range[:, 1] = lengths
    return model


def simulate_release(model: mujoco.MjModel, data: mujoco.MjData, robot: Robot, pose: FloatArray,
                     duration: float, every: int = 5) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Time ``(k,)`` s, COM ``(k, 3)`` m and potential energy m g z ``(k,)`` J of a release
    at rest from ``pose``, sampled every ``every`` steps for ``duration`` s."""
    mujoco.mj_resetData(model, data)  # time 0, at rest, no warm start
    data.qpos[:7] = sim.pose_to_qpos(pose)
    mujoco.mj_forward(model, data)
    count = int(round(duration / (model.opt.timestep * every)))
    t, com = np.zeros(count + 1), np.zeros((count + 1, 3))
    com[0] = data.xpos[1]
    for k in range(1, count + 1):
        mujoco.mj_step(model, data, nstep=every)
        t[k], com[k] = data.time, data.xpos[1]
    return t, com, robot.weight * com[:, 2]
