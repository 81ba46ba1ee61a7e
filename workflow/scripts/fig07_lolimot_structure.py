"""Rule fig07_lolimot_structure: the learned partition and validity functions of one output.

The paper's Fig. 7 is a block diagram; here the learned model itself is shown for output z of
the paper-faithful model, on the 2-D slice of the length space through the median training
sample along the two most-split inputs (the other lengths held at that sample's values).
"""

import pandas as pd
from matplotlib.patches import Rectangle

from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, save_figure
from cablefk.learn.fk import FKModel
from cablefk.report import plots
from cablefk.report.lolimot_slice import validity_slice

OUTPUT = 2  # z

def main(sm) -> None:
    model = FKModel.load(sm.input.model)
    reg = model.models[OUTPUT]
    L, _ = dataset_arrays(pd.read_parquet(sm.input.dataset), "train",
                          sm.params.angle_limit_deg)
    sl = validity_slice(reg, L)
    dims, anchor, grid, phi, loc = sl.dims, sl.anchor, sl.grid, sl.phi, sl.loc
    G0, G1 = sl.mesh()

    fig, axes = plots.figure(1, 3, figsize=(11, 3.7))
    mm = 1e3
    ax = axes[0]
    ax.scatter(L[:, dims[0]] * mm, L[:, dims[1]] * mm, s=1, c="0.8", rasterized=True,
               label="training lengths")
    rects = sl.rectangles()
    for i, r in enumerate(rects):
        lo, hi = r["lo"] * mm, r["hi"] * mm
        ax.add_patch(Rectangle(lo, *(hi - lo), fill=False, lw=1.6 if r["holds"] else 0.7,
                               ec="C3" if r["holds"] else "0.3", ls="-" if r["on_slice"] else ":"))
        if r["on_slice"]:  # the neuron's number, as in the legend of (c)
            ax.text(*(lo + hi) / 2, str(i + 1), fontsize=6, ha="center", va="center", color="0.2")
    cut = sum(r["on_slice"] for r in rects)
    ax.plot(anchor[dims[0]] * mm, anchor[dims[1]] * mm, "k+", ms=10, label="slice point")
    ax.plot([], [], color="C3", lw=1.6, label="rectangle holding the slice point")
    ax.plot([], [], color="0.3", lw=0.7, label=f"cut by the slice (solid, {cut} of {len(rects)})")
    ax.set(xlabel=f"$l_{dims[0] + 1}$ (mm)", ylabel=f"$l_{dims[1] + 1}$ (mm)",
           title=f"(a) {len(loc['lo'])} rectangles of output z")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=7, ncol=2)

    ax = axes[1]
    winner = phi.argmax(axis=2)
    ax.pcolormesh(G0 * mm, G1 * mm, winner, cmap="tab20", shading="auto", alpha=0.5)
    for i in range(phi.shape[2]):
        ax.contour(G0 * mm, G1 * mm, phi[..., i], levels=[0.5], colors="k",
                   linewidths=0.6)
    ax.set(xlabel=f"$l_{dims[0] + 1}$ (mm)", ylabel=f"$l_{dims[1] + 1}$ (mm)",
           title="(b) dominant validity, contours $\\Phi_i = 0.5$")

    ax = axes[2]
    line = sl.line()
    for i in range(line.shape[1]):
        if line[:, i].max() > 0.05:
            ax.plot(grid[0] * mm, line[:, i], lw=1, label=f"neuron {i + 1}")
    ax.set(xlabel=f"$l_{dims[0] + 1}$ (mm)", ylabel="$\\Phi_i$", ylim=(0, 1.05),
           title=f"(c) validity functions along $l_{dims[0] + 1}$")
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=7)
    fig.suptitle(f"LoLiMoT structure, output z, paper model ({reg.n_neurons_} neurons, "
                 f"k_sigma = {reg.k_sigma:g}); other lengths fixed at the slice point", fontsize=9)
    fig.tight_layout()
    save_figure(fig, str(sm.output[0]))
    plots.close(fig)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
