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
