"""Compare the pipeline's numbers with the paper's, one published id at a time.

A *spec* says, for each id of ``published.csv``, where our value comes from and how to judge
it. Our value is always read from a table the pipeline wrote (or from the config the run
used), never typed in. Spec entry keys:

- ``source``: a table path (CSV) relative to the run's directory, or ``config:<dotted.key>``.
- ``where``: ``{column: value}`` filters on the table (optional).
- ``column``: the column holding the number (a list: their mean, row by row).
- ``agg``: how to reduce the filtered rows (``mean``, ``max``, ``min``, ``sum``, ``first``,
  ``count``; default ``first``).
- ``scale``: factor applied to our value to bring it to the published unit (default 1).
- ``agg: spearman`` with ``against: <column>``: the rank correlation of ``column`` with
  another column (a trend, for claims such as "a smaller EE follows the path more closely").
- ``times`` / ``divide_by``: a nested spec whose value multiplies / divides ours (ratios such
  as "MLP error over LoLiMoT error" or "eq. 5 query time over the control period").
- ``tolerance`` (absolute, in the published unit) or ``rel_tolerance`` (fraction).
- ``better``: ``lower`` or ``higher`` when one direction is an improvement; absent when any
  difference is just a difference.
- ``claim``: for ``claim_*`` ids: ``{op: ">=" | "<=" | ">" | "<", threshold: x}``: the claim is
  ``reproduced`` when ``ours op threshold`` holds and ``differs`` otherwise.
- ``not_reproducible``: a reason; the row gets that verdict and no value.
- ``timing``: where the number is published instead (a performance table): our value is a
  timing, which another machine moves, so the row carries only the verdict (``ours`` empty)
  and the comparison table stays byte-stable.
- ``note``: one line shown with the row.

An id's spec may also be a list of such entries, each with a ``variant`` name: the first
answers the id, the others get rows ``<id>@<variant>`` (our extensions beside the replica).
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from cablefk.report.assumptions import config_value

VERDICTS = ("reproduced", "better", "worse", "differs", "not reproducible here")
OPS: dict[str, Callable[[float, float], bool]] = {
    ">=": operator.ge, "<=": operator.le, ">": operator.gt, "<": operator.lt}
_AGG = {"mean": "mean", "max": "max", "min": "min", "sum": "sum"}


def our_value(spec: Mapping[str, Any], config: Mapping[str, Any],
              read: Callable[[str], pd.DataFrame]) -> float:
    """Our number for one spec entry, in the published unit."""
    source = spec["source"]
    if source.startswith("config:"):
        value = config_value(config, source.removeprefix("config:"))
    else:
        table = read(source)
        for col, want in (spec.get("where") or {}).items():
            if col not in table.columns:
                raise KeyError(f"comparison: {source} has no column '{col}'")
            table = table[table[col].isin(want if isinstance(want, list) else [want])]
        agg = spec.get("agg", "first")
        if agg == "count":
            value = len(table)
        else:
            if table.empty:
                raise ValueError(f"comparison: no row of {source} matches {spec.get('where')}")
            cols = spec["column"]
            # A list of columns is averaged across them first (e.g. mae_x_mm, mae_y_mm, ...).
            column = table[cols].mean(axis=1) if isinstance(cols, list) else table[cols]
            if agg == "first":
                value = column.iloc[0]
            elif agg == "spearman":
                value = column.corr(table[spec["against"]], method="spearman")
            else:
                value = getattr(column, _AGG[agg])()
    value = float(value) * float(spec.get("scale", 1.0))
    if "times" in spec:
        value *= our_value(spec["times"], config, read)
    if "divide_by" in spec:
        value /= our_value(spec["divide_by"], config, read)
    return value


def judge(published: float, ours: float, spec: Mapping[str, Any]) -> tuple[str, str]:
    """Verdict and the tolerance text for one numeric row."""
    if "claim" in spec:
        op, threshold = spec["claim"]["op"], float(spec["claim"]["threshold"])
        holds = OPS[op](ours, threshold)
        return ("reproduced" if holds else "differs"), f"claim holds if ours {op} {threshold:g}"
    if "rel_tolerance" in spec:
        tol = abs(published) * float(spec["rel_tolerance"])
        tol_text = f"±{float(spec['rel_tolerance']) * 100:g} %"
    else:
        tol = float(spec.get("tolerance", 0.0))
        tol_text = f"±{tol:g}"
    if math.isclose(ours, published, abs_tol=tol + 1e-12):
        return "reproduced", tol_text
    better = spec.get("better")
    if better == "lower":
        return ("better" if ours < published else "worse"), tol_text
    if better == "higher":
        return ("better" if ours > published else "worse"), tol_text
    return "differs", tol_text


def compare(published: pd.DataFrame, specs: Mapping[str, Mapping[str, Any]],
            config: Mapping[str, Any], run_dir: str | Path = ".") -> pd.DataFrame:
    """One row per published id: ``id, published, ours, unit, verdict, tolerance, note``.

    Raises ``KeyError`` for a published id without a spec (every id must be accounted for).
    """
    cache: dict[str, pd.DataFrame] = {}

    def read(rel: str) -> pd.DataFrame:
        if rel not in cache:
            cache[rel] = pd.read_csv(Path(run_dir) / rel)
        return cache[rel]

    missing = [i for i in published["id"] if i not in specs]
    if missing:
        raise KeyError(f"comparison: no spec for published ids {missing}")
    rows = []
    for rec in published.itertuples(index=False):
        pub = float(rec.value) if pd.notna(rec.value) and str(rec.value) != "" else math.nan
        variants = specs[rec.id] if isinstance(specs[rec.id], list) else [specs[rec.id]]
        for k, spec in enumerate(variants):
            # The first variant answers the published id; others (e.g. our improved model)
            # stand beside it as "<id>@<variant>".
            row_id = rec.id if k == 0 else f"{rec.id}@{spec['variant']}"
            rows.append(_row(row_id, pub, rec.unit, spec, config, read))
    return pd.DataFrame(rows, columns=["id", "published", "ours", "unit", "verdict",
                                       "tolerance", "note"])


def _row(row_id: str, pub: float, unit: str, spec: Mapping[str, Any],
         config: Mapping[str, Any], read: Callable[[str], pd.DataFrame]) -> dict[str, Any]:
    if "not_reproducible" in spec:
        return {"id": row_id, "published": pub, "ours": math.nan, "unit": unit,
                "verdict": "not reproducible here", "tolerance": "",
                "note": spec["not_reproducible"]}
    ours = our_value(spec, config, read)
    verdict, tol = judge(pub, ours, spec)
    note = spec.get("note", "")
    if "timing" in spec:
        ours, note = math.nan, f"{note} (a timing: the number is in {spec['timing']})".strip()
    return {"id": row_id, "published": pub, "ours": ours, "unit": unit, "verdict": verdict,
            "tolerance": tol, "note": note}


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Count of rows per verdict, in the order of :data:`VERDICTS`."""
    counts = table["verdict"].value_counts()
    return pd.DataFrame({"verdict": list(VERDICTS),
                         "rows": [int(counts.get(v, 0)) for v in VERDICTS]})


def biggest_differences(table: pd.DataFrame, k: int = 5) -> pd.DataFrame:
    """The ``k`` numeric rows whose ours/published ratio is furthest from 1 (log scale)."""
    num = table[(table["published"].abs() > 0) & table["ours"].notna()].copy()
    ratio = (num["ours"] / num["published"]).abs()
    num["ratio"] = ratio
    num["log_gap"] = ratio.where(ratio > 0).map(lambda r: abs(math.log10(r)) if r > 0 else 99.0)
    top = num.sort_values("log_gap", ascending=False).head(k)
    return top[["id", "published", "ours", "unit", "ratio", "verdict"]]
