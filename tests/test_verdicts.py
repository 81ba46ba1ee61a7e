"""The verdict rules of cablefk.report.comparison on numbers other than 1.

Written against planted bugs (docs/mutation.md): a relative tolerance not scaled by the
published value, a tolerance boundary moved, a direction of improvement swapped, an
aggregation or scale dropped.
"""

from __future__ import annotations

import math

import pandas as pd
import pytest

from cablefk.report.comparison import biggest_differences, compare, judge, our_value, summary


@pytest.mark.parametrize("ours, verdict", [
    (215.0, "reproduced"), (185.0, "reproduced"), (219.9, "reproduced"), (220.0, "reproduced"),
    (225.0, "differs"), (175.0, "differs"), (220.5, "differs")])
def test_relative_tolerance_is_a_fraction_of_the_published_value(ours, verdict):
    assert judge(200.0, ours, {"rel_tolerance": 0.1}) == (verdict, "±10 %")


def test_relative_tolerance_of_a_negative_published_value():
    assert judge(-200.0, -215.0, {"rel_tolerance": 0.1})[0] == "reproduced"
    assert judge(-200.0, -225.0, {"rel_tolerance": 0.1})[0] == "differs"


@pytest.mark.parametrize("ours, better, verdict", [
    (230.0, "lower", "worse"), (170.0, "lower", "better"),
    (230.0, "higher", "better"), (170.0, "higher", "worse"),
    (230.0, None, "differs"), (170.0, None, "differs")])
def test_direction_of_improvement_outside_the_tolerance(ours, better, verdict):
    spec = {"rel_tolerance": 0.1} if better is None else {"rel_tolerance": 0.1, "better": better}
    assert judge(200.0, ours, spec)[0] == verdict


@pytest.mark.parametrize("ours, verdict", [(7.0, "reproduced"), (3.0, "reproduced"),
                                           (7.01, "worse"), (2.99, "better")])
def test_absolute_tolerance_is_in_the_published_unit(ours, verdict):
    assert judge(5.0, ours, {"tolerance": 2.0, "better": "lower"}) == (verdict, "±2")


def test_no_tolerance_means_equal_only():
    assert judge(3.4, 3.4, {}) == ("reproduced", "±0")
    assert judge(3.4, 3.41, {})[0] == "differs"


@pytest.mark.parametrize("op, ours, verdict", [
    (">=", 0.99, "reproduced"), (">=", 0.98, "differs"), (">", 0.99, "differs"),
    ("<=", 0.99, "reproduced"), ("<", 0.99, "differs"), ("<", 0.5, "reproduced")])
def test_claims_compare_ours_with_the_threshold(op, ours, verdict):
    got = judge(math.nan, ours, {"claim": {"op": op, "threshold": 0.99}})
    assert got == (verdict, f"claim holds if ours {op} 0.99")


def table_reader(frames):
    return lambda rel: frames[rel]


@pytest.mark.parametrize("agg, expected", [("mean", 4.0), ("max", 6.0), ("min", 2.0),
                                           ("sum", 12.0), ("first", 2.0), ("count", 3.0)])
def test_aggregations_and_scale(agg, expected):
    frame = pd.DataFrame({"k": ["a", "a", "a", "b"], "v": [2.0, 4.0, 6.0, 100.0]})
    spec = {"source": "t.csv", "where": {"k": "a"}, "column": "v", "agg": agg, "scale": 1e3}
    assert our_value(spec, {}, table_reader({"t.csv": frame})) == pytest.approx(expected * 1e3)


def test_list_of_columns_is_averaged_row_by_row_and_ratios_nest():
    frame = pd.DataFrame({"a": [1.0, 3.0], "b": [3.0, 5.0], "c": [10.0, 0.0]})
    read = table_reader({"t.csv": frame})
    assert our_value({"source": "t.csv", "column": ["a", "b"], "agg": "max"}, {}, read) == 4.0
    spec = {"source": "t.csv", "column": "a", "agg": "sum",
            "times": {"source": "config:x.y"}, "divide_by": {"source": "t.csv", "column": "c"}}
    assert our_value(spec, {"x": {"y": 5}}, read) == pytest.approx(4.0 * 5 / 10.0)


def test_spearman_trend():
    frame = pd.DataFrame({"size": [1.0, 2.0, 3.0, 4.0], "err": [1.0, 3.0, 2.0, 4.0]})
    spec = {"source": "t.csv", "column": "err", "agg": "spearman", "against": "size"}
    assert our_value(spec, {}, table_reader({"t.csv": frame})) == pytest.approx(0.8)


def test_missing_filter_column_is_named():
    frame = pd.DataFrame({"v": [1.0]})
    with pytest.raises(KeyError, match="no column 'k'"):
        our_value({"source": "t.csv", "where": {"k": 1}, "column": "v"}, {},
                  table_reader({"t.csv": frame}))


def test_compare_with_a_relative_tolerance_end_to_end(tmp_path):
    pd.DataFrame({"v": [215.0]}).to_csv(tmp_path / "t.csv", index=False)
    published = pd.DataFrame({"id": ["a", "b"], "value": [200.0, 190.0], "unit": ["ms", "ms"]})
    specs = {"a": {"source": "t.csv", "column": "v", "rel_tolerance": 0.1, "note": "n"},
             "b": [{"source": "t.csv", "column": "v", "rel_tolerance": 0.1},
                   {"variant": "ext", "source": "t.csv", "column": "v", "rel_tolerance": 0.5}]}
    table = compare(published, specs, {}, tmp_path).set_index("id")
    assert table.loc["a", "verdict"] == "reproduced" and table.loc["a", "note"] == "n"
    assert table.loc["b", "verdict"] == "differs"
    assert table.loc["b@ext", "verdict"] == "reproduced"
    assert table.loc["b@ext", "published"] == 190.0 and table.loc["b@ext", "ours"] == 215.0
    counts = summary(table.reset_index()).set_index("verdict")["rows"]
    assert counts["reproduced"] == 2 and counts["differs"] == 1 and counts.sum() == 3


def test_biggest_differences_rank_by_log_ratio():
    table = pd.DataFrame({"id": ["a", "b", "c", "d"], "published": [10.0, 10.0, 10.0, 0.0],
                          "ours": [11.0, 1.0, 1000.0, 5.0], "unit": "-", "verdict": "differs"})
    top = biggest_differences(table, k=2)
    assert list(top["id"]) == ["c", "b"]
    assert top["ratio"].tolist() == pytest.approx([100.0, 0.1])


def test_rows_carry_every_field_of_their_spec(tmp_path, monkeypatch):
    pd.DataFrame({"v": [3.0]}).to_csv(tmp_path / "t.csv", index=False)
    published = pd.DataFrame({"id": ["a", "hw", "blank"], "value": [2.0, 7.0, ""],
                              "unit": ["mm", "s", "-"]}, dtype=object)
    specs = {"a": {"source": "t.csv", "column": "v", "tolerance": 0.5},
             "hw": {"not_reproducible": "hardware"},
             "blank": {"source": "t.csv", "column": "v", "claim": {"op": ">", "threshold": 1}}}
    monkeypatch.chdir(tmp_path)  # the default run directory is the working directory
    table = compare(published, specs, {})
    assert list(table.columns) == ["id", "published", "ours", "unit", "verdict", "tolerance",
                                   "note"]
    rows = table.to_dict("records")
    assert rows[0] == {"id": "a", "published": 2.0, "ours": 3.0, "unit": "mm",
                       "verdict": "differs", "tolerance": "±0.5", "note": ""}
    assert math.isnan(rows[1].pop("ours")) and math.isnan(rows[2].pop("published"))
    assert rows[1] == {"id": "hw", "published": 7.0, "unit": "s",
                       "verdict": "not reproducible here", "tolerance": "", "note": "hardware"}
    assert rows[2] == {"id": "blank", "ours": 3.0, "unit": "-", "verdict": "reproduced",
                       "tolerance": "claim holds if ours > 1", "note": ""}


def test_a_published_id_without_spec_is_named():
    published = pd.DataFrame({"id": ["a", "b"], "value": [1.0, 2.0], "unit": ["-", "-"]})
    with pytest.raises(KeyError, match=r"no spec for published ids \['b'\]"):
        compare(published, {"a": {"not_reproducible": "x"}}, {})


def test_empty_filter_error_names_the_filter():
    read = table_reader({"t.csv": pd.DataFrame({"k": ["a"], "v": [1.0]})})
    with pytest.raises(ValueError, match=r"no row of t.csv matches \{'k': 'zz'\}"):
        our_value({"source": "t.csv", "where": {"k": "zz"}, "column": "v"}, {}, read)


def test_nested_specs_read_tables_and_config():
    read = table_reader({"t.csv": pd.DataFrame({"v": [6.0]}), "u.csv": pd.DataFrame({"w": [2.0]})})
    spec = {"source": "config:a", "times": {"source": "u.csv", "column": "w"},
            "divide_by": {"source": "config:b"}}
    assert our_value(spec, {"a": 3.0, "b": 4.0}, read) == pytest.approx(3.0 * 2.0 / 4.0)


def test_biggest_differences_defaults_to_five_and_puts_a_zero_value_first():
    table = pd.DataFrame({"id": list("abcdefg"), "published": [10.0] * 5 + [0.5, 0.0],
                          "ours": [11.0, 12.0, 13.0, 14.0, 0.0, 0.05, 5.0],
                          "unit": "-", "verdict": "differs"})
    top = biggest_differences(table)
    # Zero published is left out; ours = 0 is the largest gap; 0.5 published is kept.
    assert list(top["id"]) == ["e", "f", "d", "c", "b"]
