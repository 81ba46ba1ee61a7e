"""Rule performance_certificates_figure: certificate gap, time per query, and the nodes of
branch and bound over the dataset (our figure; its time panel makes it a timing file)."""

import numpy as np
import pandas as pd

from cablefk.files import rule_log
from cablefk.report import plots


def main(sm) -> None:
    table = pd.read_parquet(sm.input.samples)
    times = pd.read_parquet(sm.input.times)
    solved = table[table["status"].isin(["certified", "tied"])]
    fig, axes = plots.figure(1, 3, figsize=(11, 3.6))
    gap_nm = np.maximum(solved["gap_m"].to_numpy(float) * 1e9, 1e-3)
    counts, *_ = axes[0].hist(np.log10(gap_nm), bins=40, color="C0")
    axes[0].set_ylim(0, 1.3 * max(counts.max(), 1))  # headroom: the legend above the bars
    axes[0].set_xlabel("log10 certificate gap (nm; 1e-3 nm floor)")
    axes[0].set_ylabel("samples")
    tol_nm = float(sm.params.tol_m) * 1e9
    axes[0].axvline(np.log10(tol_nm), color="C3", ls="--", lw=0.8,
                    label=f"tolerance certify.tol_m ({tol_nm:g} nm)")
    axes[0].legend(fontsize=7, loc="upper left")
    ms = times["seconds"].to_numpy(float) * 1e3
    axes[1].hist(ms, bins=np.logspace(np.log10(max(ms.min(), 1e-2)), np.log10(ms.max()), 40),
                 color="C1")
    axes[1].set_xscale("log")
    axes[1].set_xlabel("time per query (ms, this machine)")
    axes[1].set_ylabel("samples")
    bnb = table.loc[table["nodes"] > 1, "nodes"].to_numpy()
    if bnb.size:
        axes[2].hist(bnb, bins=30, color="C2")
        axes[2].set_xlabel("branch-and-bound nodes (samples the root did not settle)")
        axes[2].set_ylabel("samples")
    else:
        axes[2].text(0.5, 0.5, f"all {len(table)} samples\nsettled by the root relaxation\n"
                     "(no branch and bound)", ha="center", va="center",
                     transform=axes[2].transAxes)
        axes[2].set_axis_off()
    shares = table["status"].value_counts()
    title = (f"Certificates of {len(table)} dataset samples: "
             + ", ".join(f"{k} {v}" for k, v in shares.items() if v))
    plots.finish(fig, sm.output[0], title)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
