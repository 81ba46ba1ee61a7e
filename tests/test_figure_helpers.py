"""Drawing helpers of the figures: block-diagram primitives and pictures of the MuJoCo model."""

import mujoco
import numpy as np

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
