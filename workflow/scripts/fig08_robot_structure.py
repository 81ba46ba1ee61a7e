"""Fig. 8: the spatial robot of the config (any cable count) in 3-D at its home pose."""

import numpy as np

from cablefk import files
from cablefk.model.robot import Robot
from cablefk.report import plots


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    pose = np.r_[sm.params.figure["home_position"], 0.0, 0.0, 0.0]
    attach = robot.attachment_points(pose)
    anchors = robot.anchors
    fig = plots.plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    plots.draw_robot_3d(ax, robot, pose)
    # The frame: the anchor polygon and its posts down to the floor z = 0.
    ax.plot(*np.vstack([anchors, anchors[:1]]).T, color="k", lw=0.8)
    for a in anchors:
        ax.plot([a[0], a[0]], [a[1], a[1]], [0.0, a[2]], color="0.6", lw=0.8)
    floor = np.vstack([anchors[:, :2], anchors[:1, :2]])
    ax.plot(floor[:, 0], floor[:, 1], np.zeros(len(floor)), color="0.6", lw=0.8)
    posts = np.c_[anchors[:, :2], np.zeros(len(anchors))]
    plots.set_equal_3d(ax, np.vstack([anchors, attach, posts]))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=22, azim=-50)
    ax.legend(loc="upper left", fontsize=7)
    ax.set_title(f"Fig. 8 (reproduced): {robot.n_cables}-cable spatial robot from config.yaml\n"
                 f"EE {robot.mass:g} kg at home position {np.round(pose[:3], 3).tolist()} m",
                 fontsize=9)
    files.save_figure(fig, sm.output[0])
    plots.close(fig)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
