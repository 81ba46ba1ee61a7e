"""Time of the certified query against eq. 5 multi-start and the control period."""

import numpy as np
import pandas as pd

from cablefk import files, streams
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import certify, statics
from cablefk.report import certify_timing


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    params = certify.CertifyParams.from_config(sm.params.certify)
    cfg = sm.params.benchmarks
    frame = pd.read_parquet(sm.input.dataset)
    rows = np.flatnonzero(dataset.kept_mask(frame, sm.params.angle_limit_deg))
    rng = streams.rng(sm.params.seed, "performance_certify")
    rows = np.sort(rng.choice(rows, size=min(int(cfg["certify_samples"]), len(rows)),
                              replace=False))
    L = frame[dataset.length_columns(robot.n_cables)].to_numpy(float)[rows]
    drop = float(cfg["certify_top_heavy_drop_m"])
    heavy = certify_timing.top_heavy(robot, drop)
    poses = frame[list(dataset.POSE_COLUMNS)].to_numpy(float)[rows]
    heavy_L = heavy.ik(poses[:int(cfg["certify_top_heavy_samples"])])
    table = pd.DataFrame(certify_timing.timing_table(
        robot, L, heavy_L, heavy, params, statics.StaticsParams.from_config(sm.params.statics),
        int(cfg["certify_eq5_samples"]), float(sm.params.control_rate), int(sm.threads)))
    files.write_table(table, sm.output.csv, md_path=sm.output.md,
                      title="Time of the certified lowest equilibrium",
                      notes=certify_timing.notes(table.to_dict("records"), drop,
                                                 float(sm.params.control_rate)))


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
