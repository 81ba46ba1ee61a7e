"""The data path for 3 to 8 cables: sweep, settle, dataset table, kept rule, FK model, Table 1.

The smoke pipeline runs end to end on 3 and 4 cables; this checks the stages whose shapes
depend on the cable count for up to 8, on a few samples.
"""

import numpy as np
import pandas as pd
import pytest

from cablefk import FKModel, Robot
from cablefk.data import dataset, shards
from cablefk.data.sweeps import SweepParams
from cablefk.physics.sim import SimParams
from cablefk.report import geometry_table

from .conftest import REPO


def ring_robot(n: int) -> Robot:
    """``n`` anchors on a circle of radius 0.3 m at z = 0.4 m, attachments on one of 0.02 m."""
    ang = 2 * np.pi * np.arange(n) / n + 0.1
    anchors = np.c_[0.3 * np.cos(ang), 0.3 * np.sin(ang), np.full(n, 0.4)]
    attachments = np.c_[0.02 * np.cos(ang), 0.02 * np.sin(ang), np.zeros(n)]
    return Robot(anchors=anchors, attachments=attachments, mass=0.5,
                 inertia=[0.002, 0.002, 0.003])


@pytest.mark.parametrize("n", [3, 5, pytest.param(8, marks=pytest.mark.extended)])
def test_dataset_and_fk_model_for_n_cables(n):
    robot = ring_robot(n)
    sweeps = SweepParams(x=(-0.03, 0.03), y=(-0.03, 0.03), z=(0.1, 0.14),
                         spacing=(0.015, 0.015, 0.02))
    frame = shards.settle_sweeps(robot, sweeps, SimParams(), range(sweeps.n_sweeps))
    assert list(frame.columns[:n]) == dataset.length_columns(n)
    assert set(dataset.tension_columns(n)) <= set(frame.columns)
    kept = dataset.kept_mask(frame, 35.0)
    assert kept.sum() >= 0.9 * len(frame) > 0
    L, poses = dataset.dataset_arrays(frame, None, 35.0)
    assert L.shape == (kept.sum(), n) and poses.shape == (kept.sum(), 6)
    model = FKModel(2, "trilateration+lengths", robot).fit(L, poses)
    assert np.abs(model.predict(L) - poses)[:, :3].max() < 5e-3
    table, _ = geometry_table.table1(pd.read_csv(REPO / "workflow/data/table1_printed.csv"),
                                     {"anchors": robot.anchors.tolist(),
                                      "attachments": robot.attachments.tolist(),
                                      "mass": robot.mass, "inertia": [0.002, 0.002, 0.003]})
    assert len(table) == 2 * n + 2
