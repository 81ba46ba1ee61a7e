"""cablefk.data.sweeps: layer-by-layer back-and-forth IK sweeps at zero angles."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablefk.data import sweeps

from .conftest import load_repo_config, paper_robot

SMALL = sweeps.SweepParams(x=(-0.02, 0.02), y=(-0.05, 0.05), z=(0.05, 0.09),
                           spacing=(0.01, 0.02, 0.02))


@settings(max_examples=50, deadline=None)
@given(st.floats(-1, 1), st.floats(0, 1), st.floats(1e-3, 0.5))
def test_axis_points_cover_the_range_at_most_step_apart(low, width, step):
    pts = sweeps.axis_points(low, low + width, step)
    assert pts[0] == low and pts[-1] == pytest.approx(low + width)
    if pts.size > 1:
        assert np.diff(pts).max() <= step * (1 + 1e-9)
        assert np.diff(pts).min() > 0


def test_layers_are_back_and_forth_lines_with_small_steps():
    poses, sweep = sweeps.commanded_poses(SMALL)
    assert poses.shape == (SMALL.n_samples, 6) == (5 * 6 * 3, 6)
    assert np.all(poses[:, 3:] == 0.0)  # commanded angles are zero
    assert np.array_equal(np.unique(sweep), np.arange(SMALL.n_sweeps))
    assert np.all(np.diff(sweep) >= 0)  # sweeps in order, each contiguous
    for k in range(SMALL.n_sweeps):
        layer = poses[sweep == k, :3]
        assert np.ptp(layer[:, 2]) == 0.0  # one z per layer
        steps = np.linalg.norm(np.diff(layer, axis=0), axis=1)
        # Consecutive samples are neighbours, also across line ends (boustrophedon).
        assert steps.max() <= max(SMALL.spacing[:2]) + 1e-12
        assert len(np.unique(np.round(layer, 9), axis=0)) == len(layer)  # each point once
    first = poses[sweep == 0]
    assert first[0, 1] == -0.05 and first[5, 1] == 0.05 and first[6, 1] == 0.05


def test_line_axis_x_runs_lines_along_x():
    params = sweeps.SweepParams(x=(0, 0.04), y=(0, 0.02), z=(0.1, 0.1),
                                spacing=(0.01, 0.01, 0.01), line_axis="x")
    poses, _ = sweeps.commanded_poses(params)
    assert np.all(poses[:5, 1] == 0.0) and np.allclose(poses[:5, 0], np.linspace(0, 0.04, 5))
    assert np.allclose(poses[5:10, 0], np.linspace(0.04, 0, 5))


def test_sweep_subset_and_lengths_are_ik():
    robot = paper_robot()
    lengths, poses, sweep = sweeps.sweep_lengths(robot, SMALL, [2, 0])
    assert set(sweep.tolist()) == {0, 2} and sweep[0] == 2  # in the order asked
    np.testing.assert_allclose(lengths, robot.ik(poses))
    with pytest.raises(ValueError, match="sweeps"):
        sweeps.commanded_poses(SMALL, [3])


def test_within_angle_limit():
    poses = np.array([[0, 0, 0, 0.1, -0.7, 0.2], [0, 0, 0, 0.1, -0.8, 0.2], [np.nan] * 6])
    assert sweeps.within_angle_limit(poses, 45).tolist() == [True, False, False]


def test_config_sections_build_and_bad_ones_name_the_key():
    params = sweeps.SweepParams.from_config(load_repo_config()["sweeps"])
    assert params.n_samples > 53_000  # enough for the 45-deg filter to leave >= 53,000
    with pytest.raises(ValueError, match="sweeps.x"):
        sweeps.SweepParams(x=(0.1, -0.1), y=(0, 1), z=(0, 1), spacing=(1, 1, 1))
    with pytest.raises(ValueError, match="sweeps.spacing"):
        sweeps.SweepParams(x=(0, 1), y=(0, 1), z=(0, 1), spacing=(1, 0, 1))
    with pytest.raises(ValueError, match="unknown keys"):
        sweeps.SweepParams.from_config({"x": [0, 1], "y": [0, 1], "z": [0, 1],
                                        "spacing": [1, 1, 1], "step": 1})
