"""Drawing helpers of the figures: block-diagram primitives and pictures of the MuJoCo model."""

import mujoco
import numpy as np
import pytest

from cablefk.physics import sim
from cablefk.report import diagram, mujoco_view, plots

from .conftest import paper_robot


def test_diagram_primitives_add_their_artists():
    fig, ax = plots.figure()
    assert diagram.block(ax, 1.0, 2.0, "PD", w=2.0, h=1.0) == (1.0, 0.5)
    assert diagram.junction(ax, 3.0, 2.0) == 0.16
    diagram.arrow(ax, (0.0, 0.0), (1.0, 0.0), "e")
    diagram.line(ax, [(0.0, 0.0), (1.0, 1.0), (2.0, 1.0)])
    assert len(ax.patches) == 2 and len(ax.lines) == 1
    assert {t.get_text() for t in ax.texts} >= {"PD", "Σ", "e"}
    plots.close(fig)


@pytest.mark.extended
def test_model_posed_rendered_or_drawn():
    robot = paper_robot()
    model = sim.build_model(robot, sim.SimParams())
    pose = np.array([0.01, -0.02, 0.08, 0.05, 0.0, 0.1])
    data = mujoco_view.data_at_pose(model, robot, pose)
    assert np.allclose(data.xpos[1], pose[:3])
    assert np.allclose(data.xmat[1].reshape(3, 3), robot.rotation(pose[3:]))
    image = mujoco_view.render(model, data, pose[:3], 0.5, size=(60, 80))
    assert image is None or image.shape == (60, 80, 3)
    fig = plots.plt.figure()
    ax = fig.add_subplot(projection="3d")
    mujoco_view.draw_model(ax, model, data)
    assert len(ax.lines) == model.ntendon + 12  # one path per tendon, 12 edges of the EE box
    plots.close(fig)
    assert isinstance(model, mujoco.MjModel)


# Settles and draws (~0.5 s): in make test.
@pytest.mark.extended
def test_shell_figures_draw_one_shell_and_the_intersection():
    from cablefk.physics import shells, statics
    from cablefk.report import shell_figures

    robot = paper_robot()
    lengths = robot.ik(np.array([0.0, 0.0, 0.08, 0.0, 0.0, 0.0]))
    rest = sim.settle(robot, lengths)
    inner, outer = shells.shell_radii(robot, lengths)
    fig = plots.plt.figure()
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    shell_figures.draw_shell_3d(ax3, robot.anchors[0], inner[0], outer[0], rest.pose[:3])
    ax = fig.add_subplot(1, 2, 2)
    shell_figures.draw_shell_slice(ax, robot.anchors[0], inner[0], outer[0], 0.014, lengths[0],
                                   zoom=True)
    assert len(ax.lines) >= 2 and len(ax3.collections) >= 2
    plots.close(fig)
    points = statics.lowest_points(robot, lengths, rest.pose, statics.StaticsParams(starts=2))
    fig = plots.plt.figure()
    ax = fig.add_subplot(1, 2, 2)
    shell_figures.draw_intersection_slice(ax, robot, lengths, points, 40, 16)
    assert "inside all 4 shells" in ax.get_title()
    plots.close(fig)


# Draws four axes (~0.3 s): in make test.
@pytest.mark.extended
def test_tick_helpers_label_mm_sparse_3d_and_log_axes():
    assert plots.mm_ticks()(0.025, 0) == "25" and plots.mm_ticks()(-0.06, 0) == "\u221260"
    fig = plots.plt.figure()
    ax = fig.add_subplot(projection="3d")
    ax.set(xlim=(0, 1), ylim=(0, 1), zlim=(0, 1))
    plots.sparse_3d_ticks(ax, 3)
    assert all(len(ticks) <= 5 for ticks in (ax.get_xticks(), ax.get_yticks(), ax.get_zticks()))
    plots.close(fig)
    fig, ax = plots.figure()
    ax.loglog([1, 2], [0.15, 3.0])
    plots.log_ticks(ax.yaxis)
    ax.set_ylim(0.15, 3.0)  # about a decade: one power of ten, labelled "10^0" alone by default
    fig.canvas.draw()
    labels = [t.get_text() for t in ax.get_yticklabels()
              if 0.15 <= t.get_position()[1] <= 3.0]
    assert labels == ["0.2", "0.5", "1", "2"]
    plots.close(fig)


def test_a_view_projects_world_points_and_crops_to_them():
    from types import SimpleNamespace

    camera = SimpleNamespace(pos=(0, 0, 1), forward=(0, 0, -1), up=(0, 1, 0), frustum_near=1.0,
                             frustum_bottom=-1.0, frustum_top=1.0, frustum_center=0.0,
                             frustum_width=0.0)
    view = mujoco_view.View(np.zeros((100, 200, 3), np.uint8), camera)
    assert np.allclose(view.pixels([[0, 0, 0], [1, 0.5, 0]]), [[100, 50], [150, 25]])
    image, corner = view.crop([[0, 0, 0], [1, 0.5, 0]], margin=0.0)
    assert corner == (100, 25) and image.shape[:2] == (26, 51)


# An offscreen render costs ~0.5 s here (software OpenGL): the renders run in make test.
@pytest.mark.extended
def test_a_render_looks_at_the_image_centre():
    robot = paper_robot()
    model = sim.build_model(robot, sim.SimParams())
    data = mujoco_view.data_at_pose(model, robot, np.array([0.01, -0.02, 0.08, 0, 0, 0]))
    rendered = mujoco_view.render_view(model, data, data.xpos[1], 0.5, size=(60, 80))
    if rendered is not None:  # a render looks at the image centre
        assert np.allclose(rendered.pixels([data.xpos[1]]), [[40, 30]], atol=0.5)
