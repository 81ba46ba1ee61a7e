"""Fig. 5: the intersection of the taut cables' shells for one set of lengths, and its lowest
point from the fixed-orientation SOCP, from eq. 5 and from the MuJoCo rest pose."""

import numpy as np
import pandas as pd

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import statics
from cablefk.report import plots, shell_figures


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    cfg = sm.params.workspace
    params = statics.StaticsParams.from_config(sm.params.statics)
    frame = pd.read_parquet(sm.input.dataset)
    row = dataset.pick_example(frame, robot, sm.params.angle_limit_deg,
                                 cfg["example_row"], cfg["example_fraction"])
    lengths = frame[dataset.length_columns(robot.n_cables)].to_numpy(float)[row]
    pose = frame[list(dataset.POSE_COLUMNS)].to_numpy(float)[row]
    points = statics.lowest_points(robot, lengths, pose, params)
    gap_um = 1e6 * np.linalg.norm(points["socp"] - points["mujoco"])
    bound_mm = 1e3 * (points["mujoco"][2] - points["shells"][2])
    # The SOCP is accurate to about 1 um (and differs by that between CPUs): the distance is
    # printed in 10 um steps, below 10 um as agreement.
    agree = "agree within 10 um" if gap_um < 10 else f"{10 * round(gap_um / 10):.0f} um apart"
    fig = plots.plt.figure(figsize=(11, 4.8))
    ax3d = fig.add_subplot(1, 2, 1, projection="3d")
    shell_figures.draw_intersection_3d(ax3d, robot, lengths, pose, points,
                                       int(cfg["grid_points"]))
    shell_figures.draw_intersection_slice(fig.add_subplot(1, 2, 2), robot, lengths, points,
                                          int(cfg["slice_points"]), int(cfg["grid_points"]))
    fig.legend(*ax3d.get_legend_handles_labels(), loc="lower center", ncol=3, fontsize=7)
    plots.finish(fig, sm.output[0],
                 f"Fig. 5 (reproduced): workspace for lengths "
                 f"{np.round(1e3 * lengths, 1).tolist()} mm (dataset sample "
                 f"{dataset.sample_ids(frame)[row]})\nlowest point: SOCP vs MuJoCo "
                 f"{agree}; "
                 f"the outer shells' lowest point (projected onto the "
                 f"slice) lies {bound_mm:.2f} mm below the rest COM", fontsize=8,
                 rect=(0, 0.14, 1, 1))


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
