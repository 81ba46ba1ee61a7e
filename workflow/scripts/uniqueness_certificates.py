"""The uniqueness study's length sets certified: verdicts beside the multi-start ones."""

import pandas as pd

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import certify
from cablefk.report import certificates


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    params = certify.CertifyParams.from_config(sm.params.certify)
    sets = pd.read_parquet(sm.input.sets)
    frame = pd.read_parquet(sm.input.dataset)
    frame = frame.set_index(dataset.sample_ids(frame))
    L = frame.loc[sets["sample_id"], dataset.length_columns(robot.n_cables)].to_numpy(float)
    certifier = certify.Certifier(robot, params)
    certs = [certifier.certify(row, spread=True) for row in L]
    files.write_parquet(certificates.uniqueness_sets(sets, certs), sm.output.sets)
    table = certificates.uniqueness_agreement(sets, certs)
    files.write_table(table, sm.output.csv, md_path=sm.output.md,
                      title="Uniqueness of the lowest equilibrium (C3): certificates beside "
                            "the multi-start verdicts",
                      notes="\n".join(certificates.uniqueness_notes(sets, certs, params)))


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
