"""Every converged dataset sample certified globally lowest (cablefk.physics.certify)."""

import sys
import time

import numpy as np
import pandas as pd

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import certify
from cablefk.report import certificates


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    params = certify.CertifyParams.from_config(sm.params.certify)
    frame = pd.read_parquet(sm.input.dataset)
    rows = np.flatnonzero(dataset.converged_mask(frame))
    L = frame[dataset.length_columns(robot.n_cables)].to_numpy(float)[rows]

    def progress(done: int, total: int) -> None:
        print(f"certificates: {done}/{total} samples", file=sys.stderr, flush=True)

    started = time.perf_counter()
    certs = certify.certify_batch(robot, L, params, workers=sm.threads, progress=progress)
    wall = time.perf_counter() - started
    table = certificates.sample_table(dataset.sample_ids(frame)[rows], certs,
                                      frame["z"].to_numpy(float)[rows], params)
    # Wall times stay out of the byte-stable results/certificates.parquet.
    files.write_parquet(table.drop(columns="seconds"), sm.output.samples)
    files.write_parquet(table[["sample_id", "nodes", "seconds"]], sm.output.times)
    files.write_table(certificates.summary(table), sm.output.csv, md_path=sm.output.md,
                      title="Certified lowest equilibria of the dataset",
                      notes="\n".join(certificates.notes(table, params, len(frame))))
    files.write_table(certificates.timing(table, wall, sm.threads), sm.output.perf,
                      md_path=sm.output.perf_md,
                      title="Time to certify the dataset",
                      notes=f"{len(table)} samples on {sm.threads} processes; this machine's "
                            "timings, not compared between runs.")


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
