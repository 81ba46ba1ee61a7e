"""Validation of every dataset sample by the fixed-orientation SOCP (cvxpy + Clarabel).

A rest pose is the lowest COM at its own orientation, so the convex program solved at the
settled orientation must return the settled position, and its tensions the simulator's.
"""

import sys

import numpy as np
import pandas as pd

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import statics


def stats(values: np.ndarray, scale: float) -> list[float]:
    """max, p99, median of ``values * scale`` (NaN if empty)."""
    if values.size == 0:
        return [np.nan] * 3
    v = values * scale
    return [float(v.max()), float(np.percentile(v, 99)), float(np.median(v))]


def summary(errors: pd.DataFrame, subsets: dict[str, np.ndarray], weight: float,
            pos_tol: float, frac: float) -> pd.DataFrame:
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
    return pd.DataFrame(rows, columns=[
        "samples", "count", "socp_optimal", "position_max_mm", "position_p99_mm",
        "position_median_mm", "tension_max_n", "tension_p99_n", "tension_median_n",
        "position_within_tol_pct", "tension_within_tol_pct", "tension_max_pct_of_weight",
        "taut_set_agrees_pct", "disputed_cable_tension_max_n", "failing"])


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    params = statics.StaticsParams.from_config(sm.params.statics)
    val = sm.params.validation
    frame = pd.read_parquet(sm.input.dataset)
    n = robot.n_cables
    conv = dataset.converged_mask(frame)
    kept = dataset.kept_mask(frame, sm.params.angle_limit_deg)
    rows = np.flatnonzero(conv)
    solver = statics.socp_solver(robot, val["backend"], params)
    res = statics.validate_rest_poses(
        robot, frame[dataset.length_columns(n)].to_numpy(float)[rows],
        frame[list(dataset.POSE_COLUMNS)].to_numpy(float)[rows],
        frame[dataset.tension_columns(n)].to_numpy(float)[rows], solver)
    # The timing goes to the log (stderr), not into the table: the table stays byte-stable.
    print(f"validation: {len(rows)} SOCPs via {val['backend']}, "
          f"{1e3 * res['seconds'].mean():.3f} ms each", file=sys.stderr)
    ids = dataset.sample_ids(frame)[rows]
    errors = pd.DataFrame({"sample_id": ids, "status": res["status"],
                           "position_error_m": res["position_error_m"],
                           "tension_error_n": res["tension_error_n"],
                           "n_taut_socp": res["n_taut_socp"]})
    # A cable is disputed when it is at its length for the SOCP but carries no simulator
    # tension, or the other way round; such cables carry (almost) no load either way.
    sim_tension = frame[dataset.tension_columns(n)].to_numpy(float)[rows]
    disputed = res["taut"] != (sim_tension > 0)
    errors["taut_agrees"] = ~disputed.any(axis=1)
    errors["disputed_tension_n"] = np.where(
        disputed, np.maximum(res["tension"], sim_tension), 0.0).max(axis=1)
    pos_tol, frac = float(val["position_tol_m"]), float(val["tension_tol_fraction"])
    errors["fails"] = ((errors["status"] != "optimal")
                       | ~(errors["position_error_m"] <= pos_tol)
                       | ~(errors["tension_error_n"] <= frac * robot.weight))
    errors["kept"] = kept[rows]
    files.write_parquet(errors, sm.output.samples)
    table = summary(errors, {"all converged": np.ones(len(errors), bool),
                             "kept (angles within limit)": errors["kept"].to_numpy()},
                    robot.weight, pos_tol, frac)
    failing = errors.loc[errors["fails"], "sample_id"].tolist()
    listed = ", ".join(str(i) for i in failing[:50]) + (" ..." if len(failing) > 50 else "")
    notes = (
        f"Dataset: {len(frame)} rows, {int(conv.sum())} converged (validated), "
        f"{int(kept.sum())} kept. For each, the SOCP min z s.t. ||c + R b_i - a_i|| <= L_i "
        f"at the settled orientation R ({val['backend']} + Clarabel, compiled once) vs the "
        f"simulator's rest position; SOCP tensions (duals made unique by the moment balance) "
        f"vs the simulator's, largest per-cable difference. Goals: position within "
        f"{1e3 * pos_tol:g} mm, tensions within {100 * frac:g} % of the weight "
        f"({frac * robot.weight:.4g} N). The taut sets agree when every cable at its length "
        f"for the SOCP (within statics.taut_tol_m) carries simulator tension and vice versa; "
        f"a disputed cable is one at its length with (almost) no tension, whose largest "
        f"tension either way is listed.\n\n"
        f"Failing samples ({len(failing)}): {listed or 'none'}.")
    files.write_table(table, sm.output.csv, md_path=sm.output.md,
                   title="Validation of the dataset equilibria by the fixed-orientation SOCP",
                   notes=notes)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
