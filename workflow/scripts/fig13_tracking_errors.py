"""Fig. 13: helix tracking error of the true position against time (x, y, z and total)."""

import numpy as np

from cablefk.control.loop import TrackingResult
from cablefk.files import rule_log
from cablefk.report import plots

CASES = {"fk": ("closed loop, controller's FK model", "C0"),
         "paper": ("closed loop, paper-faithful FK model", "C1"),
         "perfect": ("closed loop, true position", "C2"),
         "exact": ("closed loop, exact FK (FKModel.solve)", "C4"),
         "open_loop": ("open loop (IK at zero angles)", "0.5")}


def main(sm) -> None:
    logs = {key: TrackingResult.from_parquet(getattr(sm.input, key)) for key in CASES}
    fig, axes = plots.figure(2, 2, figsize=(10, 6), sharex=True)
    runs = [plots.ErrorRun(logs[key].frame, logs[key].errors, label, color)
            for key, (label, color) in CASES.items()]
    plots.tracking_error_panels(axes, runs)
    ax = axes.flat[3]
    ax.set_yscale("log")
    ax.set_ylim(bottom=max(1e-3, 1e3 * np.min([lg.errors[1:].min() for lg in logs.values()])))
    # Below the panels, off the traces (each panel's lines fill its whole width).
    fig.legend(*ax.get_legend_handles_labels(), fontsize=7, loc="lower center", ncol=3,
               bbox_to_anchor=(0.5, 0.0))
    axes.flat[0].set_title("error components (true minus desired)", fontsize=9)
    axes.flat[3].set_title("total error", fontsize=9)
    t = logs["fk"].frame["time"].to_numpy()
    plots.finish(fig, sm.output[0], f"Fig. 13 (reproduced): helix tracking error on the MuJoCo "
                 f"plant, {t[-1]:.0f} s", rect=(0, 0.08, 1, 1))


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
