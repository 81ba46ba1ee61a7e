"""Rule fig11_rmse_vs_neurons: train and test RMSE against neuron count (paper's Fig. 11).

Test RMSE is drawn for the figure only; the counts were chosen on the held-out part of the
training split (``validation``) or taken from the paper (``paper``).
"""

import json

import numpy as np
import pandas as pd

from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, save_figure
from cablefk.learn.fk import DISPLAY, OUTPUTS, FKModel
from cablefk.report import plots

sm = snakemake  # noqa: F821


def main() -> None:
    L, poses = dataset_arrays(pd.read_parquet(sm.input.dataset), "test",
                              sm.params.angle_limit_deg)
    summary = json.loads(open(sm.input.summary).read())
    paper_counts = sm.params.lolimot["paper_neurons"]
    fig, axes = plots.figure(2, 3, figsize=(11, 6.4))
    chosen = {"lengths": summary["neurons"]["validation"],
              "improved": summary["neurons"]["improved"]}
    for name, path, colour in (("lengths", sm.input.validation_full, "C0"),
                               ("improved", sm.input.improved_full, "C1")):
        full = FKModel.load(path)
        for j, (o, ax) in enumerate(zip(OUTPUTS, axes.ravel(), strict=True)):
            unit, k = DISPLAY[o]
            reg = full.models[j]
            n = np.array(reg.history_["neurons"])
            train = np.array(reg.history_["train_rmse"]) * k
            test = np.array([np.sqrt(np.mean((p - poses[:, j]) ** 2)) * k
                             for p in reg.staged_predict(full._transform(L))])
            ax.semilogy(n, train, "-", color=colour, lw=1.2, label=f"{name} inputs, train")
            ax.semilogy(n, test, "--", color=colour, lw=1.2, label=f"{name} inputs, test")
            c = chosen[name][o]
            ax.plot(c, test[c - 1], "o", color=colour, ms=7, mfc="none",
                    label=f"{name}: count chosen on held-out training data")
            if name == "lengths":
                ax.axvline(paper_counts[o], color="0.5", ls=":", lw=1, label="paper's count")
            ax.set(xlabel="neurons", ylabel=f"RMSE ({unit})")
            ax.set_title(f"{o}\nchosen {chosen['lengths'][o]} (lengths), "
                         f"{chosen['improved'][o]} (improved); paper {paper_counts[o]}", fontsize=8)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=7)
    fig.suptitle(f"LoLiMoT RMSE against neurons per output. Inputs: raw lengths (k_sigma "
                 f"{sm.params.lolimot['k_sigma']:g}) and improved ({full.features});\n"
                 "test RMSE is shown only here: the counts were chosen on held-out training data",
                 fontsize=9)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    save_figure(fig, str(sm.output[0]))
    plots.close(fig)


with rule_log(sm):
    main()
