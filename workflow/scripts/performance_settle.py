"""Rule performance_settle: ms per sample of three ways to the rest pose, on the same samples.

(a) MuJoCo settling with continuation along the sweep, (b) MuJoCo settling of every sample
from rest, (c) a single-start SLSQP solve of eq. 5 (cablefk.physics.statics.lowest_equilibrium,
starts=1). The samples are consecutive commanded points from the middle of the middle
layer. Timings interleave the methods over a few repeats and report the median, so the
ratio (c)/(a) is measured side by side in one run.
"""

import time

import numpy as np
import pandas as pd

from cablefk import files
from cablefk.data import sweeps
from cablefk.model.robot import Robot, rotation
from cablefk.physics import sim, statics

REPEATS = 3


def samples(robot, sweep_params, count):
    """Lengths ``(count, n)`` of consecutive commanded points mid-way along the middle layer."""
    lengths, _, _ = sweeps.sweep_lengths(robot, sweep_params, [sweep_params.n_sweeps // 2])
    start = max(0, (len(lengths) - count) // 2)
    return lengths[start:start + count]


def run_mujoco(settler, lengths, continuation):
    t0 = time.perf_counter()
    res = settler.settle_many(lengths, continuation=continuation)
    return time.perf_counter() - t0, res


def run_slsqp(robot, lengths, params):
    t0 = time.perf_counter()
    res = [statics.lowest_equilibrium(robot, L, starts=1, seed=k, params=params)
           for k, L in enumerate(lengths)]
    return time.perf_counter() - t0, res


def differences(robot, ref, poses, neutral):
    """Max COM distance (mm) and rotation angle (deg, strict minima only) between pose sets."""
    pos = np.linalg.norm(poses[:, :3] - ref[:, :3], axis=1) * 1e3
    rel = np.swapaxes(rotation(ref[:, 3:]), 1, 2) @ rotation(poses[:, 3:])
    ang = np.degrees(np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1)))
    ang = np.where(neutral, 0.0, ang)
    return np.nanmax(pos), np.nanmax(ang), int(np.sum((pos > 0.05) | (ang > 0.05)))


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    params = sim.SimParams.from_config(sm.params.sim)
    lengths = samples(robot, sweeps.SweepParams.from_config(sm.params.sweeps),
                      int(sm.params.samples))
    m = len(lengths)
    settler = sim.Settler(robot, params)  # compiled (and its speedup chosen) before timing
    settler.settle_many(lengths[:3])
    stat_params = statics.StaticsParams.from_config(sm.params.statics)
    times = {"a": [], "b": [], "c": []}
    for _ in range(REPEATS):
        ta, res_a = run_mujoco(settler, lengths, True)
        tb, res_b = run_mujoco(settler, lengths, False)
        tc, res_c = run_slsqp(robot, lengths, stat_params)
        for key, value in zip("abc", (ta, tb, tc), strict=True):
            times[key].append(value)
    pose_c = np.array([r.pose for r in res_c])
    ok_c = np.array([r.status == statics.OPTIMAL for r in res_c])
    ms = {k: 1e3 * float(np.median(v)) / m for k, v in times.items()}
    neutral = np.asarray(res_a.neutral)
    rows = []
    for key, name, conv, poses, steps in (
            ("a", "MuJoCo settle, continuation along the sweep", res_a.converged, res_a.pose,
             res_a.steps),
            ("b", "MuJoCo settle from rest (zero-angle lowest point)", res_b.converged,
             res_b.pose, res_b.steps),
            ("c", "single-start SLSQP of eq. 5 (statics.lowest_equilibrium)", ok_c, pose_c,
             None)):
        dpos, dang, count = differences(robot, res_a.pose, poses, neutral)
        rows.append({"method": f"({key}) {name}", "samples": m, "converged": int(np.sum(conv)),
                     "ms_per_sample": ms[key],
                     "mean_steps": float(np.mean(steps)) if steps is not None else np.nan,
                     "max_position_diff_vs_a_mm": dpos, "max_angle_diff_vs_a_deg": dang,
                     "samples_differing_vs_a": count, "ratio_c_over_this": ms["c"] / ms[key]})
    table = pd.DataFrame(rows)
    notes = f"""
Headline: (c)/(a) = {ms['c'] / ms['a']:.1f}, settling with continuation is that many times
faster per sample than one single-start SLSQP solve of eq. 5, measured side by side in this
run (median of {REPEATS} interleaved repeats, one core; timings are noisy on a shared
machine, the ratio less so). Samples: {m} consecutive commanded points from the middle of
the middle layer. Differences are against (a): COM distance, and rotation angle for strict
minima ({int(neutral.sum())} neutral samples, whose angles are not set by the lengths, are
compared by position only); "differing" counts samples beyond 0.05 mm or 0.05 deg. MuJoCo
settling: fictitious-mass relaxation (speedup {settler.speedup:.0f}), then Newton refinement
to the KKT point of eq. 5 (see cablefk.physics.sim).
"""
    files.write_table(table, sm.output.csv, title="Settling performance", notes=notes,
                   md_path=sm.output.md)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
