"""Fig. 4: the workspace of one taut cable, the spherical shell of eq. 6 between l - b and l + b."""

import numpy as np
import pandas as pd

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import shells
from cablefk.report import plots, shell_figures


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    cfg = sm.params.workspace
    frame = pd.read_parquet(sm.input.dataset)
    row = dataset.pick_example(frame, robot, sm.params.angle_limit_deg,
                                 cfg["example_row"], cfg["example_fraction"])
    k = int(cfg["shell_cable"]) - 1
    if not 0 <= k < robot.n_cables:
        raise ValueError(f"workspace.shell_cable: {k + 1} is not a cable (1..{robot.n_cables})")
    lengths = frame[dataset.length_columns(robot.n_cables)].to_numpy(float)[row]
    inner, outer = shells.shell_radii(robot, lengths)
    arm = float(np.linalg.norm(robot.attachments[k]))
    com = frame[list(dataset.POSE_COLUMNS[:3])].to_numpy(float)[row]
    anchor = robot.anchors[k]
    fig = plots.plt.figure(figsize=(12, 4.4))
    shell_figures.draw_shell_3d(fig.add_subplot(1, 3, 1, projection="3d"), anchor, inner[k],
                                outer[k], com)
    for col, zoom in ((2, False), (3, True)):
        shell_figures.draw_shell_slice(fig.add_subplot(1, 3, col), anchor, inner[k], outer[k],
                                       arm, lengths[k], zoom)
    plots.finish(fig, sm.output[0],
                 f"Fig. 4 (reproduced): workspace of taut cable {k + 1} (eq. 6), "
                 f"l = {1e3 * lengths[k]:.1f} mm, b = |b_{k + 1}| = {1e3 * arm:.1f} mm "
                 f"(dataset sample {dataset.sample_ids(frame)[row]})\n"
                 "left: the shell's lower half, a quarter cut away", fontsize=8)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
