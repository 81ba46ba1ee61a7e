"""Contracts of cablefk.data.sweeps stated in its docstrings and not pinned elsewhere.

Checks: ``SweepParams`` accepts ``low == high`` (both ends included, one point) and refuses
a bad ``line_axis`` and missing config keys, with ``line_axis`` defaulting to ``"y"``;
``n_sweeps``/``n_samples`` count the layers and points; ``axis_points`` does not gain a point
on a whole number of steps; ``commanded_poses`` refuses negative sweep indices and returns
an empty table for no sweeps; ``within_angle_limit`` is inclusive at the limit (degrees).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from cablefk.data import sweeps


def test_a_degenerate_range_is_one_point():
    params = sweeps.SweepParams(x=(0.1, 0.1), y=(0.0, 0.04), z=(0.2, 0.2),
                                spacing=(0.01, 0.01, 0.01))
    assert params.n_sweeps == 1
    assert params.n_samples == 1 * 5 * 1
    poses, _ = sweeps.commanded_poses(params)
    assert np.all(poses[:, 0] == 0.1) and np.all(poses[:, 2] == 0.2)


def test_counts_are_products_of_the_axis_points():
    params = sweeps.SweepParams(x=(0.0, 0.03), y=(0.0, 0.05), z=(0.0, 0.1),
                                spacing=(0.01, 0.01, 0.05))
    assert params.n_sweeps == 3  # z layers 0, 0.05, 0.1
    assert params.n_samples == 4 * 6 * 3
    assert len(sweeps.commanded_poses(params)[0]) == params.n_samples


def test_a_whole_number_of_steps_gains_no_point():
    pts = sweeps.axis_points(0.1, 0.4, 0.1)  # (0.4 - 0.1) / 0.1 = 3.0000000000000004
    np.testing.assert_allclose(pts, [0.1, 0.2, 0.3, 0.4])
    assert sweeps.axis_points(0.0, 0.7, 0.1).size == 8  # 0.7 / 0.1 = 6.999999999999999


def test_bad_line_axis_is_refused():
    with pytest.raises(ValueError, match="sweeps.line_axis"):
        sweeps.SweepParams(x=(0, 1), y=(0, 1), z=(0, 1), spacing=(1, 1, 1), line_axis="z")


def test_from_config_refuses_missing_keys_and_defaults_line_axis():
    with pytest.raises(ValueError, match=r"missing keys \['spacing'\]"):
        sweeps.SweepParams.from_config({"x": [0, 1], "y": [0, 1], "z": [0, 1]})
    params = sweeps.SweepParams.from_config({"x": [0, 1], "y": [0, 1], "z": [0, 1],
                                             "spacing": [1, 1, 1]})
    assert params.line_axis == "y"


def test_negative_sweep_indices_are_refused():
    params = sweeps.SweepParams(x=(0, 0.01), y=(0, 0.01), z=(0, 0.02),
                                spacing=(0.01, 0.01, 0.01))
    with pytest.raises(ValueError, match="sweeps: indices"):
        sweeps.commanded_poses(params, [-1])


def test_no_sweeps_give_an_empty_table():
    params = sweeps.SweepParams(x=(0, 0.01), y=(0, 0.01), z=(0, 0.02),
                                spacing=(0.01, 0.01, 0.01))
    poses, sweep = sweeps.commanded_poses(params, [])
    assert poses.shape == (0, 6) and sweep.shape == (0,)


def test_angle_limit_is_inclusive_and_in_degrees():
    edge = math.radians(30.0)
    poses = np.array([[0, 0, 0, edge, -edge, 0.0], [0, 0, 0, 0.0, 0.0, -edge * (1 + 1e-9)]])
    assert sweeps.within_angle_limit(poses, 30.0).tolist() == [True, False]
