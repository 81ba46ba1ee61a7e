"""Table 1: printed value beside the value used for the paper's robot, the geometry otherwise."""

import pandas as pd

from cablefk import files
from cablefk.model.robot import Robot
from cablefk.report import geometry_table


def main(sm) -> None:
    Robot.from_config(sm.params.robot)  # refuses an invalid robot before writing anything
    table, notes = geometry_table.table1(pd.read_csv(sm.input.printed), sm.params.robot)
    files.write_table(table, sm.output.csv, title="Table 1: geometry and mass of the robot",
                      notes=notes)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
