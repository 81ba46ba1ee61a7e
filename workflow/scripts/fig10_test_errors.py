"""Rule fig10_test_errors: error of each output over the test samples (paper's Fig. 10)."""

import numpy as np
import pandas as pd

from cablefk import plots
from cablefk.fk import DISPLAY, OUTPUTS, FKModel, dataset_arrays
from cablefk.io import rule_log, save_figure

sm = snakemake  # noqa: F821


def main() -> None:
    L, poses = dataset_arrays(pd.read_parquet(sm.input.dataset), "test",
                              np.deg2rad(sm.params.angle_limit_deg))
    errors = {name: FKModel.load(path).predict(L) - poses
              for name, path in (("paper", sm.input.paper), ("improved", sm.input.improved))}
    fig = plots.output_error_figure(errors, "test", OUTPUTS, DISPLAY)
    save_figure(fig, str(sm.output[0]))
    plots.close(fig)


with rule_log(sm):
    main()
