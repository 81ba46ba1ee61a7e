"""Uniqueness study of the lowest equilibrium (the paper's claim C3), on dataset length sets.

For random kept dataset samples: eq. 5 from many starts (distinct local minima, is the lowest
unique?) and the simulated EE released from random poses inside the workspace (does it come
to rest at the lowest minimum?).
"""

import dataclasses
import functools

import numpy as np
import pandas as pd

from cablefk import files, streams
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import sim, statics, uniqueness
from cablefk.report.uniqueness_verdict import verdict


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    cfg = sm.params.uniqueness
    params = statics.StaticsParams.from_config(sm.params.statics)
    params = dataclasses.replace(params, start_angle=float(np.deg2rad(cfg["start_angle_deg"])))
    limit = float(np.deg2rad(sm.params.angle_limit_deg))
    settings = uniqueness.UniquenessSettings(
        starts=int(cfg["starts"]), releases=int(cfg["releases"]),
        release_angle=float(np.deg2rad(cfg["release_angle_deg"])), workspace_angle=limit,
        match_tol=float(cfg["match_tol_m"]), match_margin=float(cfg["match_margin"]))
    frame = pd.read_parquet(sm.input.dataset)
    rows = np.flatnonzero(dataset.kept_mask(frame, sm.params.angle_limit_deg))
    seed = streams.seed_sequence(sm.params.seed, "uniqueness")
    pick_seed, study_seed = seed.spawn(2)
    count = min(int(cfg["n_length_sets"]), len(rows))
    chosen = np.sort(np.random.default_rng(pick_seed).choice(rows, size=count, replace=False))
    lengths = frame[dataset.length_columns(robot.n_cables)].to_numpy(float)[chosen]
    factory = functools.partial(sim.Settler, params=sim.SimParams.from_config(sm.params.sim))
    table = uniqueness.uniqueness_study(
        robot, lengths, study_seed, settings, params, factory, workers=sm.threads,
        progress=lambda it: files.progress_lines(it, count, "uniqueness: length sets"))
    table.insert(1, "sample_id", dataset.sample_ids(frame)[chosen])
    files.write_parquet(table, sm.output.sets)
    summary = uniqueness.summarise_uniqueness(table, settings)
    files.write_table(summary, sm.output.csv, md_path=sm.output.md,
                   title="Uniqueness of the lowest equilibrium (claim C3)",
                   notes=verdict(table, cfg, sm.params.angle_limit_deg))


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
