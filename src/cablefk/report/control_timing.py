"""The control-timing table (reports/performance_control): one control tick without the plant,
timed call by call, and the closed loop's speed, measured side by side in one run.

Units: us per call, s of wall time; "x real time" is simulated over wall time.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from cablefk.control.loop import PDController

FloatArray = NDArray[np.float64]


def per_call_us(fn: Callable[..., Any], inputs: Sequence[tuple]) -> FloatArray:
    """Wall time (us) of each call ``fn(*args)`` over ``inputs``, ``(len(inputs),)``."""
    out = np.empty(len(inputs))
    clock = time.perf_counter_ns
    for k, args in enumerate(inputs):
        t0 = clock()
        fn(*args)
        out[k] = (clock() - t0) * 1e-3
    return out


def tick_inputs(log: pd.DataFrame, n_cables: int, ticks: int, rate: float
                ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """What ``ticks`` control ticks take, read off a tracking log (cycled when it is shorter):
    measured lengths ``(ticks, n_cables)`` m, desired points, feed-forward velocities (the
    desired points' differences times ``rate`` Hz, zero at the last tick) and estimates,
    each ``(ticks, 3)`` m or m/s."""
    idx = np.arange(ticks) % len(log)
    lengths = log[[f"lm{i + 1}" for i in range(n_cables)]].to_numpy()[idx]
    desired = log[["x_d", "y_d", "z_d"]].to_numpy()[idx]
    ff = np.zeros_like(desired)
    ff[:-1] = np.diff(desired, axis=0) * rate
    est = log[["x_hat", "y_hat", "z_hat"]].to_numpy()[idx]
    return lengths, desired, ff, est


def time_ticks(robot, params, predict: Callable[[FloatArray], FloatArray], lengths: FloatArray,
               desired: FloatArray, ff: FloatArray, est: FloatArray) -> dict[str, FloatArray]:
    """Per-call times (us) of the FK model (``predict``), of the PD step alone (on the logged
    estimates) and of a whole tick (FK, then PD on its position), for a fresh
    :class:`~cablefk.control.loop.PDController` of ``robot`` and ``params``."""
    controller = PDController(robot, params)
    controller.reset(lengths[0])
    fk_us = per_call_us(predict, [(x,) for x in lengths])
    pd_us = per_call_us(controller.step, list(zip(desired, ff, est, strict=True)))
    controller.reset(lengths[0])

    def tick(lengths, p_d, v_ff):
        return controller.step(p_d, v_ff, predict(lengths)[:3])

    tick_us = per_call_us(tick, list(zip(lengths, desired, ff, strict=True)))
    return {"fk": fk_us, "pd": pd_us, "tick": tick_us}


def timing_table(times: dict[str, FloatArray], realtime: float, wall: float) -> pd.DataFrame:
    """The table's rows (measure, value, unit) from :func:`time_ticks`'s ``times`` and the
    closed loop's simulated-over-wall ratio and wall time (s). The goals are judged in
    reports/performance.csv (workflow/data/performance_goals.yaml)."""
    def row(measure, value, unit):
        return {"measure": measure, "value": float(value), "unit": unit}

    tick_us = times["tick"]
    return pd.DataFrame([
        row("control tick: FK + PD + Jacobian + integration (median)", float(np.median(tick_us)),
            "us"),
        row("control tick, 99th percentile", np.percentile(tick_us, 99), "us"),
        row("FK model predict, one sample (median)", np.median(times["fk"]), "us"),
        row("PD + Jacobian + integration (median)", np.median(times["pd"]), "us"),
        row("closed loop with FK feedback on the MuJoCo plant: simulated / wall time", realtime,
            "x real time"),
        row("closed loop: wall time of the run", wall, "s"),
    ])


def timing_notes(ticks: int, label: str, features: str, neurons: int, simulated: float,
                 settle_time: float, rate: float) -> str:
    """The table's note: what was timed, on which model (``neurons`` in all), and how the
    closed-loop row (``simulated`` s, ``settle_time`` s of settling, ``rate`` Hz) was run."""
    notes = f"""
    {ticks} ticks timed one by one (time.perf_counter_ns) on the lengths, desired points and
    estimates of results/tracking_closed_loop_fk.parquet, without the plant; FK model
    `{label}` ({features} inputs, {neurons} neurons in all).
    The closed-loop row reruns the closed_loop_fk case ({simulated:.1f} s simulated, including
    {settle_time:g} s of settling, at {rate:g} Hz with the MuJoCo step of the sim
    config) and divides simulated by wall time. 2 shared cores: timings are noisy.
    """
    return " ".join(notes.split())
