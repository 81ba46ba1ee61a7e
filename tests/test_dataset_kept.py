"""The dataset's kept rule at its boundaries (cablefk.data.dataset), on hand-made frames."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from cablefk.data import dataset

LIMIT_DEG = 30.0


def frame(angles_deg, converged=None, lengths=None, split=None) -> pd.DataFrame:
    """A two-cable dataset table with the given ``(m, 3)`` angles in degrees."""
    ang = np.radians(np.asarray(angles_deg, dtype=float))
    m = len(ang)
    data = {"l1": np.full(m, 0.3), "l2": np.full(m, 0.4), "x": 0.01, "y": 0.02, "z": 0.1,
            "alpha": ang[:, 0], "beta": ang[:, 1], "gamma": ang[:, 2]}
    if lengths is not None:
        data["l1"] = np.asarray(lengths, dtype=float)
    if converged is not None:
        data["converged"] = np.asarray(converged, dtype=bool)
    if split is not None:
        data["split"] = split
    return pd.DataFrame(data)


@pytest.mark.parametrize("column", [0, 1, 2])
def test_every_angle_is_limited_inclusive_in_degrees(column):
    just = math.nextafter(LIMIT_DEG, 0.0)
    rows = np.zeros((5, 3))
    rows[:, column] = [0.0, just, -just, LIMIT_DEG + 1e-6, -(LIMIT_DEG + 1e-6)]
    assert dataset.kept_mask(frame(rows), LIMIT_DEG).tolist() == [True, True, True, False,
                                                                     False]


def test_the_limit_itself_is_kept():
    f = frame([[0.0, 0.0, 0.0]])
    f["beta"] = math.radians(LIMIT_DEG)
    f.loc[1] = f.loc[0]
    f.loc[1, "gamma"] = -math.radians(LIMIT_DEG)
    assert dataset.kept_mask(f, LIMIT_DEG).tolist() == [True, True]


def test_unconverged_nan_pose_and_nan_length_are_not_kept():
    f = frame(np.zeros((4, 3)), converged=[True, False, True, True], lengths=[0.3, 0.3, 0.3,
                                                                              np.nan])
    f.loc[2, "x"] = np.nan
    assert dataset.kept_mask(f, LIMIT_DEG).tolist() == [True, False, False, False]
    assert dataset.converged_mask(f).tolist() == [True, False, False, True]


def test_nan_angle_is_not_kept_and_without_converged_column_all_converge():
    f = frame([[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]])
    assert "converged" not in f
    assert dataset.kept_mask(f, LIMIT_DEG).tolist() == [True, False]


def test_row_mask_by_split_with_and_without_the_angle_test():
    f = frame([[0, 0, 0], [40, 0, 0], [0, 0, 0], [0, 0, 0]],
              converged=[True, True, True, False], split=["train", "train", "test", "train"])
    assert dataset.row_mask(f, "train", LIMIT_DEG).tolist() == [True, False, False, False]
    assert dataset.row_mask(f, "train").tolist() == [True, True, False, False]
    assert dataset.row_mask(f, None, LIMIT_DEG).tolist() == [True, False, True, False]
    assert dataset.row_mask(f).tolist() == [True, True, True, False]
    L, P = dataset.dataset_arrays(f, "test", LIMIT_DEG)
    np.testing.assert_allclose(L, [[0.3, 0.4]])
    np.testing.assert_allclose(P, [[0.01, 0.02, 0.1, 0, 0, 0]])
    with pytest.raises(ValueError, match="split"):
        dataset.row_mask(f, "validation")
    with pytest.raises(ValueError, match="^dataset: no 'split' column$"):
        dataset.row_mask(f.drop(columns="split"), "train")


def test_cable_count_and_columns():
    f = frame(np.zeros((1, 3)))
    assert dataset.n_cables(f) == 2
    with pytest.raises(ValueError, match="missing"):
        dataset.n_cables(f.rename(columns={"l1": "l3"}))
    with pytest.raises(ValueError, match=r"^dataset: no cable-length columns l1\.\.ln$"):
        dataset.n_cables(f.drop(columns=["l1", "l2"]))
    assert dataset.columns(2) == [
        "l1", "l2", "x", "y", "z", "alpha", "beta", "gamma", "n_taut", "tension1", "tension2",
        "converged", "residual", "neutral", "steps", "status", "sweep", "commanded_x",
        "commanded_y", "commanded_z", "split"]
    # Other columns ending in digits are not cables.
    assert dataset.n_cables(f.assign(s1=1.0, t2=2.0)) == 2


def test_masks_are_boolean_and_arrays_float_whatever_the_column_dtypes():
    """0/1 converged flags, integer lengths, object columns (a CSV with blanks) all work."""
    f = frame(np.zeros((3, 3)), converged=[1, 0, 1])
    f["converged"] = f["converged"].astype(int)
    f["l1"] = [1, 2, 3]
    f["l2"] = pd.Series([0.4, 0.4, 0.4], dtype=object)
    f["x"] = pd.Series([0.01, 0.02, None], dtype=object)
    f["alpha"] = pd.Series([0.0, 0.0, 0.1], dtype=object)
    kept = dataset.kept_mask(f, LIMIT_DEG)
    assert kept.dtype == bool and kept.tolist() == [True, False, False]
    assert dataset.converged_mask(f).dtype == bool
    assert dataset.row_mask(f).tolist() == [True, False, False]
    L, P = dataset.dataset_arrays(f.assign(x=0.01), None, LIMIT_DEG)
    assert L.dtype == np.float64 and P.dtype == np.float64
    assert L.tolist() == [[1.0, 0.4], [3.0, 0.4]]


def test_one_nan_length_drops_only_its_row():
    f = frame(np.zeros((3, 3)), lengths=[0.3, np.nan, 0.3], split=["train"] * 3)
    assert dataset.row_mask(f, "train").tolist() == [True, False, True]
    assert dataset.row_mask(f).tolist() == [True, False, True]
