"""Per-query time of every FK method on the same dataset samples (the paper's claim that
optimisation is too slow online). Timings from one run, side by side; the machine is shared,
so read the ratios, not the absolute numbers."""

import numpy as np
import pandas as pd

from cablefk import files, streams
from cablefk.data import dataset
from cablefk.learn.fk import FKModel
from cablefk.model.robot import Robot
from cablefk.physics import sim, statics
from cablefk.report import fk_methods


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    params = statics.StaticsParams.from_config(sm.params.statics)
    cfg = sm.params.benchmarks
    frame = pd.read_parquet(sm.input.dataset)
    mask = dataset.kept_mask(frame, sm.params.angle_limit_deg)
    if "split" in frame and (mask & (frame["split"] == "test").to_numpy()).any():
        mask &= (frame["split"] == "test").to_numpy()
    rows = np.flatnonzero(mask)
    rng = streams.rng(sm.params.seed, "fk_methods")
    rows = np.sort(rng.choice(rows, size=min(int(cfg["fk_methods_samples"]), len(rows)),
                              replace=False))
    L = frame[dataset.length_columns(robot.n_cables)].to_numpy(float)[rows]
    truth = frame[list(dataset.POSE_COLUMNS)].to_numpy(float)[rows]
    reps = int(cfg["batch_repeats"])
    table = fk_methods.method_table(
        fk_methods.optimisation_rows(robot, params, L, truth)
        + fk_methods.socp_rows(robot, params, L, truth, reps)
        + fk_methods.model_rows(robot, sim.SimParams.from_config(sm.params.sim),
                                FKModel.load(sm.input.fk_model), L, truth, reps))
    files.write_table(table, sm.output.csv, md_path=sm.output.md,
                      title="Per-query time of the FK methods",
                      notes=fk_methods.method_notes(table, params.starts,
                                                    sm.params.control_rate))


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
