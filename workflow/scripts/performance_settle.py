"""Rule performance_settle: ms per sample of three ways to the rest pose, on the same samples
(see cablefk.report.settle_timing: MuJoCo with and without continuation, single-start eq. 5)."""

import numpy as np

from cablefk import files
from cablefk.data import sweeps
from cablefk.model.robot import Robot
from cablefk.physics import sim, statics
from cablefk.report import settle_timing


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    lengths = settle_timing.samples(robot, sweeps.SweepParams.from_config(sm.params.sweeps),
                                    int(sm.params.samples))
    settler = sim.Settler(robot, sim.SimParams.from_config(sm.params.sim))
    settler.settle_many(lengths[:3])  # compiled (and its speedup chosen) before timing
    ms, results = settle_timing.time_methods(
        robot, settler, statics.StaticsParams.from_config(sm.params.statics), lengths)
    notes = settle_timing.settle_notes(ms, len(lengths), int(np.sum(results["a"].neutral)),
                                       settler.speedup)
    files.write_table(settle_timing.settle_table(ms, results), sm.output.csv,
                      title="Settling performance", notes=notes, md_path=sm.output.md)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
