"""Rule baselines: no-statics pose, tuned MLP, RBF kernel model and eq. 5 beside LoLiMoT."""

import json
import time

import numpy as np
import pandas as pd

from cablefk import streams
from cablefk.data.dataset import dataset_arrays, row_mask
from cablefk.files import rule_log, write_table
from cablefk.learn import baselines as bl
from cablefk.learn.fk import OUTPUTS, FKModel, error_stats, validation_split
from cablefk.model.robot import Robot
from cablefk.physics.statics import StaticsParams, lowest_equilibrium

sm = snakemake  # noqa: F821


def main() -> None:
    cfg, seed = sm.params.baselines, sm.params.seed
    robot = Robot.from_config(sm.params.robot)
    limit = sm.params.angle_limit_deg  # deg
    df = pd.read_parquet(sm.input.dataset)
    L, P = dataset_arrays(df, "train", limit)
    Lt, Pt = dataset_arrays(df, "test", limit)
    rng = streams.rng(seed, "baselines")
    fit, val = validation_split(len(L), sm.params.lolimot["validation_fraction"], rng)
    timing_rows = Lt[: min(len(Lt), 500)]
    rows = []


    def add(method, pred, true, train_s, query_us, notes, n=None):
        stats = {f"mae_{s['output']}_{s['unit']}": s["mae"] for s in error_stats(pred, true)}
        rows.append({"method": method, "n_test": int(len(true) if n is None else n), **stats,
                     "train_s": train_s, "query_us": query_us, "notes": notes})


    # (a) No statics: the commanded IK pose as the answer.
    sub = df[row_mask(df, "test", limit)]
    cmd = bl.commanded_pose(sub[["commanded_x", "commanded_y", "commanded_z"]].to_numpy())
    add("no statics (commanded IK pose)", cmd, sub[list(OUTPUTS)].to_numpy(), 0.0, 0.0,
        "what ignoring gravity and tilt costs")

    # LoLiMoT models, for comparison on the same test split.
    fit_s = json.loads(open(sm.input.timing).read())["fit_seconds"]
    fit_s["improved"] = sum(v for k, v in fit_s.items() if k.startswith("improved_k"))
    for name in ("paper", "validation", "improved"):
        model = FKModel.load(getattr(sm.input, name))
        q = bl.time_single_queries(model.predict, timing_rows, sm.params.timing_repeats)
        add(f"LoLiMoT {name}", model.predict(Lt), Pt, float(fit_s[name]), q,
            "neurons " + ", ".join(f"{o} {n}" for o, n in model.neurons.items()))

    # (b) MLP, tuned on the held-out part of the training split.
    t0 = time.perf_counter()
    mlp, info = bl.fit_mlp(L[fit], P[fit], L[val], P[val], cfg["mlp_hidden"], cfg["mlp_alpha"],
                           cfg["mlp_max_iter"], seed)
    train_s = time.perf_counter() - t0
    add("MLP (sklearn, tuned)", mlp.predict(Lt), Pt, train_s,
        bl.time_single_queries(mlp.predict, timing_rows, sm.params.timing_repeats),
        f"chosen {json.dumps(info['best'])} of {len(info['tried'])} settings, "
        f"{info['epochs']} epochs")

    # (c) RBF kernel ridge on a subset.
    t0 = time.perf_counter()
    rbf, info = bl.fit_rbf(L[fit], P[fit], L[val], P[val], cfg["rbf_subset"], cfg["rbf_gamma"],
                           cfg["rbf_alpha"], rng)
    train_s = time.perf_counter() - t0
    add("RBF kernel ridge (tuned)", rbf.predict(Lt), Pt, train_s,
        bl.time_single_queries(rbf.predict, timing_rows, max(1, sm.params.timing_repeats // 10)),
        f"{info['subset']} centres; chosen {json.dumps(info['best'])}")

    # (d) Eq. 5 multi-start on a test subset: the exact reference (no training).
    pick = np.sort(rng.choice(len(Lt), size=min(cfg["eq5_samples"], len(Lt)), replace=False))
    params = StaticsParams.from_config(sm.params.statics)
    res = [lowest_equilibrium(robot, Lt[i], seed=int(rng.integers(2**31)), params=params)
           for i in pick]
    ok = np.array([np.all(np.isfinite(r.pose)) for r in res])
    pred = np.array([r.pose for r in res])
    add(f"eq. 5 multi-start SLSQP ({params.starts} starts)", pred[ok], Pt[pick][ok], 0.0,
        float(np.median([r.seconds for r in res]) * 1e6), f"{ok.sum()} of {len(pick)} solved",
        n=int(ok.sum()))

    table = pd.DataFrame(rows)
    # Summaries for the paper's claim that MLP and RBF networks learn this map poorly: mean MAE of
    # the positions and of the angles, and the same relative to the paper-faithful LoLiMoT.
    table["mae_position_mm"] = table[["mae_x_mm", "mae_y_mm", "mae_z_mm"]].mean(axis=1)
    table["mae_angle_deg"] = table[["mae_alpha_deg", "mae_beta_deg", "mae_gamma_deg"]].mean(axis=1)
    ref = table[table["method"] == "LoLiMoT paper"].iloc[0]
    table["position_mae_rel_paper"] = table["mae_position_mm"] / ref["mae_position_mm"]
    table["angle_mae_rel_paper"] = table["mae_angle_deg"] / ref["mae_angle_deg"]
    notes = f"""
    Mean absolute test errors (mm, deg) on the dataset's test split ({len(Lt)} samples; eq. 5 on a
    random subset), training wall time `train_s` (s; tuning grid included) and the median time of
    one single-sample query `query_us` (us, in-process, on this machine, in this run). The MLP and
    the RBF model are tuned on the same held-out part of the training split as the LoLiMoT
    validation selection; inputs and outputs are standardised. Eq. 5 error is against the
    MuJoCo-settled pose, so it measures the dataset's settling accuracy. `*_rel_paper`: mean MAE
    divided by that of the paper-faithful LoLiMoT (below 1: better than the paper's recipe).
    """
    write_table(table, sm.output.csv, title="Baselines on the same split", notes=notes,
                md_path=sm.output.md)


with rule_log(sm):
    main()
