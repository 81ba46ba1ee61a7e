"""Fig. 4: the workspace of one taut cable, the spherical shell of eq. 6 between l - b and l + b."""

import numpy as np
import pandas as pd

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import shells
from cablefk.report import plots


def sphere(centre: np.ndarray, radius: float, turn: float) -> tuple[np.ndarray, ...]:
    """Lower hemisphere surface with a cut-away quarter (azimuth 0..turn), for plot_surface."""
    az, pol = np.meshgrid(np.linspace(0.0, turn, 40), np.linspace(np.pi / 2, np.pi, 20))
    return (centre[0] + radius * np.sin(pol) * np.cos(az),
            centre[1] + radius * np.sin(pol) * np.sin(az),
            centre[2] + radius * np.cos(pol))


def draw_3d(ax, anchor, inner, outer, com) -> None:
    ax.plot_surface(*sphere(anchor, outer, 1.5 * np.pi), color="C0", alpha=0.25, linewidth=0)
    ax.plot_surface(*sphere(anchor, inner, 1.5 * np.pi), color="C1", alpha=0.45, linewidth=0)
    ax.scatter(*anchor, color="k", marker="s", s=20, label="anchor $A_i$")
    ax.scatter(*com, color="C3", s=14, label="rest COM of the sample")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    plots.set_equal_3d(ax, np.vstack([anchor + outer * np.array([[1, 1, 0], [-1, -1, -1.0]])]))
    ax.view_init(elev=18, azim=-60)
    ax.legend(loc="upper left", fontsize=7)


def draw_slice(ax, anchor, inner, outer, arm, length, zoom: bool) -> None:
    """Vertical slice through the anchor: the shell's lower half and the two extremes."""
    a2 = anchor[[0, 2]]
    t = np.linspace(np.pi, 2 * np.pi, 800)  # lower half of the vertical plane through A_i
    ring = [a2[:, None] + r * np.array([np.cos(t), np.sin(t)]) for r in (outer, inner)]
    ax.fill(np.r_[ring[0][0], ring[1][0][::-1]], np.r_[ring[0][1], ring[1][1][::-1]],
            color="C0", alpha=0.3, label=f"COM shell, {1e3 * inner:.1f} to {1e3 * outer:.1f} mm")
    ax.plot(*ring[0], color="C0", lw=1, label="outer radius l + b")
    ax.plot(*ring[1], color="C1", lw=1, label="inner radius l - b")
    # The two extremes of eq. 6 along two rays: the EE in line with the cable (COM at l + b
    # from A_i) and folded back onto it (COM at l - b).
    for phi, sign, name in ((-0.08, 1.0, "in line"), (0.08, -1.0, "folded")):
        d = np.array([np.sin(phi), -np.cos(phi)])
        b_pt, com = a2 + length * d, a2 + (length + sign * arm) * d
        ax.plot(*np.c_[a2, b_pt], color="0.4", lw=0.8)
        ax.plot(*np.c_[b_pt, com], color="C3", lw=2.5)
        ax.plot(*com, "o", color="C3", ms=3)
        ax.plot(*b_pt, "o", color="0.2", ms=2)
        if zoom:
            ax.annotate(f"{name}: COM at l {'+' if sign > 0 else '-'} b", com,
                        xytext=(6 if sign > 0 else -6, -12 if sign > 0 else 10),
                        textcoords="offset points", ha="left" if sign > 0 else "right",
                        fontsize=7)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    if zoom:
        bottom = a2 + length * np.array([0.0, -1.0])
        ax.set_xlim(bottom[0] - 0.12 * length, bottom[0] + 0.12 * length)
        ax.set_ylim(bottom[1] - 2.5 * arm, bottom[1] + 2.5 * arm)
        ax.set_title("zoom on the bottom: cable (grey) to $B_i$, EE (red) to the COM",
                     fontsize=8)
    else:
        ax.plot(*a2, "ks", ms=4, label="anchor $A_i$")
        ax.set_aspect("equal")
        ax.set_title("vertical slice through the anchor", fontsize=8)
        ax.legend(loc="upper right", fontsize=6)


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
    draw_3d(fig.add_subplot(1, 3, 1, projection="3d"), anchor, inner[k], outer[k], com)
    for col, zoom in ((2, False), (3, True)):
        draw_slice(fig.add_subplot(1, 3, col), anchor, inner[k], outer[k], arm, lengths[k],
                   zoom)
    plots.finish(fig, sm.output[0],
                 f"Fig. 4 (reproduced): workspace of taut cable {k + 1} (eq. 6), "
                 f"l = {1e3 * lengths[k]:.1f} mm, b = |b_{k + 1}| = {1e3 * arm:.1f} mm "
                 f"(dataset sample {dataset.sample_ids(frame)[row]})\n"
                 "left: the shell's lower half, a quarter cut away", fontsize=8)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
