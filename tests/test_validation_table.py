"""The SOCP validation's per-sample judgement, summary and notes, on three hand-made samples."""

import numpy as np
import pandas as pd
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


def test_sample_error_columns_and_goals_are_inclusive():
    """The per-sample frame's columns; an error exactly at a goal is within it, a tension
    exactly at DISPUTE_N does not dispute a cable (more than DISPUTE_N does)."""
    d = validation.DISPUTE_N
    res = {"status": np.array(["optimal"] * 3), "position_error_m": np.array([POS_TOL] * 3),
           "tension_error_n": np.array([FRAC * WEIGHT] * 3), "n_taut_socp": np.array([2, 1, 1]),
           "taut": np.array([[True, True], [True, False], [True, True]]),
           "tension": np.array([[1.0, 1.0], [1.0, 0.0], [1.0, d]])}
    sim = np.array([[1.0, 1.0], [1.0, d], [1.0, 0.0]])
    e = validation.sample_errors(np.arange(3), res, sim, np.ones(3, bool), WEIGHT, POS_TOL, FRAC)
    assert list(e.columns) == ["sample_id", "status", "position_error_m", "tension_error_n",
                               "n_taut_socp", "taut_agrees", "disputed_tension_n", "fails",
                               "kept"]
    assert e["n_taut_socp"].tolist() == [2, 1, 1]
    assert not e["fails"].any()
    assert e["taut_agrees"].all()
    table = validation.summary(e, {"all": np.ones(3, bool)}, WEIGHT, POS_TOL, FRAC)
    assert table["position_within_tol_pct"].item() == 100.0
    assert table["tension_within_tol_pct"].item() == 100.0
    res["tension"][2, 1] = sim[1, 1] = np.nextafter(d, 1.0)
    e = validation.sample_errors(np.arange(3), res, sim, np.ones(3, bool), WEIGHT, POS_TOL, FRAC)
    assert e["taut_agrees"].tolist() == [True, False, False]


def test_subset_names_and_the_share_of_agreeing_taut_sets():
    e = errors()
    assert list(validation.subsets(e)) == ["all converged", "kept (angles within limit)"]
    table = validation.summary(e, {"optimal": np.array([True, True, False])}, WEIGHT, POS_TOL,
                               FRAC)
    row = table.iloc[0]
    assert row["samples"] == "optimal"
    assert row["taut_set_agrees_pct"] == pytest.approx(50.0)  # one of the two optimal samples
    assert row["disputed_cable_tension_max_n"] == pytest.approx(0.3)


def test_notes_state_the_goals_and_cut_the_list_at_50():
    e = pd.DataFrame({"sample_id": np.arange(60), "fails": [True] * 51 + [False] * 9})
    text = validation.notes(e, 60, 60, 60, "cvxpy", WEIGHT, POS_TOL, FRAC)
    first_50 = ", ".join(str(i) for i in range(50))
    assert text.endswith(f"Failing samples (51): {first_50} ....")
    assert "tensions within 1 % of the weight (0.05 N)" in text
    assert "position within 0.1 mm" in text and "more than 1 mN" in text
    fifty = validation.notes(e.iloc[:50].assign(fails=True), 50, 50, 50, "cvxpy", WEIGHT,
                             POS_TOL, FRAC)
    assert fifty.endswith(f"Failing samples (50): {first_50}.")
    none = validation.notes(e.assign(fails=False), 60, 60, 60, "cvxpy", WEIGHT, POS_TOL, FRAC)
    assert none.endswith("Failing samples (0): none.")
