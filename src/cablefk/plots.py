"""Shared matplotlib set-up: headless backend, one style for every figure."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

STYLE = {
    "figure.dpi": 150,
    "font.size": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.frameon": False,
}


plt.rcParams.update(STYLE)


def figure(*args, **kwargs):
    """``plt.subplots`` under the project style; returns ``(fig, axes)``."""
    return plt.subplots(*args, **kwargs)


def close(fig) -> None:
    """Release a figure's memory (rule scripts draw one figure each)."""
    plt.close(fig)


def draw_robot_3d(ax, robot, pose, *, label_points: bool = True, color: str = "C0") -> None:
    """Draw anchors, cables and the EE polygon of ``robot`` at ``pose`` (6,) on a 3-D axis, m."""
    import numpy as np

    attach = robot.attachment_points(pose)
    anchors = robot.anchors
    ax.scatter(*anchors.T, color="k", marker="s", s=18, label="anchors $A_i$")
    ax.scatter(*attach.T, color=color, s=10, label="attachments $B_i$")
    for i, (a, b) in enumerate(zip(anchors, attach, strict=True)):
        ax.plot(*np.c_[a, b], color="0.4", lw=1.0)
        if label_points:
            ax.text(*a, f" $A_{i + 1}$", fontsize=7)
    loop = np.vstack([attach, attach[:1]])
    ax.plot(*loop.T, color=color, lw=1.5)
    ax.scatter(*np.asarray(pose)[:3], color="C3", s=14, label="centre of mass")


def set_equal_3d(ax, points) -> None:
    """Equal scale on the three axes of a 3-D plot that shows all ``points`` (k, 3)."""
    import numpy as np

    pts = np.asarray(points)
    centre = (pts.max(0) + pts.min(0)) / 2
    half = (pts.max(0) - pts.min(0)).max() / 2 * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
