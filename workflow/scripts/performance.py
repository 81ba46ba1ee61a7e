"""reports/performance.csv: every speed goal of the project against its measured value."""

import pandas as pd
import yaml

from cablefk import files
from cablefk.report import comparison


def main(sm) -> None:
    with open(sm.input.goals) as fh:
        goals = yaml.safe_load(fh)
    tables: dict[str, pd.DataFrame] = {}

    def read(rel: str) -> pd.DataFrame:
        return tables.setdefault(rel, pd.read_csv(rel))

    rows = []
    for gid, g in goals.items():
        value = comparison.our_value(g, sm.params.config, read)
        op, target = g["goal"]["op"], float(g["goal"]["value"])
        rows.append({"id": gid, "area": g["area"], "measure": g["measure"], "value": value,
                     "unit": g["unit"], "goal": f"{op} {target:g}",
                     "meets_goal": bool(comparison.OPS[op](value, target)),
                     "source": g["source"]})
    table = pd.DataFrame(rows)
    files.write_table(table, sm.output.csv, title="Performance against the project's goals",
                   notes="Each value is read from the benchmark table named in `source`, "
                         "written in the same run; ratios compare methods measured side by "
                         "side. Timings come from a shared 2-core machine: compare ratios.")


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
