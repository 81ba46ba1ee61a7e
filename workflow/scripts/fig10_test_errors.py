"""Rule fig10_test_errors: error of each output over the test samples (paper's Fig. 10)."""

import pandas as pd

from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, save_figure
from cablefk.learn.fk import DISPLAY, OUTPUTS, FKModel
from cablefk.report import plots

sm = snakemake  # noqa: F821


def main() -> None:
    L, poses = dataset_arrays(pd.read_parquet(sm.input.dataset), "test",
                              sm.params.angle_limit_deg)
    errors = {name: FKModel.load(path).predict(L) - poses
              for name, path in (("paper", sm.input.paper), ("improved", sm.input.improved))}
    fig = plots.output_error_figure(errors, "test", OUTPUTS, DISPLAY)
    save_figure(fig, str(sm.output[0]))
    plots.close(fig)


with rule_log(sm):
    main()
