"""Fig. 3: open-loop helix of the large (top) and the small (bottom) EE against the desired."""

import numpy as np
import pandas as pd

from cablefk import io, plots
from cablefk.io import rule_log


def main(sm) -> None:
    paths = pd.read_parquet(sm.input.paths)
    size = sm.params.ee_size
    fig = plots.plt.figure(figsize=(10, 8))
    for row, d in enumerate((float(size["large"]), float(size["small"]))):
        f = paths[np.isclose(paths["diameter"], d)]
        err = 1e3 * np.linalg.norm(f[["x", "y", "z"]].to_numpy()
                                   - f[["x_d", "y_d", "z_d"]].to_numpy(), axis=1)
        ax = fig.add_subplot(2, 2, 2 * row + 1, projection="3d")
        ax.plot(f["x_d"], f["y_d"], f["z_d"], "k--", lw=1.1, label="desired")
        ax.plot(f["x"], f["y"], f["z"], color="C3" if row == 0 else "C0", lw=1.0,
                label=f"{d * 1e3:.0f} mm EE")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.view_init(elev=22, azim=-55)
        ax.legend(fontsize=7)
        ax.set_title(f"{'large' if row == 0 else 'small'} EE, {d * 1e3:.0f} mm", fontsize=9)
        ax2 = fig.add_subplot(2, 2, 2 * row + 2)
        ax2.plot(f["time"], err, color="C3" if row == 0 else "C0", lw=1.0)
        ax2.set_xlabel("time (s)")
        ax2.set_ylabel("|c - p$_d$| (mm)")
        ax2.set_title(f"open-loop error, max {err.max():.1f} mm", fontsize=9)
    fig.suptitle("Fig. 3 (reproduced): open-loop path of a large and a small end-effector "
                 "(IK lengths at zero angles, MuJoCo plant)", fontsize=10)
    fig.tight_layout()
    io.save_figure(fig, sm.output[0])
    plots.close(fig)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
