"""Rule baselines: no-statics pose, tuned MLP, RBF kernel model and eq. 5 beside LoLiMoT.

Accuracy goes to reports/baselines.csv, training and query times to
reports/performance_baselines.csv (timings live only in performance_* tables).
"""

import json

import pandas as pd

from cablefk import streams
from cablefk.data.dataset import dataset_arrays, row_mask
from cablefk.files import rule_log, write_table
from cablefk.learn import baselines as bl
from cablefk.learn.fk import OUTPUTS, FKModel, validation_split
from cablefk.model.robot import Robot
from cablefk.physics.statics import StaticsParams
from cablefk.report import lolimot_tables as tables

LOLIMOT = ("paper", "validation", "improved")


def main(sm) -> None:
    cfg, seed, repeats = sm.params.baselines, sm.params.seed, sm.params.timing_repeats
    limit = sm.params.angle_limit_deg  # deg
    df = pd.read_parquet(sm.input.dataset)
    L, P = dataset_arrays(df, "train", limit)
    Lt, Pt = dataset_arrays(df, "test", limit)
    rng = streams.rng(seed, "baselines")
    fit, val = validation_split(len(L), sm.params.lolimot["validation_fraction"], rng)
    timing_rows = Lt[: min(len(Lt), 500)]
    rows, times = [], []

    def add(method, predict, notes, train_s, X=Lt, true=Pt, query_us=None, reps=repeats):
        rows.append(tables.accuracy_row(method, predict(X), true, notes))
        q = bl.time_single_queries(predict, timing_rows, reps) if query_us is None else query_us
        times.append({"method": method, "train_s": train_s, "query_us": q})

    sub = df[row_mask(df, "test", limit)]
    cmd = bl.commanded_pose(sub[["commanded_x", "commanded_y", "commanded_z"]].to_numpy())
    add("no statics (commanded IK pose)", lambda X: cmd, "what ignoring gravity and tilt costs",
        0.0, true=sub[list(OUTPUTS)].to_numpy(), query_us=0.0)
    fit_s = tables.lolimot_fit_seconds(json.loads(open(sm.input.timing).read()))
    selection = json.loads(open(sm.input.summary).read())["selection"]
    for name in LOLIMOT:
        model = FKModel.load(getattr(sm.input, name))
        add(f"LoLiMoT {name}", model.predict, tables.neuron_note(model.neurons),
            float(fit_s[name]))
    rule = FKModel.load(sm.input.improved_full).select(
        [selection["improved"][o]["rule"] for o in OUTPUTS], label="improved_rule")
    add("LoLiMoT improved, rule counts (no query budget)", rule.predict,
        tables.neuron_note(rule.neurons), float(fit_s["improved"]))

    mlp, info = bl.fit_mlp(L[fit], P[fit], L[val], P[val], cfg["mlp_hidden"], cfg["mlp_alpha"],
                           cfg["mlp_max_iter"], seed)
    add("MLP (sklearn, tuned)", mlp.predict, f"chosen {json.dumps(info['best'])} of "
        f"{len(info['tried'])} settings, {info['epochs']} epochs", info["tuning_s"])
    rbf, info = bl.fit_rbf(L[fit], P[fit], L[val], P[val], cfg["rbf_subset"], cfg["rbf_gamma"],
                           cfg["rbf_alpha"], rng)
    add("RBF kernel ridge (tuned)", rbf.predict, f"{info['subset']} centres; chosen "
        f"{json.dumps(info['best'])} of {len(info['tried'])} settings", info["tuning_s"],
        reps=max(1, repeats // 10))

    # Eq. 5 multi-start on a test subset: the exact reference (no training).
    params = StaticsParams.from_config(sm.params.statics)
    pick, ok, pred, query_us = bl.eq5_on_subset(Robot.from_config(sm.params.robot), Lt,
                                                cfg["eq5_samples"], rng, params)
    add(f"eq. 5 multi-start SLSQP ({params.starts} starts)", lambda X: pred,
        f"{ok.sum()} of {len(pick)} solved", 0.0, true=Pt[pick][ok], query_us=query_us)

    table = tables.summarise(pd.DataFrame(rows), [f"LoLiMoT {n}" for n in LOLIMOT])
    write_table(table, sm.output.csv, title="Baselines on the same split",
                notes=tables.baseline_notes(len(Lt), cfg), md_path=sm.output.md)
    write_table(pd.DataFrame(times), sm.output.timing_csv, title="Baselines: training and "
                "query times", notes=tables.BASELINE_TIMING_NOTES, md_path=sm.output.timing_md)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
