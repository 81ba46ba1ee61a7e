"""Fig. 16 (emulated): helix tracking error on the emulated plant, every imperfection on."""

from cablefk import io, plots
from cablefk.control import TrackingResult
from cablefk.io import rule_log


def main(sm) -> None:
    emu = TrackingResult.from_parquet(sm.input.all)
    nom = TrackingResult.from_parquet(sm.input.nominal)
    fig, axes = plots.figure(2, 2, figsize=(10, 6), sharex=True)
    f, g = emu.frame, nom.frame
    for ax, name in zip(axes.flat[:3], "xyz", strict=True):
        ax.plot(f["time"], 1e3 * (f[name] - f[f"{name}_d"]), color="C3", lw=1.0,
                label="emulated plant")
        ax.plot(g["time"], 1e3 * (g[name] - g[f"{name}_d"]), color="C0", lw=0.9,
                label="simulated plant")
        ax.set_ylabel(f"{name} - {name}$_d$ (mm)")
    axes.flat[0].legend(fontsize=7)
    ax = axes.flat[3]
    ax.plot(f["time"], 1e3 * emu.errors, color="C3", lw=1.0,
            label=f"emulated plant: max {1e3 * emu.errors.max():.2f} mm")
    ax.plot(g["time"], 1e3 * nom.errors, color="C0", lw=0.9,
            label=f"simulated plant: max {1e3 * nom.errors.max():.2f} mm")
    ax.set_ylabel("|c - p$_d$| (mm)")
    ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("time (s)")
    status = "" if emu.completed else f" (stopped at {emu.stop_time:.2f} s: {emu.reason})"
    fig.suptitle("Fig. 16 (EMULATED, not hardware): helix tracking error with FK feedback, "
                 f"every imperfection on{status}", fontsize=10)
    fig.tight_layout()
    io.save_figure(fig, sm.output[0])
    plots.close(fig)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
