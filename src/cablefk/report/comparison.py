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
- ``note``: one line shown with the row. ``{name}`` in it is replaced by the number of the
  spec ``note_values[name]`` (read like ``source``/``column``), printed as every number is
  (:func:`display`), so a note never quotes a number by hand.
- ``goal``: ``{op, value | spec, text}``: our own goal for the row; the note then says
  whether the row meets it (``goal: ours <= 0.7133 mm (text): met``), so a note can never
  cite a goal the row misses without saying so.
- ``exact_below``: a quantity exact by construction (an exact solver's error): when ours is
  below this bound (published unit) the row shows ``exact`` instead of a number (``ours``
  empty in the CSV, the bound in ``tolerance``) and stays out of the biggest differences;
  above it, the row is judged like any other and its tolerance says the bound was broken.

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

from cablefk.files import stable_float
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
    values = {name: display(our_value(sub, config, read))
              for name, sub in (spec.get("note_values") or {}).items()}
    note = spec.get("note", "").format(**values)
    if "goal" in spec:
        note = f"{note}; {_goal_text(ours, unit, spec['goal'], config, read)}".lstrip("; ")
    if "exact_below" in spec:
        bound = float(spec["exact_below"])
        if abs(ours) < bound:
            ours, tol = math.nan, f"exact: ours < {bound:g} {unit}"
        else:
            tol = f"{tol}; not exact: ours >= {bound:g} {unit}"
    if "timing" in spec:
        ours, note = math.nan, f"{note} (a timing: the number is in {spec['timing']})".strip()
    return {"id": row_id, "published": pub, "ours": ours, "unit": unit, "verdict": verdict,
            "tolerance": tol, "note": note}


def _goal_text(ours: float, unit: str, goal: Mapping[str, Any], config: Mapping[str, Any],
               read: Callable[[str], pd.DataFrame]) -> str:
    target = (float(goal["value"]) if "value" in goal else our_value(goal, config, read))
    met = OPS[goal["op"]](ours, target)
    text = f" ({goal['text']})" if goal.get("text") else ""
    return f"goal: ours {goal['op']} {display(target)} {unit}{text}: {'met' if met else 'missed'}"


def display(value: float) -> str:
    """A number as every comparison table, note and the README print it: rounded as the CSV
    stores it (:func:`cablefk.files.stable_float`, 7 significant digits), then to 4
    significant digits; integers in full; NaN empty. The one rounding rule of the report."""
    if pd.isna(value):
        return ""
    value = stable_float(float(value))
    if value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return format(value, ".4g")


def display_table(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` (:func:`compare`) as printed: numbers through :func:`display`, a row exact
    by construction (``ours`` empty, tolerance ``exact: ...``) shown as ``exact``."""
    out = table.copy()
    for col in ("published", "ours", "ratio"):
        if col in out.columns:
            out[col] = out[col].map(display)
    exact = table["tolerance"].astype(str).str.startswith("exact:") if "tolerance" in table else []
    if len(exact):
        out.loc[exact, "ours"] = "exact"
    return out


def same_quantity(table: pd.DataFrame, pairs: list[list[str]]) -> list[str]:
    """One sentence per pair of rows that measure one error in two units (mm and % of a
    reference length) and got different verdicts, saying why the verdicts differ: the
    reference length each side's two numbers imply (mm / (% / 100))."""
    rows = table.set_index("id")
    out = []
    for a, b in pairs:
        ra, rb = rows.loc[a], rows.loc[b]
        if ra["verdict"] == rb["verdict"]:
            continue
        paper_len = ra["published"] / (rb["published"] / 100.0)
        our_len = ra["ours"] / (rb["ours"] / 100.0)
        out.append(
            f"`{a}` is {ra['verdict']} in {ra['unit']} ({display(ra['ours'])} against "
            f"{display(ra['published'])}) while `{b}` is {rb['verdict']} in {rb['unit']} "
            f"({display(rb['ours'])} against {display(rb['published'])}): the paper's two numbers "
            f"describe one error only over a reference length of {display(paper_len)} "
            f"{ra['unit']}, ours over {display(our_len)} {ra['unit']} (our workspace), so the "
            f"{ra['unit']} verdict compares errors and the % verdict compares workspaces.")
    return out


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
