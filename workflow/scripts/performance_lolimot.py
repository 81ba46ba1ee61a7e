"""Rule performance_lolimot: LoLiMoT query and training times beside eq. 5, in one run."""

import json

import numpy as np
import pandas as pd

from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, write_table
from cablefk.learn import kernel
from cablefk.learn.baselines import time_batch
from cablefk.learn.fk import FKModel, fast_path_costs
from cablefk.model.robot import Robot
from cablefk.physics.statics import StaticsParams, lowest_equilibrium

EQ5_QUERIES = 5  # eq. 5 multi-start solves timed (each takes ~0.1 s)

def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    Lt, _ = dataset_arrays(pd.read_parquet(sm.input.dataset), "test")
    samples = Lt[: min(len(Lt), 1000)]
    timing = json.loads(open(sm.input.timing).read())
    params = StaticsParams.from_config(sm.params.statics)
    eq5 = [lowest_equilibrium(robot, samples[i % len(samples)], seed=i, params=params).seconds
           for i in range(EQ5_QUERIES)]
    eq5_us = float(np.median(eq5) * 1e6)
    threads = min(2, int(sm.threads))  # the goal's two threads (the rule may hold more)

    def fit_seconds(seconds: dict, name: str) -> float:
        """Fit wall time of a model; the improved one sums its k_sigma grid."""
        if name == "improved":
            return float(sum(v for k, v in seconds.items() if k.startswith("improved_k")))
        return float(seconds.get(name, float("nan")))


    rows = []
    for name in ("paper", "validation", "improved", "controller"):
        model = FKModel.load(getattr(sm.input, name))
        costs = fast_path_costs(model, samples, sm.params.timing_repeats)
        single = costs["predict_us"]
        fit_s = fit_seconds(timing["fit_seconds"], name)
        batch = {t: time_batch(lambda X, t=t, m=model: m.predict(X, threads=t), samples)
                 for t in sorted({1, threads})}
        rows.append({"model": name if name != "controller" else f"controller ({model.label})",
                     "features": model.features, "neurons_total": sum(model.neurons.values()),
                     "backend": kernel.BACKEND, "single_query_us": single,
                     "batch_1_thread_per_s": batch[1], "batch_threads": threads,
                     "batch_per_s": batch[threads], "train_s": fit_s, "eq5_query_us": eq5_us,
                     "speedup_ratio": eq5_us / single,
                     **{k: v for k, v in costs.items() if k != "predict_us"}})
    rows.append({"model": "all models (paper + validation + improved)",
                 "train_s": sum(r["train_s"] for r in rows[:3])})
    table = pd.DataFrame(rows)
    grid_times = ", ".join(f"{k.removeprefix('improved_')} {v:.1f} s"
                           for k, v in timing["fit_seconds"].items() if k.startswith("improved_k"))
    notes = f"""
    Measured in one run on this machine (2 shared cores; timings are noisy, ratios are the point).
    `backend`: `c` is the compiled query (`cablefk.learn.kernel`,
    `src/cablefk/learn/_fastfk.c`), `numpy` the fallback. `single_query_us`: median of
    {sm.params.timing_repeats} one-sample
    `FKModel.predict` calls (all 6 outputs, in-process). `batch_per_s`: samples per second of one
    batched call on >= 200,000 rows split over `batch_threads` threads (this rule's Snakemake
    threads); `batch_1_thread_per_s` the same call on one thread. `train_s`: wall time to fit
    all 6 outputs on {timing['n_train']} training samples (validation: every output grown on the fit
    part until the stopping rule ends it, {timing['grown']['validation']}; improved: the same for
    every k_sigma of its grid, summed, {timing['grown']['improved']}; paper: the paper's counts on
    the whole split), one thread; `all models` sums the three. Per grid point of the improved model:
    {grid_times}. `eq5_query_us`:
    median of {EQ5_QUERIES} eq. 5 multi-start SLSQP solves ({params.starts} starts) in the same run;
    `speedup_ratio` = eq5_query_us / single_query_us. `kernel_only_us`: the compiled query
    built without the length check; `length_check_us`: what refusing non-positive lengths adds
    to a query (checked minus unchecked kernel, interleaved), `length_check_pct` its share of
    `single_query_us` (goal <= 10 %);
    `predict_checked_us`: `FKModel.predict_checked` (answer and domain flags, the CLI's call).
    """
    write_table(table, sm.output[0], title="LoLiMoT timing", notes=notes, md_path=sm.output[1])


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
