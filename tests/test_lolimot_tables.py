"""Rows of the LoLiMoT tables (nn_errors, baselines) and the learning curves."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cablefk.learn.curves import check_sizes, learning_curves
from cablefk.learn.fk import OUTPUTS
from cablefk.report import lolimot_tables as tables

from .test_fk import synthetic_dataset

SETTINGS = {"k_sigma": 0.4, "validation_fraction": 0.25, "max_neurons": 40, "stop_window": 3,
            "stop_min_rel_gain": 0.02, "query_neuron_budget": None,
            "paper_neurons": dict.fromkeys(OUTPUTS, 3), "improved_features": "trilateration",
            "improved_max_neurons": 40, "improved_k_sigma": [0.333]}


def test_error_rows_carry_the_selection_and_units():
    true = np.zeros((4, 6))
    pred = np.tile([0.001, 0.002, 0.0, np.pi / 180, 0.0, 0.0], (4, 1))
    record = {o: {"rule": 5, "paper_rule": 7, "grown": 9, "cap": 50, "cap_binds": False,
                  "stop_reason": "rule"} for o in OUTPUTS}
    extent = dict.fromkeys(OUTPUTS, 100.0)
    rows = tables.error_rows("improved", "test", pred, true, dict.fromkeys(OUTPUTS, 4), extent,
                             record)
    by = {r["output"]: r for r in rows}
    assert by["x"]["mae"] == pytest.approx(1.0) and by["x"]["unit"] == "mm"
    assert by["alpha"]["mae"] == pytest.approx(1.0) and by["alpha"]["unit"] == "deg"
    assert by["y"]["mae_pct_extent"] == pytest.approx(2.0)
    assert by["z"]["rule_neurons"] == 5 and by["z"]["paper_rule_neurons"] == 7
    assert by["z"]["grown"] == 9 and by["z"]["cap_binds"] is False
    paper = tables.error_rows("paper", "test", pred, true, dict.fromkeys(OUTPUTS, 4), extent,
                              None)
    assert all(r["rule_neurons"] is None for r in paper)


def test_summary_ratios_against_each_reference():
    rows = [{"method": "LoLiMoT paper", **dict.fromkeys(tables.POSITION_COLUMNS, 2.0),
             **dict.fromkeys(tables.ANGLE_COLUMNS, 4.0)},
            {"method": "LoLiMoT improved", **dict.fromkeys(tables.POSITION_COLUMNS, 0.5),
             **dict.fromkeys(tables.ANGLE_COLUMNS, 1.0)},
            {"method": "MLP", **dict.fromkeys(tables.POSITION_COLUMNS, 1.0),
             **dict.fromkeys(tables.ANGLE_COLUMNS, 1.0)}]
    out = tables.summarise(pd.DataFrame(rows), ["LoLiMoT paper", "LoLiMoT improved"])
    mlp = out[out["method"] == "MLP"].iloc[0]
    assert mlp["position_mae_rel_paper"] == pytest.approx(0.5)
    assert mlp["position_mae_rel_improved"] == pytest.approx(2.0)
    assert mlp["angle_mae_rel_improved"] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="references"):
        tables.summarise(pd.DataFrame(rows), ["LoLiMoT validation"])
    notes = tables.baseline_notes(10, {"mlp_hidden": [[8], [16]], "mlp_alpha": [1e-4],
                                       "mlp_max_iter": 5, "rbf_subset": 50, "rbf_gamma": [1.0],
                                       "rbf_alpha": [1e-6, 1e-4], "eq5_samples": 2})
    assert "grid of 2 settings" in notes and "10 samples" in notes


def test_learning_curves_improve_with_data_and_nest():
    robot, L, pose = synthetic_dataset(2400)
    rows, growth = learning_curves(L[:2000], pose[:2000], L[2000:], pose[2000:], robot, SETTINGS,
                                   [200, 1600], ["x", "alpha"], np.random.default_rng(0))
    table = pd.DataFrame(rows)
    assert len(table) == 2 * 2 * 2  # recipes x sizes x outputs
    improved = table[table["recipe"] == "improved"].set_index(["output", "n_train"])
    assert improved.loc[("x", 1600), "test_mae"] < improved.loc[("x", 200), "test_mae"]
    assert (table[table["recipe"] == "paper"]["neurons"] == 3).all()
    assert (improved["neurons"] <= improved["grown"]).all()
    assert (improved["grown"] < 40).all()  # the rule stopped, not the cap
    g = pd.DataFrame(growth)
    assert set(g["output"]) == {"x", "alpha"} and (g["n_train"] == 1600).all()
    assert np.all(np.diff(g[g["output"] == "x"]["seconds"]) >= 0)
    with pytest.raises(ValueError, match="learning_curves.sizes"):
        check_sizes([5000], 2000)
    with pytest.raises(ValueError, match="learning_curves.outputs"):
        learning_curves(L, pose, L, pose, robot, SETTINGS, [100], ["w"],
                        np.random.default_rng(0))
