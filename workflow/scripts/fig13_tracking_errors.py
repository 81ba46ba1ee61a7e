"""Fig. 13: helix tracking error of the true position against time (x, y, z and total)."""

import numpy as np

from cablefk import io, plots
from cablefk.control import TrackingResult
from cablefk.io import rule_log

CASES = {"fk": ("closed loop, controller's FK model", "C0"),
         "paper": ("closed loop, paper-faithful FK model", "C1"),
         "perfect": ("closed loop, true position", "C2"),
         "open_loop": ("open loop (IK at zero angles)", "0.5")}


def main(sm) -> None:
    logs = {key: TrackingResult.from_parquet(getattr(sm.input, key)) for key in CASES}
    fig, axes = plots.figure(2, 2, figsize=(10, 6), sharex=True)
    main_log = logs["fk"].frame
    t = main_log["time"].to_numpy()
    for ax, name in zip(axes.flat[:3], "xyz", strict=True):
        for key, (label, color) in CASES.items():
            f = logs[key].frame
            ax.plot(f["time"], 1e3 * (f[name] - f[f"{name}_d"]), color=color, lw=1.0,
                    label=label)
        ax.set_ylabel(f"{name} - {name}$_d$ (mm)")
    ax = axes.flat[3]
    for key, (label, color) in CASES.items():
        log = logs[key]
        ax.plot(log.frame["time"], 1e3 * log.errors, color=color, lw=1.0,
                label=f"{label}: max {1e3 * log.errors.max():.2f} mm")
    ax.set_ylabel("|c - p$_d$| (mm)")
    ax.set_yscale("log")
    ax.set_ylim(bottom=max(1e-3, 1e3 * np.min([lg.errors[1:].min() for lg in logs.values()])))
    ax.legend(fontsize=7, loc="lower right")
    for ax in axes[1]:
        ax.set_xlabel("time (s)")
    axes.flat[0].set_title("error components (true minus desired)", fontsize=9)
    axes.flat[3].set_title("total error", fontsize=9)
    fig.suptitle(f"Fig. 13 (reproduced): helix tracking error on the MuJoCo plant, "
                 f"{t[-1]:.0f} s", fontsize=10)
    fig.tight_layout()
    io.save_figure(fig, sm.output[0])
    plots.close(fig)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
