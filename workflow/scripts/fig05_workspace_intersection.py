"""Fig. 5: the intersection of the taut cables' shells for one set of lengths, and its lowest
point from the fixed-orientation SOCP, from eq. 5 and from the MuJoCo rest pose."""

import numpy as np
import pandas as pd

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot, rotation
from cablefk.physics import shells, statics
from cablefk.report import plots

MARKS = {"shells": ("v", "C4", "lowest point of the outer shells (lower bound)"),
         "socp": ("*", "C3", "SOCP at the MuJoCo orientation"),
         "eq5": ("o", "none", "eq. 5 (multi-start SLSQP)"),
         "mujoco": ("x", "k", "MuJoCo rest pose")}


def lowest_points(robot, lengths, pose, params) -> dict[str, np.ndarray]:
    socp = statics.lowest_point_fixed_orientation(robot, lengths, rotation(pose[3:]))
    eq5 = statics.lowest_equilibrium(robot, lengths, params=params)
    shells = statics.outer_ball_lowest_point(robot, lengths)
    return {"shells": shells.position, "socp": socp.position, "eq5": eq5.pose[:3],
            "mujoco": pose[:3]}


def mark(ax, points: dict[str, np.ndarray], dims: list[int]) -> None:
    for key, (marker, color, label) in MARKS.items():
        p = points[key][dims]
        edge = "C2" if key == "eq5" else None
        ax.scatter(*p, marker=marker, s=70 if key == "eq5" else 40, facecolors=color,
                   edgecolors=edge, color=None if edge else color, label=label, zorder=5)


def draw_3d(ax, robot, lengths, pose, points, grid_points) -> None:
    """The intersection as a point cloud, zoomed on it; cables drawn as stubs to the anchors."""
    box = shells.intersection_box(robot, lengths, grid_points)
    attach = robot.attachment_points(pose)
    view = [points["socp"] - 0.03, points["socp"] + 0.03]
    if box is not None:
        axes = [np.linspace(box[0][k], box[1][k], grid_points) for k in range(3)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        inside = grid[shells.shell_count(robot, lengths, grid) == robot.n_cables]
        step = max(1, len(inside) // 5000)  # a readable cloud
        cloud = ax.scatter(*inside[::step].T, c=inside[::step, 2], cmap="viridis", s=2,
                           alpha=0.3, label="inside all shells (eq. 6)")
        plots.plt.colorbar(cloud, ax=ax, shrink=0.6, pad=0.12, label="z (m)")
        view = [inside.min(axis=0), inside.max(axis=0)]
    stub = 0.6 * float(np.max(view[1] - view[0]))
    for i, (a, b) in enumerate(zip(robot.anchors, attach, strict=True)):
        u = (a - b) / np.linalg.norm(a - b)
        ax.plot(*np.c_[b, b + stub * u], color="0.4", lw=1.0)
        ax.text(*(b + stub * u), f" to $A_{i + 1}$", fontsize=7)
    ax.plot(*np.vstack([attach, attach[:1]]).T, color="C1", lw=1.5, label="EE at rest")
    mark(ax, points, [0, 1, 2])
    plots.set_equal_3d(ax, np.vstack([view[0], view[1], attach]))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=12, azim=-55)
    ax.legend(loc="upper left", fontsize=6)


def draw_slice(ax, robot, lengths, points, slice_points, grid_points) -> None:
    y = points["socp"][1]
    inner, outer = shells.shell_radii(robot, lengths)
    # View: the intersection's bounding box, widened by its own size on each side.
    box = shells.intersection_box(robot, lengths, grid_points)
    lo, hi = box if box is not None else (points["socp"] - outer.min(), points["socp"])
    pad = hi - lo
    x, z, count = shells.vertical_slice(robot, lengths, y, (lo[0] - pad[0], hi[0] + pad[0]),
                                           (lo[2] - pad[2], hi[2] + pad[2]), slice_points)
    n = robot.n_cables
    mesh = ax.pcolormesh(x, z, count, cmap=plots.plt.get_cmap("Blues", n + 1), vmin=-0.5,
                         vmax=n + 0.5, shading="auto")
    plots.plt.colorbar(mesh, ax=ax, ticks=range(n + 1), label="shells containing the point")
    ax.contour(x, z, count, levels=[n - 0.5], colors="C3", linewidths=1.2)
    t = np.linspace(0, 2 * np.pi, 600)
    for i, a in enumerate(robot.anchors):
        for r, style in ((inner[i], ":"), (outer[i], "-")):
            rr = r**2 - (y - a[1]) ** 2
            if rr > 0:
                ax.plot(a[0] + np.sqrt(rr) * np.cos(t), a[2] + np.sqrt(rr) * np.sin(t),
                        style, color="0.3", lw=0.6)
    mark(ax, points, [0, 2])
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(z[0], z[-1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"vertical slice y = {y:.4f} m (red: inside all {n} shells)", fontsize=8)
    ax.legend(loc="upper right", fontsize=6)


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    cfg = sm.params.workspace
    params = statics.StaticsParams.from_config(sm.params.statics)
    frame = pd.read_parquet(sm.input.dataset)
    row = dataset.pick_example(frame, robot, sm.params.angle_limit_deg,
                                 cfg["example_row"], cfg["example_fraction"])
    lengths = frame[dataset.length_columns(robot.n_cables)].to_numpy(float)[row]
    pose = frame[list(dataset.POSE_COLUMNS)].to_numpy(float)[row]
    points = lowest_points(robot, lengths, pose, params)
    gap_um = 1e6 * np.linalg.norm(points["socp"] - points["mujoco"])
    bound_mm = 1e3 * (points["mujoco"][2] - points["shells"][2])
    fig = plots.plt.figure(figsize=(11, 4.8))
    draw_3d(fig.add_subplot(1, 2, 1, projection="3d"), robot, lengths, pose, points,
            int(cfg["grid_points"]))
    draw_slice(fig.add_subplot(1, 2, 2), robot, lengths, points, int(cfg["slice_points"]),
               int(cfg["grid_points"]))
    plots.finish(fig, sm.output[0],
                 f"Fig. 5 (reproduced): workspace for lengths "
                 f"{np.round(1e3 * lengths, 1).tolist()} mm (dataset sample "
                 f"{dataset.sample_ids(frame)[row]})\nlowest point: SOCP vs MuJoCo "
                 # below 1 um the distance is solver noise, not a number worth printing
                 f"{'agree within 1 um' if gap_um < 1 else f'{gap_um:.0f} um apart'}; "
                 f"the outer shells' lowest point (projected onto the "
                 f"slice) lies {bound_mm:.2f} mm below the rest COM", fontsize=8)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
