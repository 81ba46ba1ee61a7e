"""Rule ext_fk_exact: our figure (not the paper's) of learned vs exact FK errors per domain."""

import numpy as np
import pandas as pd

from cablefk.files import TABLE_RESOLUTION, rule_log
from cablefk.report import plots

# Errors are drawn at the resolution reports/fk_exact.csv writes them at (the eq. 5 reference
# differs between CPUs by about 1e-5 mm, so finer digits are its noise and would move the
# boxes): the learned estimate's in 10 um steps, the exact answer's in 1 um steps, and an
# error below 1 um (every exact answer that agrees with the reference) at the 1 um floor.
STEP_MM = {"learned_position_mm": TABLE_RESOLUTION["fk_exact.csv"]["learned_position_mm_max"],
           "exact_position_mm": TABLE_RESOLUTION["fk_exact.csv"]["mm"]}
FLOOR_MM = TABLE_RESOLUTION["fk_exact.csv"]["mm"]  # log scale: nothing is drawn below, mm


def main(sm) -> None:
    cases = pd.read_parquet(sm.input.cases)
    cases = cases[cases["reference_status"] == "optimal"]
    domains = list(dict.fromkeys(cases["domain"]))
    fig, ax = plots.figure(figsize=(7.5, 3.8))
    for k, name in enumerate(domains):
        part = cases[cases["domain"] == name]
        solved = part["status"].isin(["exact", "neutral"])
        # The exact answers' median in blue: their box is flat at the 1 um floor.
        for shift, column, colour, median, rows in (
                (-0.17, "learned_position_mm", "0.55", "k", part),
                (0.17, "exact_position_mm", "C0", "C0", part[solved])):
            step = STEP_MM[column]
            values = np.maximum(np.round(rows[column].to_numpy(dtype=float) / step) * step,
                                FLOOR_MM)
            if values.size:
                ax.boxplot(values, positions=[k + shift], widths=0.28, showfliers=True,
                           patch_artist=True, boxprops={"facecolor": colour, "alpha": 0.6},
                           medianprops={"color": median, "lw": 2.5, "zorder": 3},
                           flierprops={"markersize": 2})
    ax.set_yscale("log")
    ax.set_xticks(range(len(domains)), domains, rotation=15)
    ax.set_ylabel("position error vs eq. 5 multi-start (mm)")
    ax.axhline(1e-3, color="C3", lw=0.8, ls="--", zorder=4,
               label="1 um (errors below, at the reference's noise, drawn at it)")
    ax.plot([], [], "s", color="0.55", label="learned estimate (FKModel.predict)")
    ax.plot([], [], "s", color="C0", label="exact FK (FKModel.solve), its median in blue")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, fontsize=7)  # off the boxes
    plots.finish(fig, sm.output[0], "Ours: learned vs exact FK per domain (not a paper figure)")


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
