"""Pictures of a compiled MuJoCo model (Fig. 2): posed data, an offscreen render, a 3-D drawing.

The render needs an OpenGL context (EGL or OSMesa, chosen by ``MUJOCO_GL`` before mujoco is
first imported); where there is none, :func:`render` returns None and the caller draws the
model's own geometry with :func:`draw_model` instead. Units SI: m.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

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


class View(NamedTuple):
    """An offscreen render and the camera it was rendered with (:func:`render_view`).

    Attributes:
        image: RGB image ``(h, w, 3)``.
        camera: the scene's (averaged) OpenGL camera: position, axes and frustum, m.
    """

    image: NDArray[np.uint8]
    camera: Any

    def pixels(self, points: Sequence[Sequence[float]]) -> FloatArray:
        """Image position ``(k, 2)`` (column, row; row 0 at the top) of world ``points``
        ``(k, 3)``, m: the perspective projection the render used."""
        cam, (h, w) = self.camera, self.image.shape[:2]
        forward, up = np.asarray(cam.forward), np.asarray(cam.up)
        rel = np.atleast_2d(np.asarray(points, dtype=float)) - np.asarray(cam.pos)
        depth = rel @ forward
        x = cam.frustum_near * (rel @ np.cross(forward, up)) / depth
        y = cam.frustum_near * (rel @ up) / depth
        height = cam.frustum_top - cam.frustum_bottom
        half = 0.5 * (cam.frustum_width or w / h * height)
        col = (x - (cam.frustum_center - half)) / (2 * half) * w
        row = (1 - (y - cam.frustum_bottom) / height) * h
        return np.c_[col, row]

    def crop(self, points: Sequence[Sequence[float]], margin: float = 0.08):
        """The part of the image that shows ``points`` ``(k, 3)`` (m), widened by ``margin``
        of its size on each side; returns ``(image, (column, row) of its top-left corner)``."""
        px = self.pixels(points)
        lo, hi = px.min(axis=0), px.max(axis=0)
        pad = margin * (hi - lo).max()
        h, w = self.image.shape[:2]
        c0, r0 = (max(int(v), 0) for v in lo - pad)
        c1, r1 = min(int(hi[0] + pad) + 1, w), min(int(hi[1] + pad) + 1, h)
        return self.image[r0:r1, c0:c1], (c0, r0)


def render_view(model: mujoco.MjModel, data: mujoco.MjData, lookat: Sequence[float],
                distance: float, size: tuple[int, int] = (900, 1200)) -> View | None:
    """An offscreen render ``size`` (h, w) px seen from ``distance`` (m) at ``lookat``, or None
    if there is no usable OpenGL."""
    try:
        with mujoco.Renderer(model, *size) as renderer:
            cam = mujoco.MjvCamera()
            cam.lookat[:] = lookat
            cam.distance = distance
            cam.azimuth, cam.elevation = 125.0, -20.0
            renderer.update_scene(data, camera=cam)
            image = renderer.render()
            glcam = mujoco.mjv_averageCamera(renderer.scene.camera[0], renderer.scene.camera[1])
    except Exception:  # no EGL/OSMesa context on this machine: fall back to the drawing
        return None
    return View(image, glcam) if image.std() > 0 else None


def render(model: mujoco.MjModel, data: mujoco.MjData, lookat: Sequence[float], distance: float,
           size: tuple[int, int] = (900, 1200)) -> NDArray[np.uint8] | None:
    """RGB image ``(h, w, 3)`` of an offscreen render, or None if there is no usable OpenGL."""
    view = render_view(model, data, lookat, distance, size)
    return None if view is None else view.image


def scale_bar(ax: Any, view: View, start: Sequence[float], end: Sequence[float], label: str,
              corner: tuple[int, int] = (0, 0)) -> None:
    """Draw the world segment ``start``-``end`` (m) on ``ax``, which shows ``view``'s image
    from pixel ``corner`` (column, row; :meth:`View.crop`), as a bar labelled ``label``."""
    (x0, y0), (x1, y1) = view.pixels([start, end]) - np.asarray(corner, dtype=float)
    ax.plot([x0, x1], [y0, y1], color="k", lw=3, solid_capstyle="butt")
    ax.annotate(label, ((x0 + x1) / 2, max(y0, y1)), xytext=(0, -4), textcoords="offset points",
                ha="center", va="top", fontsize=8)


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
