"""Rule fig10_test_errors: error of each output over the test samples (paper's Fig. 10)."""

import numpy as np
import pandas as pd

from cablefk import plots
from cablefk.fk import DISPLAY, OUTPUTS, FKModel, dataset_arrays
from cablefk.io import rule_log, save_figure

SPLIT = "test"

sm = snakemake  # noqa: F821


def main() -> None:
    L, poses = dataset_arrays(pd.read_parquet(sm.input.dataset), SPLIT,
                              np.deg2rad(sm.params.angle_limit_deg))
    models = {"paper": FKModel.load(sm.input.paper), "improved": FKModel.load(sm.input.improved)}
    fig, axes = plots.figure(3, 2, figsize=(10, 7), sharex=True)
    idx = np.arange(len(L))
    for name, colour in (("paper", "0.55"), ("improved", "C0")):
        err = models[name].predict(L) - poses
        for j, (o, ax) in enumerate(zip(OUTPUTS, axes.T.ravel(), strict=True)):
            unit, k = DISPLAY[o]
            e = err[:, j] * k
            ax.plot(idx, e, ".", ms=1, color=colour, rasterized=True,
                    label=f"{name}: MAE {np.abs(e).mean():.3g} {unit}")
            ax.set(ylabel=f"{o} error ({unit})")
            ax.legend(loc="upper right", fontsize=7, markerscale=8)
    for ax in axes[-1]:
        ax.set_xlabel(f"{SPLIT} sample")
    fig.suptitle(f"FK model error on the {SPLIT} samples (predicted - settled)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, str(sm.output[0]))
    plots.close(fig)


with rule_log(sm):
    main()
