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
    ee = data.xpos[1]
    pts = np.vstack([robot.anchors, ee])
    extent = float(np.ptp(pts, axis=0).max())
    ee_size = 2 * float(np.abs(robot.attachments).max()) or extent / 20
    whole = mujoco_view.render_view(model, data, (pts.max(0) + pts.min(0)) / 2, 1.7 * extent)
    zoom = (mujoco_view.render_view(model, data, ee, 8 * ee_size)
            if whole is not None else None)
    how = ("MuJoCo offscreen render (EGL)" if whole is not None
           else "3-D drawing of the compiled MJCF geometry (no OpenGL on this machine)")
    if whole is not None:
        # Each render cropped to the robot (or the EE), with a bar of known length along x
        # centred under the EE (perspective: the bar's length holds at its own depth).
        fig, axes = plots.figure(1, 2, figsize=(10, 4.8), gridspec_kw={"width_ratios": [3, 2]})
        for ax, view, bar, keep, label in (
                (axes[0], whole, 0.1, pts, "whole robot: anchor sites (blue), cables (black)"),
                (axes[1], zoom, 0.01, ee + 1.5 * ee_size * np.array(
                    [[1, 0, 0], [-1, 0, 0], [0, 0, 1], [0, 0, -1]]),
                 "EE close-up: attachment sites (red)")):
            below = max(0.3 * bar, 0.75 * ee_size)  # clear of the EE
            ends = ee + bar * np.array([[-0.5, 0, 0], [0.5, 0, 0]]) - [0, 0, below]
            image, corner = view.crop(np.vstack([keep, ends]))
            ax.imshow(image)
            mujoco_view.scale_bar(ax, view, *ends, f"{1e3 * bar:g} mm along x", corner)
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
    fig.tight_layout()
    files.save_figure(fig, sm.output[0])
    plots.close(fig)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
