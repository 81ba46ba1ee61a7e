"""Rule dataset_summary: counts, taut-cable histogram and commanded-to-settled shift."""

import pandas as pd

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    df = pd.read_parquet(sm.input.dataset)
    params = sm.params.dataset
    table = dataset.summary(df, sm.params.angle_limit_deg, robot.n_cables,
                            far_m=params["reach_far_m"])
    notes = f"""
    Kept: converged and every settled angle within {sm.params.angle_limit_deg} deg. Of the kept
    samples a seeded draw puts {params['n_train']} in `train` and {params['n_test']} in `test`
    (the paper: "fewer than 35 thousand" and "about 18 thousand", from "about 50 thousand"); the
    remaining kept samples are `spare` and the others `dropped`; all stay in
    results/dataset.parquet, flagged. Neutral equilibria: the EE can turn without changing its
    height (two taut diagonal cables whose attachment line passes through the centre of mass), so
    the angles are not set by the lengths. The shift is |settled - commanded| of the centre of
    mass (IK at zero angles "assumed correct", as in the paper). The rest-to-commanded rows take
    every converged sample (dropped ones too); the merge stops a run where more than
    dataset.reach_max_share of them rest farther than dataset.reach_far_m.
    """
    files.write_table(table, sm.output.csv, title="Dataset summary", notes=notes,
                      md_path=sm.output.md)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
