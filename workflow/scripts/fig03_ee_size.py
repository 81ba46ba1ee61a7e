"""Fig. 3: open-loop helix of the large (top) and the small (bottom) EE against the desired."""

import numpy as np
import pandas as pd

from cablefk.control.loop import path_errors
from cablefk.files import rule_log
from cablefk.report import plots


def main(sm) -> None:
    paths = pd.read_parquet(sm.input.paths)
    size = sm.params.ee_size
    fig = plots.plt.figure(figsize=(10, 8))
    for row, d in enumerate((float(size["large"]), float(size["small"]))):
        f = paths[np.isclose(paths["diameter"], d)]
        color = "C3" if row == 0 else "C0"
        ax = fig.add_subplot(2, 2, 2 * row + 1, projection="3d")
        ax.plot(f["x_d"], f["y_d"], f["z_d"], "k--", lw=1.1, label="desired")
        ax.plot(f["x"], f["y"], f["z"], color=color, lw=1.0, label=f"{d * 1e3:.0f} mm EE")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.view_init(elev=22, azim=-55)
        plots.sparse_3d_ticks(ax)
        ax.legend(fontsize=7)
        ax.set_title(f"{'large' if row == 0 else 'small'} EE, {d * 1e3:.0f} mm", fontsize=9)
        ax2 = fig.add_subplot(2, 2, 2 * row + 2)
        err = path_errors(f)
        plots.total_error(ax2, f["time"], err, color=color, lw=1.0)
        ax2.set_xlabel("time (s)")
        ax2.set_title(f"open-loop error, max {1e3 * err.max():.1f} mm", fontsize=9)
    plots.finish(fig, sm.output[0], "Fig. 3 (reproduced): open-loop path of a large and a small "
                 "end-effector (IK lengths at zero angles, MuJoCo plant)")


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
