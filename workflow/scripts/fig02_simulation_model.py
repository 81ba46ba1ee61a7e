"""Fig. 2: the MuJoCo model (results/model.xml) at rest for the figure's cable lengths.

An offscreen MuJoCo render (EGL) where the machine allows it; otherwise a 3-D matplotlib
drawing of the compiled model's own geometry (site positions, tendon paths, the EE box).
The title says which one it is.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from cablefk import files  # noqa: E402
from cablefk.model.robot import Robot  # noqa: E402
from cablefk.physics import sim  # noqa: E402
from cablefk.report import plots  # noqa: E402


def model_at_rest(sm):
    """The model of results/model.xml with the EE at rest for the figure's lengths."""
    robot = Robot.from_config(sm.params.robot)
    params = sim.SimParams.from_config(sm.params.sim)
    lengths = robot.ik(np.r_[sm.params.figure["position"], 0.0, 0.0, 0.0])
    rest = sim.settle(robot, lengths, params=params)
    model = mujoco.MjModel.from_xml_path(str(sm.input.model))
    model.tendon_range[:, 1] = lengths
    data = mujoco.MjData(model)
    data.qpos[:3] = rest.pose[:3]
    mujoco.mju_mat2Quat(data.qpos[3:7], robot.rotation(rest.pose[3:]).ravel())
    mujoco.mj_forward(model, data)
    return robot, model, data, rest


def render(model, data, lookat, distance):
    """RGB image of an offscreen render, or None if there is no usable OpenGL."""
    try:
        with mujoco.Renderer(model, 900, 1200) as renderer:
            cam = mujoco.MjvCamera()
            cam.lookat[:] = lookat
            cam.distance = distance
            cam.azimuth, cam.elevation = 125.0, -20.0
            renderer.update_scene(data, camera=cam)
            image = renderer.render()
    except Exception:  # no EGL/OSMesa context on this machine: fall back to the drawing
        return None
    return image if image.std() > 0 else None


def draw(ax, model, data):
    """3-D drawing of the compiled model: sites, tendon segments, the EE box."""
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


def main(sm) -> None:
    robot, model, data, rest = model_at_rest(sm)
    pts = np.vstack([robot.anchors, data.xpos[1]])
    extent = float(np.ptp(pts, axis=0).max())
    ee_size = 2 * float(np.abs(robot.attachments).max()) or extent / 20
    whole = render(model, data, (pts.max(0) + pts.min(0)) / 2, 1.7 * extent)
    zoom = render(model, data, data.xpos[1], 12 * ee_size) if whole is not None else None
    how = ("MuJoCo offscreen render (EGL)" if whole is not None
           else "3-D drawing of the compiled MJCF geometry (no OpenGL on this machine)")
    if whole is not None:
        fig, axes = plots.figure(1, 2, figsize=(9, 4.2), gridspec_kw={"width_ratios": [3, 2]})
        for ax, image, label in ((axes[0], whole, "whole robot"),
                                 (axes[1], zoom, "EE close-up: attachment sites (red)")):
            ax.imshow(image)
            ax.set_axis_off()
            ax.set_title(label, fontsize=8)
    else:
        fig = plots.plt.figure(figsize=(7, 5.6))
        draw(fig.add_subplot(projection="3d"), model, data)
    taut = int(np.asarray(rest.taut).sum())
    fig.suptitle(f"Fig. 2 (replaced): {how} of results/model.xml\n"
                 f"free body 'ee' ({robot.mass:g} kg), {robot.n_cables} limited spatial tendons "
                 f"[0, L_i]; at rest with {taut} taut, COM {np.round(rest.pose[:3], 4).tolist()} m",
                 fontsize=8)
    files.save_figure(fig, sm.output[0])
    plots.close(fig)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
