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


def test_one_rounding_rule_for_every_printed_number():
    # 0.054435 is stored as 0.054434999...: printed 0.05443 wherever it is printed.
    assert comparison.display(0.054435) == "0.05443"
    assert comparison.display(0.0544350000001) == "0.05443"
    assert comparison.display(35000.0) == "35000" and comparison.display(math.nan) == ""
    table = pd.DataFrame({"id": ["a"], "published": [20.0], "ours": [0.054435],
                          "tolerance": ["±50 %"]})
    assert comparison.display_table(table)["ours"].tolist() == ["0.05443"]


def _exact_spec(bound):
    return {"mae": {"source": "errors.csv", "where": {"output": ["x"]}, "column": "mae",
                    "tolerance": 5.0, "better": "lower", "exact_below": bound},
            "kp": {"source": "config:control.kp"}, "claim_x": {"not_reproducible": "-"},
            "hw": {"not_reproducible": "-"}}


def test_an_exact_quantity_shows_exact_and_stays_out_of_the_biggest_differences(
        published, run_dir):
    table = comparison.compare(published, _exact_spec(1.5), {"control": {"kp": 3.4}}, run_dir)
    row = table.set_index("id").loc["mae"]
    assert math.isnan(row["ours"]) and row["tolerance"] == "exact: ours < 1.5 mm"
    assert comparison.display_table(table).set_index("id").loc["mae", "ours"] == "exact"
    assert "mae" not in comparison.biggest_differences(table)["id"].tolist()
    # Above the bound the number is shown and the row says it is not exact.
    table = comparison.compare(published, _exact_spec(0.5), {"control": {"kp": 3.4}}, run_dir)
    row = table.set_index("id").loc["mae"]
    assert row["ours"] == 1.0 and "not exact" in row["tolerance"]


@pytest.mark.parametrize(("target", "word"), [(1.2, "met"), (0.8, "missed")])
def test_a_goal_in_a_note_says_whether_the_row_meets_it(published, run_dir, target, word):
    spec = specs()
    spec["mae"] = dict(spec["mae"], where={"output": ["x"]},
                       note_values={"floor": {"source": "errors.csv", "where": {"output": ["y"]},
                                              "column": "mae"}},
                       note="floor {floor} mm", goal={"op": "<=", "value": target})
    table = comparison.compare(published, spec, {"control": {"kp": 3.4}}, run_dir)
    note = table.set_index("id").loc["mae", "note"]
    assert note == f"floor 2 mm; goal: ours <= {comparison.display(target)} mm: {word}"


def test_two_verdicts_of_one_error_get_a_sentence_only_when_they_differ():
    table = pd.DataFrame({"id": ["e_mm", "e_pct", "f_mm", "f_pct"],
                          "published": [20.0, 0.4, 20.0, 0.4], "ours": [3.0, 1.2, 3.0, 0.06],
                          "unit": ["mm", "%", "mm", "%"],
                          "verdict": ["better", "worse", "better", "better"]})
    out = comparison.same_quantity(table, [["e_mm", "e_pct"], ["f_mm", "f_pct"]])
    assert len(out) == 1 and out[0].startswith("`e_mm` is better in mm")
    assert "reference length of 5000 mm, ours over 250 mm" in out[0]
