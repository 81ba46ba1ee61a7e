"""Contracts of cablefk.report.lolimot_tables stated in its docstrings and not pinned
elsewhere.

Checks: ``error_rows`` reads each output's own extent and neuron count and puts the largest
error (not the mean) in ``max_pct_extent``; ``accuracy_row`` counts the test rows and keys
the MAE by output and unit; ``summarise`` averages the three position (angle) columns, not
the largest.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cablefk.learn.fk import OUTPUTS
from cablefk.report import lolimot_tables as tables


def test_error_rows_use_each_outputs_extent_neurons_and_largest_error():
    true = np.zeros((4, 6))
    pred = np.zeros((4, 6))
    pred[:, 1] = [0.001, 0.001, 0.001, 0.005]  # y: mae 2 mm, max 5 mm
    extent = {o: 10.0 * (k + 1) for k, o in enumerate(OUTPUTS)}  # y: 20 mm
    neurons = {o: k + 2 for k, o in enumerate(OUTPUTS)}
    rows = tables.error_rows("validation", "test", pred, true, neurons, extent, None)
    by = {r["output"]: r for r in rows}
    assert by["y"]["extent"] == 20.0 and by["y"]["neurons"] == 3
    assert by["y"]["mae_pct_extent"] == pytest.approx(100 * 2.0 / 20.0)
    assert by["y"]["max_pct_extent"] == pytest.approx(100 * 5.0 / 20.0)
    assert by["gamma"]["neurons"] == 7 and by["gamma"]["extent"] == 60.0


def test_accuracy_row_counts_rows_and_names_units():
    true = np.zeros((3, 6))
    pred = np.zeros((3, 6))
    pred[:, 2] = 0.002
    pred[:, 5] = np.deg2rad(3.0)
    row = tables.accuracy_row("MLP", pred, true, "n")
    assert row["n_test"] == 3 and row["method"] == "MLP" and row["notes"] == "n"
    assert row["mae_z_mm"] == pytest.approx(2.0)
    assert row["mae_gamma_deg"] == pytest.approx(3.0)
    assert row["mae_x_mm"] == 0.0


def test_summarise_averages_the_columns():
    position = dict(zip(tables.POSITION_COLUMNS, [1.0, 2.0, 6.0], strict=True))
    angle = dict(zip(tables.ANGLE_COLUMNS, [3.0, 0.0, 0.0], strict=True))
    row = {"method": "LoLiMoT paper", **position, **angle}
    out = tables.summarise(pd.DataFrame([row]), [])
    assert out["mae_position_mm"].iloc[0] == pytest.approx(3.0)
    assert out["mae_angle_deg"].iloc[0] == pytest.approx(1.0)
