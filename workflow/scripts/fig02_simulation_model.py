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
from cablefk.report import mujoco_view, plots  # noqa: E402


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    lengths = robot.ik(np.r_[sm.params.figure["position"], 0.0, 0.0, 0.0])
    rest = sim.settle(robot, lengths, params=sim.SimParams.from_config(sm.params.sim))
    model = mujoco.MjModel.from_xml_path(str(sm.input.model))
    model.tendon_range[:, 1] = lengths
    data = mujoco_view.data_at_pose(model, robot, rest.pose)
    pts = np.vstack([robot.anchors, data.xpos[1]])
    extent = float(np.ptp(pts, axis=0).max())
    ee_size = 2 * float(np.abs(robot.attachments).max()) or extent / 20
    whole = mujoco_view.render(model, data, (pts.max(0) + pts.min(0)) / 2, 1.7 * extent)
    zoom = (mujoco_view.render(model, data, data.xpos[1], 12 * ee_size)
            if whole is not None else None)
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
        mujoco_view.draw_model(fig.add_subplot(projection="3d"), model, data)
    taut = int(np.asarray(rest.taut).sum())
    fig.suptitle(f"Fig. 2 (replaced): {how} of results/model.xml\n"
                 f"free body 'ee' ({robot.mass:g} kg), {robot.n_cables} limited spatial tendons "
                 f"[0, L_i]; at rest with {taut} taut, COM {np.round(rest.pose[:3], 4).tolist()} m",
                 fontsize=8)
    files.save_figure(fig, sm.output[0])
    plots.close(fig)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
