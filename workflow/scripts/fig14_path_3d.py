"""Fig. 14: desired and travelled helix in 3-D (closed loop with FK feedback, open loop)."""

import numpy as np

from cablefk import files
from cablefk.control.loop import TrackingResult
from cablefk.files import rule_log
from cablefk.model.robot import Robot
from cablefk.report import plots


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    fk = TrackingResult.from_parquet(sm.input.fk).frame
    paper = TrackingResult.from_parquet(sm.input.paper).frame
    open_loop = TrackingResult.from_parquet(sm.input.open_loop).frame
    exact = TrackingResult.from_parquet(sm.input.exact).frame
    fig = plots.plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot(fk["x_d"], fk["y_d"], fk["z_d"], "k--", lw=1.2, label="desired (eq. H)")
    ax.plot(fk["x"], fk["y"], fk["z"], color="C0", lw=1.0, label="closed loop, FK model")
    ax.plot(paper["x"], paper["y"], paper["z"], color="C1", lw=0.9,
            label="closed loop, paper-faithful FK")
    ax.plot(open_loop["x"], open_loop["y"], open_loop["z"], color="0.5", lw=0.9,
            label="open loop")
    ax.plot(exact["x"], exact["y"], exact["z"], color="C4", lw=0.9,
            label="closed loop, exact FK")
    ax.scatter(*robot.anchors.T, color="k", marker="s", s=12, label="anchors")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(fontsize=7, loc="upper left")
    pts = np.vstack([fk[["x_d", "y_d", "z_d"]].to_numpy(), robot.anchors])
    plots.set_equal_3d(ax, pts)
    ax.view_init(elev=22, azim=-55)
    top = fig.add_subplot(1, 2, 2)
    top.plot(fk["x_d"], fk["y_d"], "k--", lw=1.2, label="desired")
    top.plot(fk["x"], fk["y"], color="C0", lw=1.0, label="closed loop, FK model")
    top.plot(paper["x"], paper["y"], color="C1", lw=0.9, label="closed loop, paper-faithful FK")
    top.plot(open_loop["x"], open_loop["y"], color="0.5", lw=0.9, label="open loop")
    top.plot(exact["x"], exact["y"], color="C4", lw=0.9, label="closed loop, exact FK")
    top.set_aspect("equal")
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.set_title("top view", fontsize=9)
    top.legend(fontsize=7)
    fig.suptitle("Fig. 14 (reproduced): desired and travelled path (MuJoCo plant)", fontsize=10)
    files.save_figure(fig, sm.output[0])
    plots.close(fig)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
