"""Fig. 16 (emulated): helix tracking error on the emulated plant, every imperfection on."""

from cablefk.control.loop import TrackingResult
from cablefk.files import rule_log
from cablefk.report import plots


def main(sm) -> None:
    emu = TrackingResult.from_parquet(sm.input.all)
    nom = TrackingResult.from_parquet(sm.input.nominal)
    exact = TrackingResult.from_parquet(sm.input.all_exact)
    fig, axes = plots.figure(2, 2, figsize=(10, 6), sharex=True)
    plots.tracking_error_panels(axes, [
        plots.ErrorRun(emu.frame, emu.errors, "emulated plant", "C3", 1.0),
        plots.ErrorRun(nom.frame, nom.errors, "simulated plant", "C0", 0.9),
        plots.ErrorRun(exact.frame, exact.errors, "emulated plant, exact FK", "C4", 0.9)])
    axes.flat[0].legend(fontsize=7)
    axes.flat[3].legend(fontsize=7)
    status = "" if emu.completed else f" (stopped at {emu.stop_time:.2f} s: {emu.reason})"
    plots.finish(fig, sm.output[0], "Fig. 16 (EMULATED, not hardware): helix tracking error "
                 f"with FK feedback, every imperfection on{status}")


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
