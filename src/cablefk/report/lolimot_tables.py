"""Rows of the LoLiMoT tables: FK errors with the neuron selection, baselines, timings.

Builders only: the rule scripts load models and data, these turn predictions and the
selection records of :func:`cablefk.learn.fk.select_by_rule` into table rows.
Units: errors in mm (x, y, z) and deg (alpha, beta, gamma), times in s and us.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from cablefk.learn.fk import error_stats

#: Selection columns of reports/nn_errors.csv, from a selection record (None for `paper`).
SELECTION_COLUMNS = {"rule_neurons": "rule", "paper_rule_neurons": "paper_rule",
                     "grown": "grown", "cap": "cap", "cap_binds": "cap_binds",
                     "stop_reason": "stop_reason"}

POSITION_COLUMNS = ["mae_x_mm", "mae_y_mm", "mae_z_mm"]
ANGLE_COLUMNS = ["mae_alpha_deg", "mae_beta_deg", "mae_gamma_deg"]


def error_rows(selection: str, split: str, pred: ArrayLike, true: ArrayLike,
               neurons: Mapping[str, int], extent: Mapping[str, float],
               record: Mapping[str, Mapping[str, Any]] | None) -> list[dict[str, Any]]:
    """Rows of reports/nn_errors.csv for one model on one split.

    Args:
        selection: the model's name (``paper``, ``validation``, ``improved``).
        split: ``train`` or ``test``.
        pred, true: ``(m, 6)`` poses (m, rad).
        neurons: the model's neurons per output.
        extent: per output, the workspace extent (mm or deg) the percentages refer to.
        record: per output, the selection record (``None`` for a model of fixed counts:
            its selection columns are empty).
    """
    rows = []
    for stat in error_stats(pred, true):
        o = stat["output"]
        row = {"selection": selection, "output": o, "split": split, "neurons": neurons[o],
               **{k: stat[k] for k in ("mae", "rmse", "max", "p99")}, "unit": stat["unit"],
               "extent": extent[o], "mae_pct_extent": 100.0 * stat["mae"] / extent[o],
               "max_pct_extent": 100.0 * stat["max"] / extent[o]}
        for col, key in SELECTION_COLUMNS.items():
            row[col] = None if record is None else record[o][key]
        rows.append(row)
    return rows


def accuracy_row(method: str, pred: ArrayLike, true: ArrayLike, notes: str,
                 compared_with: str = "") -> dict[str, Any]:
    """One row of reports/baselines.csv: test MAE per output (mm, deg) of ``pred`` (m, 6)."""
    stats = {f"mae_{s['output']}_{s['unit']}": s["mae"] for s in error_stats(pred, true)}
    return {"method": method, "n_test": int(len(np.asarray(true))), **stats, "notes": notes}


def summarise(table: pd.DataFrame, references: Sequence[str]) -> pd.DataFrame:
    """Mean position / angle MAE and their ratios to each reference method.

    Adds ``mae_position_mm``, ``mae_angle_deg`` and, per reference ``r`` (a ``method``
    of the table, e.g. ``LoLiMoT paper``), ``position_mae_rel_<tag>`` and
    ``angle_mae_rel_<tag>`` with ``tag`` the reference's last word (below 1: better
    than that reference).
    """
    out = table.copy()
    out["mae_position_mm"] = out[POSITION_COLUMNS].mean(axis=1)
    out["mae_angle_deg"] = out[ANGLE_COLUMNS].mean(axis=1)
    for ref in references:
        match = out[out["method"] == ref]
        if match.empty:
            raise ValueError(f"references: no method {ref!r} in the table")
        tag = ref.split()[-1]
        out[f"position_mae_rel_{tag}"] = out["mae_position_mm"] / match["mae_position_mm"].iloc[0]
        out[f"angle_mae_rel_{tag}"] = out["mae_angle_deg"] / match["mae_angle_deg"].iloc[0]
    return out


#: Notes of reports/baselines.md; formatted with ``n_test`` and the ``baselines`` section.
BASELINE_NOTES = """
Mean absolute test errors (mm, deg) on the dataset's test split ({n_test} samples; eq. 5 on a
random subset of {eq5_samples}). The MLP and the RBF model are tuned on the same held-out part
of the training split as the LoLiMoT selection; inputs and outputs are standardised. Budgets:
MLP grid of {n_mlp} settings (hidden layers {mlp_hidden} x L2 {mlp_alpha}), Adam with early
stopping, at most {mlp_max_iter} epochs each; RBF kernel ridge on {rbf_subset} random training
samples, grid of {n_rbf} settings (gamma {rbf_gamma} x alpha {rbf_alpha}); their wall times are
in reports/performance_baselines.md beside LoLiMoT's. LoLiMoT rows: `paper` (the paper's
counts), `validation` (raw lengths) and `improved` (improved inputs), both selected by the
stopping rule on held-out data and trimmed to the query neuron budget; `improved, rule counts`
is the rule's choice before that trim. Eq. 5 error is against the MuJoCo-settled pose, so it
measures the dataset's settling accuracy. `*_rel_<model>`: mean MAE divided by that of
`LoLiMoT <model>` (below 1: better than that LoLiMoT).
"""

#: Notes of reports/performance_baselines.md.
BASELINE_TIMING_NOTES = """
Measured in one run on this machine (2 shared cores; noisy, compare ratios). `train_s`: wall
time of the whole tuning grid (MLP, RBF) or of the LoLiMoT fits of reports/performance_lolimot.md
(validation: every output grown until the stopping rule; improved: the same for each k_sigma
tried); `query_us`: median of one-sample queries in-process (the no-statics row does no work).
"""


def baseline_notes(n_test: int, cfg: Mapping[str, Any]) -> str:
    """:data:`BASELINE_NOTES` for a ``baselines`` config section and test-split size."""
    n_mlp = len(cfg["mlp_hidden"]) * len(cfg["mlp_alpha"])
    n_rbf = len(cfg["rbf_gamma"]) * len(cfg["rbf_alpha"])
    return BASELINE_NOTES.format(n_test=n_test, n_mlp=n_mlp, n_rbf=n_rbf, **cfg)


def neuron_note(neurons: Mapping[str, int]) -> str:
    """A model's neurons per output, as the baselines table notes them."""
    return "neurons " + ", ".join(f"{o} {n}" for o, n in neurons.items())


def lolimot_fit_seconds(timing: Mapping[str, Any]) -> dict[str, float]:
    """The LoLiMoT fit times (s) of a results/performance_train_fk.json record
    (``fit_seconds``), with ``improved`` the sum of its ``improved_k*`` fits."""
    fit_s = dict(timing["fit_seconds"])
    fit_s["improved"] = sum(v for k, v in fit_s.items() if k.startswith("improved_k"))
    return fit_s
