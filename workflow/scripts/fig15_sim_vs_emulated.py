"""Fig. 15 (emulated): FK estimate and simulation against the emulated plant across the grid."""

import numpy as np
import pandas as pd

from cablefk.files import rule_log
from cablefk.report import plots


def main(sm) -> None:
    f = pd.read_parquet(sm.input.points)
    xyz = list("xyz")
    emu = f[[f"{c}_emulated" for c in xyz]].to_numpy()
    est = f[[f"{c}_hat" for c in xyz]].to_numpy()
    simu = f[[f"{c}_sim" for c in xyz]].to_numpy()
    fig, (ax, bar) = plots.figure(1, 2, figsize=(11, 5.2),
                                  gridspec_kw={"width_ratios": [1, 1.5]})
    ax.scatter(f["x_cmd"], f["y_cmd"], marker="+", color="0.6", s=30, label="commanded")
    ax.scatter(simu[:, 0], simu[:, 1], marker="o", facecolors="none", edgecolors="C0", s=30,
               label="simulation (nominal model)")
    ax.scatter(emu[:, 0], emu[:, 1], marker="x", color="C3", s=26, label="emulated plant")
    ax.scatter(est[:, 0], est[:, 1], marker="^", facecolors="none", edgecolors="C2", s=26,
               label="FK estimate from emulated encoders")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    ax.set_title("top view of the grid (all heights)", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    k = np.arange(len(f))
    e_fk = 1e3 * np.linalg.norm(est - emu, axis=1)
    e_sim = 1e3 * np.linalg.norm(simu - emu, axis=1)
    bar.bar(k - 0.2, e_fk, width=0.4, color="C2",
            label=f"|FK - emulated|, max {e_fk.max():.2f} mm")
    bar.bar(k + 0.2, e_sim, width=0.4, color="C0",
            label=f"|simulation - emulated|, max {e_sim.max():.2f} mm")
    bar.set_xlabel("grid point")
    bar.set_ylabel("distance (mm)")
    bar.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)  # off the bars
    bar.set_title("position differences per point", fontsize=9)
    plots.finish(fig, sm.output[0], "Fig. 15 (EMULATED, not hardware): FK model and simulation "
                 "against the emulated robot at points across the workspace")


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
