"""Rules fig09_train_errors and fig10_test_errors: error of each output over the samples of
one split (the paper's Figs. 9 and 10); ``params.split`` says which."""

import pandas as pd

from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, save_figure
from cablefk.learn.fk import DISPLAY, OUTPUTS, FKModel
from cablefk.report import plots


def main(sm) -> None:
    L, poses = dataset_arrays(pd.read_parquet(sm.input.dataset), sm.params.split,
                              sm.params.angle_limit_deg)
    errors = {name: FKModel.load(path).predict(L) - poses
              for name, path in (("paper", sm.input.paper), ("improved", sm.input.improved))}
    fig = plots.output_error_figure(errors, sm.params.split, OUTPUTS, DISPLAY)
    save_figure(fig, str(sm.output[0]))
    plots.close(fig)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
