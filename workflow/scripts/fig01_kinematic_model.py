"""Fig. 1: the kinematic model from the config geometry (frames G, E; a_i, b_i, l_i, s_i)."""

import numpy as np

from cablefk import files
from cablefk.model.robot import Robot, rotation
from cablefk.report import plots


def arrow(ax, start, vec, color, label=None, lw=1.2, at=0.55):
    """An arrow from ``start`` along ``vec`` (m), labelled at the fraction ``at`` of it."""
    ax.quiver(*start, *vec, color=color, lw=lw, arrow_length_ratio=0.12)
    if label:
        ax.text(*(np.asarray(start) + at * np.asarray(vec)), label, color=color, fontsize=8)


def draw(ax, robot, pose, scale, zoomed):
    """Frames and vectors (``zoomed``: the EE-level ones, large); returns the arrow tips, m."""
    c, rot = pose[:3], rotation(pose[3:])
    attach = robot.attachment_points(pose)
    tips = [c + rot[:, k] * scale * (2.0 if zoomed else 0.5) for k in range(3)]
    if not zoomed:
        for k, name in enumerate("xyz"):
            arrow(ax, np.zeros(3), np.eye(3)[k] * scale * 0.6, "k", f"${name}_G$", lw=1.6)
        ax.text(0, 0, 0, "G  ", fontsize=9, ha="right", va="top")
    for k, name in enumerate("xyz"):  # the E axes are named in the close-up only
        arrow(ax, c, tips[k] - c, "C3", f"${name}_E$" if zoomed else None)
    for i in range(robot.n_cables):
        a, b = robot.anchors[i], attach[i]
        alpha = 1.0 if i == 0 else 0.35
        s = (a - b) / np.linalg.norm(a - b)
        if zoomed:
            arrow(ax, c, b - c, "C2", f"$b_{i + 1}$", lw=1.5, at=1.35)  # beyond B_i, clear
            arrow(ax, b, s * scale * 2, "C1", f"$s_{i + 1}$", lw=1.5)
            tips.append(b + s * scale * 2)
            continue
        ax.plot(*np.c_[np.zeros(3), a], color="C0", alpha=alpha, lw=1, ls="--")
        ax.plot(*np.c_[b, a], color="0.3", alpha=alpha, lw=1.2)
        ax.scatter(*a, color="k", marker="s", s=14)
        ax.text(*a, f" $A_{i + 1}$", fontsize=8)
        if i == 0:
            ax.text(*(0.5 * a), " $a_1$", color="C0")
            ax.text(*(0.25 * b + 0.75 * a), "  $l_1$", color="0.3")
    ax.plot(*np.vstack([attach, attach[:1]]).T, color="C2", lw=1.5)
    ax.scatter(*c, color="C3", s=12)
    ax.text(*c, "  E", color="C3", fontsize=8)
    plots.sparse_3d_ticks(ax)
    for axis, name in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz", strict=True):
        axis.set_label_text(f"{name} ({'mm' if zoomed else 'm'})")
        if zoomed:  # the close-up spans centimetres: its ticks in mm
            axis.set_major_formatter(plots.mm_ticks())
    ax.view_init(elev=20, azim=-40)
    return np.array(tips)


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    pose = np.r_[sm.params.figure["example_position"],
                 np.deg2rad(sm.params.figure["example_angles_deg"])]
    c, attach = pose[:3], robot.attachment_points(pose)
    scale = np.ptp(robot.anchors, axis=0).max() * 0.25
    fig = plots.plt.figure(figsize=(11, 5.2))
    whole, zoom = (fig.add_subplot(1, 2, k, projection="3d") for k in (1, 2))
    draw(whole, robot, pose, scale, zoomed=False)
    tips = draw(zoom, robot, pose, scale * 0.12, zoomed=True)
    plots.set_equal_3d(whole, np.vstack([robot.anchors, attach, np.zeros((1, 3))]))
    plots.set_equal_3d(zoom, np.vstack([tips, attach, c]))
    whole.set_title("whole robot: frame G, anchors $a_i$, cables $l_i$", fontsize=9)
    zoom.set_title("end-effector: frame E, attachments $b_i$, unit vectors $s_i$", fontsize=9)
    ang = sm.params.figure["example_angles_deg"]
    fig.suptitle("Fig. 1 (reproduced): kinematic model, eq. 1  $c = -l_i + a_i - R b_i$;  "
                 f"c = {np.round(c, 3).tolist()} m, (α, β, γ) = {ang} deg", fontsize=10)
    fig.subplots_adjust(left=0.02, right=0.95, bottom=0.04, top=0.88, wspace=0.12)
    files.save_figure(fig, sm.output[0])
    plots.close(fig)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
