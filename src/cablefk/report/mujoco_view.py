"""Pictures of a compiled MuJoCo model (Fig. 2): posed data, an offscreen render, a 3-D drawing.

The render needs an OpenGL context (EGL or OSMesa, chosen by ``MUJOCO_GL`` before mujoco is
first imported); where there is none, :func:`render` returns None and the caller draws the
model's own geometry with :func:`draw_model` instead. Units SI: m.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from cablefk.model.robot import Robot
from cablefk.report import plots

FloatArray = NDArray[np.float64]


def data_at_pose(model: mujoco.MjModel, robot: Robot, pose: FloatArray) -> mujoco.MjData:
    """Model data with the EE's free joint at ``pose`` ``(6,)`` (m, rad), kinematics computed."""
    data = mujoco.MjData(model)
    data.qpos[:3] = pose[:3]
    mujoco.mju_mat2Quat(data.qpos[3:7], robot.rotation(pose[3:]).ravel())
    mujoco.mj_forward(model, data)
    return data


def render(model: mujoco.MjModel, data: mujoco.MjData, lookat: Sequence[float], distance: float,
           size: tuple[int, int] = (900, 1200)) -> NDArray[np.uint8] | None:
    """RGB image ``(h, w, 3)`` of an offscreen render, or None if there is no usable OpenGL."""
    try:
        with mujoco.Renderer(model, *size) as renderer:
            cam = mujoco.MjvCamera()
            cam.lookat[:] = lookat
            cam.distance = distance
            cam.azimuth, cam.elevation = 125.0, -20.0
            renderer.update_scene(data, camera=cam)
            image = renderer.render()
    except Exception:  # no EGL/OSMesa context on this machine: fall back to the drawing
        return None
    return image if image.std() > 0 else None


def draw_model(ax: Any, model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """3-D drawing of the compiled model on ``ax``: sites, tendon segments, the EE box."""
    ax.scatter(*data.site_xpos[:, :].T, s=8, color="C3")
    for i in range(model.ntendon):
        adr, num = model.tendon_adr[i], model.tendon_num[i]
        path = np.array([data.site_xpos[model.wrap_objid[adr + k]] for k in range(num)])
        ax.plot(*path.T, color="k", lw=1.2, label="tendons (cables)" if i == 0 else None)
    g = model.geom("ee").id
    half = model.geom_size[g]
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    world = data.geom_xpos[g] + (corners * half) @ data.geom_xmat[g].reshape(3, 3).T
    for a in range(8):
        for b in range(a + 1, 8):
            if np.sum(corners[a] != corners[b]) == 1:
                ax.plot(*world[[a, b]].T, color="C0", lw=1.0)
    plots.set_equal_3d(ax, np.vstack([data.site_xpos, world]))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=18, azim=-55)
