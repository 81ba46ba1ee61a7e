"""The SOCP validation's per-sample judgement, summary and notes, on three hand-made samples."""

import numpy as np
import pytest

from cablefk.report import validation

WEIGHT, POS_TOL, FRAC = 5.0, 1e-4, 0.01


def errors():
    res = {"status": np.array(["optimal", "optimal", "infeasible"]),
           "position_error_m": np.array([1e-5, 3e-4, np.nan]),
           "tension_error_n": np.array([0.01, 0.02, np.nan]),
           "n_taut_socp": np.array([4, 3, 0]),
           "taut": np.array([[True, True], [True, False], [False, False]]),
           "tension": np.array([[1.0, 2.0], [0.3, 0.0], [0.0, 0.0]])}
    sim_tension = np.array([[1.0, 2.0], [0.0, 0.0], [1.0, 1.0]])  # sample 1: cable 0 disputed
    return validation.sample_errors(np.array([10, 11, 12]), res, sim_tension,
                                    np.array([True, False, True]), WEIGHT, POS_TOL, FRAC)


def test_sample_errors_flag_failures_and_disputed_cables():
    e = errors()
    assert e["fails"].tolist() == [False, True, True]  # position beyond goal; not optimal
    assert e["taut_agrees"].tolist() == [True, False, False]
    assert e["disputed_tension_n"].tolist() == pytest.approx([0.0, 0.3, 1.0])


def test_summary_counts_each_subset():
    e = errors()
    table = validation.summary(e, validation.subsets(e), WEIGHT, POS_TOL, FRAC)
    assert list(table.columns) == validation.SUMMARY_COLUMNS
    everything, kept = table.to_dict("records")
    assert (everything["count"], everything["socp_optimal"], everything["failing"]) == (3, 2, 2)
    assert everything["position_max_mm"] == pytest.approx(0.3)
    assert everything["position_within_tol_pct"] == pytest.approx(50.0)
    assert (kept["count"], kept["socp_optimal"], kept["failing"]) == (2, 1, 1)
    assert kept["taut_set_agrees_pct"] == pytest.approx(100.0)


def test_an_empty_subset_gives_nan_not_an_error():
    e = errors()
    table = validation.summary(e, {"none": np.zeros(3, bool)}, WEIGHT, POS_TOL, FRAC)
    assert table["count"].item() == 0 and np.isnan(table["position_max_mm"].item())


def test_notes_list_the_failing_samples():
    text = validation.notes(errors(), 5, 3, 2, "cvxpy", WEIGHT, POS_TOL, FRAC)
    assert text.startswith("Dataset: 5 rows, 3 converged (validated), 2 kept.")
    assert "within 0.1 mm" in text and "(0.05 N)" in text
    assert text.endswith("Failing samples (2): 11, 12.")


# The goals scale with the weight (sample_errors' and summary's docstrings: "tension goal as a
# fraction of the weight"): a sample whose tension error is 0.6 % of the weight passes on a
# 0.05 N, a 5 N and a 500 N robot alike, and one at 1.5 % fails on each.
@pytest.mark.parametrize("weight", [0.05, 5.0, 500.0])
def test_the_tension_goal_scales_with_the_weight(weight):
    res = {"status": np.array(["optimal", "optimal"]),
           "position_error_m": np.array([1e-5, 1e-5]),
           "tension_error_n": np.array([0.006, 0.015]) * weight,
           "n_taut_socp": np.array([2, 2]),
           "taut": np.ones((2, 2), bool), "tension": np.full((2, 2), weight / 2)}
    e = validation.sample_errors(np.array([0, 1]), res, np.full((2, 2), weight / 2),
                                 np.ones(2, bool), weight, POS_TOL, FRAC)
    assert e["fails"].tolist() == [False, True]
    table = validation.summary(e, {"all": np.ones(2, bool)}, weight, POS_TOL, FRAC)
    row = table.iloc[0]
    assert row["tension_within_tol_pct"] == pytest.approx(50.0)
    assert row["tension_max_pct_of_weight"] == pytest.approx(1.5)
    assert row["failing"] == 1
    assert f"({FRAC * weight:.4g} N)" in validation.notes(e, 2, 2, 2, "cvxpy", weight,
                                                          POS_TOL, FRAC)


def test_a_good_sample_of_a_5_newton_robot_passes():
    res = {"status": np.array(["optimal"]), "position_error_m": np.array([5e-5]),
           "tension_error_n": np.array([0.04]), "n_taut_socp": np.array([3]),
           "taut": np.ones((1, 3), bool), "tension": np.ones((1, 3))}
    e = validation.sample_errors(np.array([7]), res, np.ones((1, 3)), np.ones(1, bool),
                                 5.0, POS_TOL, FRAC)
    assert not e["fails"].item()  # 0.04 N is within 1 % of 5 N


def test_summary_statistics_are_the_max_p99_and_median():
    """The summary's columns by their names: largest, 99th percentile, median (mm and N)."""
    n = 200
    res = {"status": np.array(["optimal"] * n), "position_error_m": np.arange(n) * 1e-6,
           "tension_error_n": np.arange(n)[::-1] * 1e-4, "n_taut_socp": np.full(n, 4),
           "taut": np.ones((n, 2), bool), "tension": np.ones((n, 2))}
    e = validation.sample_errors(np.arange(n), res, np.ones((n, 2)), np.ones(n, bool),
                                 WEIGHT, POS_TOL, FRAC)
    row = validation.summary(e, {"all": np.ones(n, bool)}, WEIGHT, POS_TOL, FRAC).iloc[0]
    pos_mm, ten = np.arange(n) * 1e-3, np.arange(n) * 1e-4
    assert row["position_max_mm"] == pytest.approx(pos_mm.max())
    assert row["position_p99_mm"] == pytest.approx(np.percentile(pos_mm, 99))
    assert row["position_median_mm"] == pytest.approx(np.median(pos_mm))
    assert row["tension_max_n"] == pytest.approx(ten.max())
    assert row["tension_p99_n"] == pytest.approx(np.percentile(ten, 99))
    assert row["tension_median_n"] == pytest.approx(np.median(ten))
