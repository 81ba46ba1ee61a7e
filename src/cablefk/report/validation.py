"""Validation of the dataset equilibria by the fixed-orientation SOCP: per-sample errors, the
summary table and its notes (reports/validation_equilibrium.md).

The SOCP results come from :func:`cablefk.physics.statics.validate_rest_poses`; this module
judges them against the goals of the ``validation`` config section. Units: m and N in the
per-sample frame, mm and N and % in the summary (named in each column).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: A cable's taut state is disputed only where the method that calls it slack meets a tension
#: above this from the other method, N (1 mN: 60 times below the tension goal of 1 % of the
#: weight, 100 times above the SOCP's tension noise). Whether a cable that carries (almost) no
#: load is "at its length" is decided by a 1 um threshold (statics.taut_tol_m) inside the
#: SOCP's own accuracy, and flips between CPUs; such a cable is a near-tie, not a dispute.
DISPUTE_N = 1e-3

SUMMARY_COLUMNS = [
    "samples", "count", "socp_optimal", "position_max_mm", "position_p99_mm",
    "position_median_mm", "tension_max_n", "tension_p99_n", "tension_median_n",
    "position_within_tol_pct", "tension_within_tol_pct", "tension_max_pct_of_weight",
    "taut_set_agrees_pct", "disputed_cable_tension_max_n", "failing"]


def stats(values: FloatArray, scale: float) -> list[float]:
    """max, p99, median of ``values * scale`` (NaN if empty)."""
    if values.size == 0:
        return [np.nan] * 3
    v = values * scale
    return [float(v.max()), float(np.percentile(v, 99)), float(np.median(v))]


def sample_errors(ids: np.ndarray, res: Mapping[str, np.ndarray], sim_tension: FloatArray,
                  kept: np.ndarray, weight: float, pos_tol: float,
                  frac: float) -> pd.DataFrame:
    """One row per validated sample: SOCP status, errors, taut-set agreement, failure.

    Args:
        ids: ``(m,)`` sample ids.
        res: from :func:`cablefk.physics.statics.validate_rest_poses` on the ``m`` samples.
        sim_tension: ``(m, n)`` simulator tensions, N.
        kept: ``(m,)`` bool, the sample is kept (angles within the limit).
        weight: the robot's weight, N.
        pos_tol: position goal, m; ``frac``: tension goal as a fraction of the weight.
    """
    errors = pd.DataFrame({"sample_id": ids, "status": res["status"],
                           "position_error_m": res["position_error_m"],
                           "tension_error_n": res["tension_error_n"],
                           "n_taut_socp": res["n_taut_socp"]})
    # A cable is disputed when one method calls it slack (the SOCP: not at its length; the
    # simulator: no tension) while the other gives it more than DISPUTE_N of tension. Cables
    # whose taut state differs at the 1 um threshold alone (near-ties) carry (almost) no load
    # either way: the largest tension either method gives one is listed.
    socp_taut, socp_tension = np.asarray(res["taut"], bool), np.asarray(res["tension"], float)
    sim_taut = sim_tension > 0
    disputed = ((~socp_taut & (sim_tension > DISPUTE_N))
                | (~sim_taut & (socp_tension > DISPUTE_N)))
    near_tie = socp_taut != sim_taut
    errors["taut_agrees"] = ~disputed.any(axis=1)
    errors["disputed_tension_n"] = np.where(
        near_tie, np.maximum(socp_tension, sim_tension), 0.0).max(axis=1)
    errors["fails"] = ((errors["status"] != "optimal")
                       | ~(errors["position_error_m"] <= pos_tol)
                       | ~(errors["tension_error_n"] <= frac * weight))
    errors["kept"] = kept
    return errors


def summary(errors: pd.DataFrame, subsets: Mapping[str, np.ndarray], weight: float,
            pos_tol: float, frac: float) -> pd.DataFrame:
    """One row per named subset (bool mask over ``errors``) of :data:`SUMMARY_COLUMNS`."""
    rows = []
    for name, mask in subsets.items():
        sub = errors[mask]
        ok = sub["status"] == "optimal"
        pos, ten = sub.loc[ok, "position_error_m"].to_numpy(), sub.loc[ok, "tension_error_n"]
        ten = ten.to_numpy()
        rows.append([name, int(mask.sum()), int(ok.sum()), *stats(pos, 1e3), *stats(ten, 1.0),
                     100 * float(np.mean(pos <= pos_tol)) if pos.size else np.nan,
                     100 * float(np.mean(ten <= frac * weight)) if ten.size else np.nan,
                     100 * float(np.max(ten)) / weight if ten.size else np.nan,
                     100 * float(sub.loc[ok, "taut_agrees"].mean()) if ok.any() else np.nan,
                     float(sub.loc[ok, "disputed_tension_n"].max()) if ok.any() else np.nan,
                     int(sub["fails"].sum())])
    return pd.DataFrame(rows, columns=SUMMARY_COLUMNS)


def subsets(errors: pd.DataFrame) -> dict[str, np.ndarray]:
    """The summary's two subsets: every converged sample, and the kept ones."""
    return {"all converged": np.ones(len(errors), bool),
            "kept (angles within limit)": errors["kept"].to_numpy()}


def notes(errors: pd.DataFrame, n_rows: int, n_converged: int, n_kept: int, backend: str,
          weight: float, pos_tol: float, frac: float) -> str:
    """The notes under the summary: what was compared, the goals and the failing samples."""
    failing = errors.loc[errors["fails"], "sample_id"].tolist()
    listed = ", ".join(str(i) for i in failing[:50]) + (" ..." if len(failing) > 50 else "")
    return (
        f"Dataset: {n_rows} rows, {n_converged} converged (validated), "
        f"{n_kept} kept. For each, the SOCP min z s.t. ||c + R b_i - a_i|| <= L_i "
        f"at the settled orientation R ({backend} + Clarabel, compiled once) vs the "
        f"simulator's rest position; SOCP tensions (duals made unique by the moment balance) "
        f"vs the simulator's, largest per-cable difference. Goals: position within "
        f"{1e3 * pos_tol:g} mm, tensions within {100 * frac:g} % of the weight "
        f"({frac * weight:.4g} N). The taut sets agree when no cable is disputed: one that a "
        f"method calls slack (the SOCP: not at its length within statics.taut_tol_m; the "
        f"simulator: no tension) while the other gives it more than {1e3 * DISPUTE_N:g} mN. "
        f"Cables whose taut state differs only at the 1 um threshold, inside the SOCP's "
        f"accuracy, are near-ties: `disputed_cable_tension_max_n` is the largest tension "
        f"either method gives one. Distances are written in 10 um steps, tensions in 1 mN "
        f"steps (0: below half a step; the SOCP is accurate to about 1 um and 1e-5 N, "
        f"cablefk.files.TABLE_RESOLUTION).\n\n"
        f"Failing samples ({len(failing)}): {listed or 'none'}.")
