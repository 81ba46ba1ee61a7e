"""Rule performance_control: one control tick without the plant, and the closed loop's speed.

Measured side by side in one run (2 shared cores: timings are noisy); the rows and their
note are cablefk.report.control_timing's.
"""

import time

import pandas as pd

from cablefk.control.loop import TrackingResult, TrackingSetup, track
from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, write_table
from cablefk.learn.fk import FKModel
from cablefk.report import control_timing as ct


def main(sm) -> None:
    setup = TrackingSetup.from_config(sm.params.robot, sm.params.control, sm.params.sim)
    robot, params = setup.robot, setup.params
    model = FKModel.load(sm.input.model)
    log = TrackingResult.from_parquet(sm.input.log).frame
    ticks = int(sm.params.ticks)
    inputs = ct.tick_inputs(log, robot.n_cables, ticks, params.rate)
    times = ct.time_ticks(robot, params, model.predict, *inputs)

    Lt, Pt = dataset_arrays(pd.read_parquet(sm.input.dataset), "train")
    length_box, position_box = setup.training_boxes(Lt, Pt)
    plant = setup.plant()
    t0 = time.perf_counter()
    run = track(robot, plant, setup.helix, params, feedback="estimate", estimator=model.predict,
                length_box=length_box, position_box=position_box)
    wall = time.perf_counter() - t0
    simulated = float(run.frame["time"].iloc[-1]) + params.settle_time

    table = ct.timing_table(times, simulated / wall, wall)
    notes = ct.timing_notes(ticks, model.label, model.features, sum(model.neurons.values()),
                            simulated, params.settle_time, params.rate)
    write_table(table, sm.output.csv, title="Control timing", notes=notes, md_path=sm.output.md)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
