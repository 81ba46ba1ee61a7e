"""Comparison with the paper: values come from tables or config, verdicts follow the spec."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from cablefk.report import comparison


@pytest.fixture
def published() -> pd.DataFrame:
    return pd.DataFrame({
        "id": ["mae", "kp", "claim_x", "hw"],
        "value": [20.0, 3.4, math.nan, math.nan],
        "unit": ["mm", "1/s", "claim", "-"],
    })


@pytest.fixture
def run_dir(tmp_path):
    pd.DataFrame({"output": ["x", "y", "z", "alpha"], "split": "test",
                  "mae": [1.0, 2.0, 3.0, 9.0]}).to_csv(tmp_path / "errors.csv", index=False)
    pd.DataFrame({"metric": ["unique_share"], "value": [0.998]}).to_csv(
        tmp_path / "uniq.csv", index=False)
    return tmp_path


def specs(mae_better="lower"):
    return {
        "mae": {"source": "errors.csv", "where": {"output": ["x", "y", "z"], "split": "test"},
                "column": "mae", "agg": "mean", "tolerance": 5.0, "better": mae_better},
        "kp": {"source": "config:control.kp", "tolerance": 0.0},
        "claim_x": {"source": "uniq.csv", "where": {"metric": "unique_share"},
                    "column": "value", "claim": {"op": ">=", "threshold": 0.99}},
        "hw": {"not_reproducible": "hardware experiment"},
    }


def test_values_are_read_and_judged(published, run_dir):
    table = comparison.compare(published, specs(), {"control": {"kp": 3.4}}, run_dir)
    got = table.set_index("id")
    assert got.loc["mae", "ours"] == pytest.approx(2.0)
    assert got.loc["mae", "verdict"] == "better"
    assert got.loc["kp", "verdict"] == "reproduced"
    assert got.loc["claim_x", "verdict"] == "reproduced"
    assert got.loc["hw", "verdict"] == "not reproducible here"
    assert math.isnan(got.loc["hw", "ours"])


def test_worse_differs_and_failed_claim(published, run_dir):
    s = specs(mae_better=None)
    s["claim_x"]["claim"]["threshold"] = 0.9999
    table = comparison.compare(published, s, {"control": {"kp": 0.75}}, run_dir).set_index("id")
    assert table.loc["mae", "verdict"] == "differs"
    assert table.loc["kp", "verdict"] == "differs"
    assert table.loc["claim_x", "verdict"] == "differs"
    s = specs(mae_better="higher")
    table = comparison.compare(published, s, {"control": {"kp": 3.4}}, run_dir).set_index("id")
    assert table.loc["mae", "verdict"] == "worse"


def test_every_published_id_needs_a_spec(published, run_dir):
    s = specs()
    del s["kp"]
    with pytest.raises(KeyError, match="kp"):
        comparison.compare(published, s, {}, run_dir)


def test_a_filter_that_matches_nothing_is_an_error(published, run_dir):
    s = specs()
    s["mae"]["where"] = {"output": "w"}
    with pytest.raises(ValueError, match="no row"):
        comparison.compare(published, s, {"control": {"kp": 3.4}}, run_dir)


def test_summary_counts_every_verdict(published, run_dir):
    table = comparison.compare(published, specs(), {"control": {"kp": 3.4}}, run_dir)
    counts = comparison.summary(table).set_index("verdict")["rows"]
    assert counts.sum() == len(table) and counts["better"] == 1
    top = comparison.biggest_differences(table, k=1)
    assert top["id"].tolist() == ["mae"]


def test_trend_and_ratio_specs(tmp_path):
    pd.DataFrame({"d": [0, 20, 40, 60], "err": [1.0, 2.0, 2.5, 4.0]}).to_csv(
        tmp_path / "size.csv", index=False)
    published = pd.DataFrame({"id": ["claim_trend", "claim_ratio"], "value": [math.nan] * 2,
                              "unit": ["claim"] * 2})
    s = {"claim_trend": {"source": "size.csv", "column": "err", "agg": "spearman",
                         "against": "d", "claim": {"op": ">=", "threshold": 0.9}},
         "claim_ratio": {"source": "size.csv", "where": {"d": 60}, "column": "err",
                         "divide_by": {"source": "size.csv", "where": {"d": 0}, "column": "err"},
                         "times": {"source": "config:k"},
                         "claim": {"op": ">", "threshold": 1.0}}}
    table = comparison.compare(published, s, {"k": 0.5}, tmp_path).set_index("id")
    assert table.loc["claim_trend", "ours"] == pytest.approx(1.0)
    assert table.loc["claim_ratio", "ours"] == pytest.approx(2.0)
    assert (table["verdict"] == "reproduced").all()


def test_variants_stand_beside_the_primary_row(published, run_dir):
    s = specs()
    s["mae"] = [s["mae"], {**s["mae"], "variant": "alpha", "where": {"output": "alpha"}}]
    table = comparison.compare(published, s, {"control": {"kp": 3.4}}, run_dir).set_index("id")
    assert table.loc["mae", "ours"] == pytest.approx(2.0)
    assert table.loc["mae@alpha", "ours"] == pytest.approx(9.0)
    assert table.loc["mae@alpha", "verdict"] == "better"


def test_a_timing_claim_carries_its_verdict_but_not_its_number(published, run_dir):
    s = specs()
    s["claim_x"] = {**s["claim_x"], "timing": "reports/performance.csv, x"}
    row = comparison.compare(published, s, {"control": {"kp": 3.4}}, run_dir).set_index(
        "id").loc["claim_x"]
    assert row["verdict"] == "reproduced" and math.isnan(row["ours"])
    assert "reports/performance.csv, x" in row["note"]
    s["claim_x"]["claim"] = {"op": ">=", "threshold": 1.5}
    row = comparison.compare(published, s, {"control": {"kp": 3.4}}, run_dir).set_index(
        "id").loc["claim_x"]
    assert row["verdict"] == "differs"
