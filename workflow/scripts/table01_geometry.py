"""Table 1: printed value, value used (from config), unit, and a note on every difference."""

import json

import numpy as np
import pandas as pd

from cablefk import files
from cablefk.model.robot import Robot


def used_value(robot_cfg: dict, key: str):
    """The config value behind a key like ``robot.anchors[2]``."""
    name, _, index = key.removeprefix("robot.").partition("[")
    value = robot_cfg[name]
    return value[int(index.rstrip("]"))] if index else value


def main(sm) -> None:
    Robot.from_config(sm.params.robot)  # refuses an invalid robot before writing anything
    printed = pd.read_csv(sm.input.printed)
    rows = []
    for rec in printed.itertuples(index=False):
        in_si = np.asarray(json.loads(rec.printed) if rec.printed.startswith("[")
                           else float(rec.printed)) * rec.scale_to_si
        used = np.asarray(used_value(sm.params.robot, rec.config_key), dtype=float)
        same = in_si.shape == used.shape and np.allclose(in_si, used, atol=1e-12)
        rows.append({
            "parameter": rec.parameter,
            "printed": rec.printed,
            "printed_unit": rec.unit_printed,
            "used": json.dumps(np.round(used, 6).tolist()),
            "unit": rec.si_unit,
            "config_key": rec.config_key,
            "note": "as printed" if same else "differs from print: see erratum in "
                                              "reports/assumptions.md",
        })
    table = pd.DataFrame(rows)
    files.write_table(table, sm.output.csv, title="Table 1: geometry and mass of the robot",
                   notes="`printed` is Table 1 of the paper as extracted; `used` is config.yaml "
                         "in SI units. Printed a3 = a4 leaves a corner missing and a2 has the "
                         "sign pattern of b3; the erratum gives each anchor the xy sign pattern "
                         "of its attachment (docs/PAPER.md section 4).")


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
