"""Rule performance_control: one control tick without the plant, and the closed loop's speed.

Measured side by side in one run (2 shared cores: timings are noisy).
"""

import time

import numpy as np
import pandas as pd

from cablefk.control.loop import PDController, TrackingResult, TrackingSetup, track
from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, write_table
from cablefk.learn.fk import FKModel


def per_call_us(fn, inputs) -> np.ndarray:
    """Wall time (us) of each call ``fn(*args)`` over ``inputs``."""
    out = np.empty(len(inputs))
    clock = time.perf_counter_ns
    for k, args in enumerate(inputs):
        t0 = clock()
        fn(*args)
        out[k] = (clock() - t0) * 1e-3
    return out


def main(sm) -> None:
    cfg = sm.params.control
    setup = TrackingSetup.from_config(sm.params.robot, cfg, sm.params.sim)
    robot, params = setup.robot, setup.params
    model = FKModel.load(sm.input.model)
    log = TrackingResult.from_parquet(sm.input.log).frame
    n = robot.n_cables
    ticks = int(sm.params.ticks)
    idx = np.arange(ticks) % len(log)
    L = log[[f"lm{i + 1}" for i in range(n)]].to_numpy()[idx]
    desired = log[["x_d", "y_d", "z_d"]].to_numpy()[idx]
    ff = np.zeros_like(desired)
    ff[:-1] = np.diff(desired, axis=0) * params.rate
    est = log[["x_hat", "y_hat", "z_hat"]].to_numpy()[idx]

    controller = PDController(robot, params)
    controller.reset(L[0])
    fk_us = per_call_us(model.predict, [(x,) for x in L])
    pd_us = per_call_us(controller.step, list(zip(desired, ff, est, strict=True)))
    controller.reset(L[0])


    def tick(lengths, p_d, v_ff):
        return controller.step(p_d, v_ff, model.predict(lengths)[:3])


    tick_us = per_call_us(tick, list(zip(L, desired, ff, strict=True)))

    Lt, Pt = dataset_arrays(pd.read_parquet(sm.input.dataset), "train")
    length_box, position_box = setup.training_boxes(Lt, Pt)
    plant = setup.plant()
    t0 = time.perf_counter()
    run = track(robot, plant, setup.helix, params, feedback="estimate", estimator=model.predict,
                length_box=length_box, position_box=position_box)
    wall = time.perf_counter() - t0
    simulated = float(run.frame["time"].iloc[-1]) + params.settle_time
    realtime = simulated / wall

    # The goals are judged in reports/performance.csv (workflow/data/performance_goals.yaml).
    def row(measure, value, unit):
        return {"measure": measure, "value": float(value), "unit": unit}

    tick_median = float(np.median(tick_us))
    rows = [
        row("control tick: FK + PD + Jacobian + integration (median)", tick_median, "us"),
        row("control tick, 99th percentile", np.percentile(tick_us, 99), "us"),
        row("FK model predict, one sample (median)", np.median(fk_us), "us"),
        row("PD + Jacobian + integration (median)", np.median(pd_us), "us"),
        row("closed loop with FK feedback on the MuJoCo plant: simulated / wall time", realtime,
            "x real time"),
        row("closed loop: wall time of the run", wall, "s"),
    ]
    table = pd.DataFrame(rows)
    notes = f"""
    {ticks} ticks timed one by one (time.perf_counter_ns) on the lengths, desired points and
    estimates of results/tracking_closed_loop_fk.parquet, without the plant; FK model
    `{model.label}` ({model.features} inputs, {sum(model.neurons.values())} neurons in all).
    The closed-loop row reruns the closed_loop_fk case ({simulated:.1f} s simulated, including
    {params.settle_time:g} s of settling, at {params.rate:g} Hz with the MuJoCo step of the sim
    config) and divides simulated by wall time. 2 shared cores: timings are noisy.
    """
    write_table(table, sm.output.csv, title="Control timing", notes=" ".join(notes.split()),
                md_path=sm.output.md)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
