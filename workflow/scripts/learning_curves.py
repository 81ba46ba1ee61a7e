"""Rule learning_curves: FK test error and training cost against training-set size (ours).

Writes reports/learning_curves.csv (errors), reports/performance_learning_curves.csv (fit
times against samples and neurons), figures/ext_learning_curves.png (errors) and
figures/performance_learning_curves.png (fit times: a timing figure, listed and never compared
by `make verify`).
"""

import numpy as np
import pandas as pd

from cablefk import streams
from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, save_figure, write_table
from cablefk.learn.curves import learning_curves
from cablefk.model.robot import Robot
from cablefk.report import plots


def main(sm) -> None:
    cfg, lolimot, limit = sm.params.learning_curves, sm.params.lolimot, sm.params.angle_limit_deg
    df = pd.read_parquet(sm.input.dataset)
    parts = [dataset_arrays(df, s, limit) for s in ("train", "spare")]
    L, P = (np.vstack([p[i] for p in parts]) for i in (0, 1))
    Lt, Pt = dataset_arrays(df, "test", limit)
    rng = streams.rng(sm.params.seed, "learning_curves")
    rows, growth = learning_curves(L, P, Lt, Pt, Robot.from_config(sm.params.robot), lolimot,
                                   cfg["sizes"], cfg["outputs"], rng)
    table = pd.DataFrame(rows)
    rule = (f"grown until the last {lolimot['stop_window']} neurons lowered the best held-out "
            f"RMSE by at most {100 * lolimot['stop_min_rel_gain']:g} %")
    write_table(table.drop(columns="fit_s"), sm.output.csv, title="Learning curves",
                md_path=sm.output.md, notes=f"""
    Test error (mm / deg, the {len(Lt)} test samples) against training-set size: the first
    `n_train` samples of one seeded permutation of the train split and the spare samples
    ({len(L)} in all). `paper`: raw lengths, the paper's counts, fitted on all `n_train`;
    `improved`: inputs `{lolimot['improved_features']}`, k_sigma
    {lolimot['improved_k_sigma'][0]:g}, {rule} (held-out {lolimot['validation_fraction']:g} of
    `n_train`), the rule's count `neurons` (`grown` grown; no query budget). Fit times are in
    reports/performance_learning_curves.md.""")
    cost = pd.concat([table[["recipe", "n_train", "output", "neurons", "grown", "fit_s"]],
                      pd.DataFrame(growth).rename(columns={"seconds": "fit_s"})
                      .assign(recipe="improved, growth to neurons", grown=lambda d: d.neurons)])
    write_table(cost, sm.output.timing_csv, title="Learning curves: training cost",
                md_path=sm.output.timing_md, notes="""
    Wall time (s, one thread, this machine, shared: noisy) to fit one output: per recipe and
    training-set size (`fit_s` of the whole growth), and for the improved recipe at the largest
    size the time to reach each neuron count (rows `improved, growth to neurons`).""")
    fig = plots.learning_curve_figure(table)
    save_figure(fig, str(sm.output.figure))
    plots.close(fig)
    fig = plots.learning_cost_figure(table, pd.DataFrame(growth))
    save_figure(fig, str(sm.output.timing_figure))
    plots.close(fig)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
