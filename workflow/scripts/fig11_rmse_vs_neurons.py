"""Rule fig11_rmse_vs_neurons: train and test RMSE against neuron count (paper's Fig. 11).

The whole grown curve of each output to where the stopping rule ended it, with the rule's
count, the count kept under the query budget and what the paper's "lowest and closest" rule
picks. Test RMSE is drawn for the figure only (at up to ~40 counts per curve); every count
was chosen on the held-out part of the training split.
"""

import json

import numpy as np
import pandas as pd

from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, save_figure
from cablefk.learn.fk import DISPLAY, OUTPUTS, FKModel
from cablefk.report import plots

MARKS = {"rule": ("o", "stopping rule's count"), "chosen": ("x", "kept (query budget)"),
         "paper_rule": ("^", "paper's rule (lowest and closest)")}


def main(sm) -> None:
    L, poses = dataset_arrays(pd.read_parquet(sm.input.dataset), "test",
                              sm.params.angle_limit_deg)
    selection = json.loads(open(sm.input.summary).read())["selection"]
    paper_counts = sm.params.lolimot["paper_neurons"]
    fig, axes = plots.figure(2, 3, figsize=(12, 7))
    for name, path, colour in (("validation", sm.input.validation_full, "C0"),
                               ("improved", sm.input.improved_full, "C1")):
        full = FKModel.load(path)
        F = full._transform(L)
        for j, (o, ax) in enumerate(zip(OUTPUTS, axes.ravel(), strict=True)):
            unit, k = DISPLAY[o]
            reg, rec = full.models[j], selection[name][o]
            n = np.array(reg.history_["neurons"])
            ax.semilogy(n, np.array(reg.history_["train_rmse"]) * k, "-", color=colour, lw=1,
                        label=f"{name}: train")
            ax.semilogy(n, np.array(reg.history_["val_rmse"]) * k, ":", color=colour, lw=1,
                        label=f"{name}: held-out")
            marks = {rec[key] for key in MARKS}
            counts = sorted(set(np.unique(np.linspace(1, len(n), 40).astype(int))) | marks)
            test = {c: np.sqrt(np.mean((reg.truncated(c).predict(F) - poses[:, j]) ** 2)) * k
                    for c in counts}
            ax.semilogy(counts, [test[c] for c in counts], "--", color=colour, lw=1.2,
                        label=f"{name}: test")
            for key, (marker, text) in MARKS.items():
                ax.plot(rec[key], test[rec[key]], marker, color=colour, ms=7, mfc="none",
                        label=f"{name}: {text}")
            if name == "validation":
                ax.axvline(paper_counts[o], color="0.5", ls=":", lw=1, label="paper's count")
            ax.set(xlabel="neurons", ylabel=f"RMSE ({unit})")
        for o, ax in zip(OUTPUTS, axes.ravel(), strict=True):
            v, i = selection["validation"][o], selection["improved"][o]
            ax.set_title(f"{o}: raw lengths grown {v['grown']}, rule {v['rule']}, kept "
                         f"{v['chosen']}\nimproved grown {i['grown']}, rule {i['rule']}, kept "
                         f"{i['chosen']}; paper {paper_counts[o]}", fontsize=8)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=5, fontsize=7)
    fig.suptitle(f"LoLiMoT RMSE against neurons per output, grown until the stopping rule "
                 f"(raw lengths, and improved inputs {full.features});\ntest RMSE is shown only "
                 "here: every count was chosen on held-out training data", fontsize=9)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    save_figure(fig, str(sm.output[0]))
    plots.close(fig)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
