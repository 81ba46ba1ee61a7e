"""Drawing of the cable-shell figures: one cable's shell (Fig. 4) and the intersection of all
shells with its lowest points (Fig. 5). Only drawing: the geometry comes from
:mod:`cablefk.physics.shells` and :func:`cablefk.physics.statics.lowest_points`. Units: m.
"""

from __future__ import annotations

import numpy as np

from cablefk.physics import shells
from cablefk.report import plots


def sphere(centre: np.ndarray, radius: float, turn: float) -> tuple[np.ndarray, ...]:
    """Lower hemisphere surface with a cut-away quarter (azimuth 0..turn), for plot_surface."""
    az, pol = np.meshgrid(np.linspace(0.0, turn, 40), np.linspace(np.pi / 2, np.pi, 20))
    return (centre[0] + radius * np.sin(pol) * np.cos(az),
            centre[1] + radius * np.sin(pol) * np.sin(az),
            centre[2] + radius * np.cos(pol))


def draw_shell_3d(ax, anchor, inner, outer, com) -> None:
    """Fig. 4, left: one cable's shell (outer and inner lower hemispheres) around its anchor."""
    ax.plot_surface(*sphere(anchor, outer, 1.5 * np.pi), color="C0", alpha=0.25, linewidth=0)
    ax.plot_surface(*sphere(anchor, inner, 1.5 * np.pi), color="C1", alpha=0.45, linewidth=0)
    ax.scatter(*anchor, color="k", marker="s", s=20, label="anchor $A_i$")
    ax.scatter(*com, color="C3", s=14, label="rest COM of the sample")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    plots.set_equal_3d(ax, np.vstack([anchor + outer * np.array([[1, 1, 0], [-1, -1, -1.0]])]))
    ax.set_box_aspect((1, 1, 1), zoom=0.88)  # its z label clear of the next panel's y label
    ax.view_init(elev=18, azim=-60)
    plots.sparse_3d_ticks(ax)
    ax.legend(loc="upper left", fontsize=7)


def draw_shell_slice(ax, anchor, inner, outer, arm, length, zoom: bool) -> None:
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
        ax.xaxis.set_major_locator(plots.plt.MaxNLocator(5))  # the labels stay apart
        ax.set_title("zoom on the bottom: cable (grey) to $B_i$, EE (red) to the COM",
                     fontsize=8)
    else:
        ax.plot(*a2, "ks", ms=4, label="anchor $A_i$")
        ax.set_aspect("equal")
        ax.set_title("vertical slice through the anchor", fontsize=8)
        # Below the axes: inside, the legend covers the shell (the slice fills the panel).
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=2, fontsize=6)


#: Fig. 5's markers of the four lowest points (:func:`cablefk.physics.statics.lowest_points`).
MARKS = {"shells": ("v", "C4", "lowest point of the outer shells (lower bound)"),
         "socp": ("*", "C3", "SOCP at the MuJoCo orientation"),
         "eq5": ("o", "none", "eq. 5 (multi-start SLSQP)"),
         "mujoco": ("x", "k", "MuJoCo rest pose")}


#: Where solver output places something on a figure (a marker, the slice), it is placed at
#: this resolution, m: the SOCP and SLSQP points are accurate to about 1 um and differ by that
#: between CPUs, enough to move a marker's antialiased edge; 10 um is a twentieth of a pixel.
DRAW_RESOLUTION_M = 1e-5
#: The slice is drawn at the SOCP point's y to this resolution, m (the 4 decimals its title
#: prints): the shells' circles in the slice depend on y.
SLICE_RESOLUTION_M = 1e-4


def _placed(value, resolution: float) -> np.ndarray:
    return np.round(np.asarray(value, dtype=float) / resolution) * resolution


def mark(ax, points: dict[str, np.ndarray], dims: list[int]) -> None:
    """The four lowest points on ``ax``, coordinates ``dims`` of each (placed at
    :data:`DRAW_RESOLUTION_M`)."""
    for key, (marker, color, label) in MARKS.items():
        p = _placed(points[key][dims], DRAW_RESOLUTION_M)
        edge = "C2" if key == "eq5" else None
        ax.scatter(*p, marker=marker, s=70 if key == "eq5" else 40, facecolors=color,
                   edgecolors=edge, color=None if edge else color, label=label, zorder=5)


def draw_intersection_3d(ax, robot, lengths, pose, points, grid_points) -> None:
    """The intersection as a point cloud, zoomed on it; cables drawn as stubs to the anchors."""
    box = shells.intersection_box(robot, lengths, grid_points)
    attach = robot.attachment_points(pose)
    view = [points["socp"] - 0.03, points["socp"] + 0.03]
    if box is not None:
        inside = shells.points_inside(robot, lengths, box, grid_points)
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
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # a 6 cm box: more ticks run together
        axis.set_major_locator(plots.plt.MaxNLocator(3))
    # No legend here: the figure's one legend, below both panels (off the data), holds these
    # entries (Fig. 5's script).


def draw_intersection_slice(ax, robot, lengths, points, slice_points, grid_points) -> None:
    """Fig. 5, right: how many shells contain each point of the vertical slice through the
    SOCP point (its y at :data:`SLICE_RESOLUTION_M`), with every shell's circles and the lowest
    points."""
    y = float(_placed(points["socp"][1], SLICE_RESOLUTION_M))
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
    ax.xaxis.set_major_locator(plots.plt.MaxNLocator(6))  # the labels stay apart
    # No legend here: the slice's colour fills the whole panel, a legend inside covers data;
    # its entries are in the figure legend below the panels (Fig. 5's script).
