"""Three ways to the rest pose timed side by side (reports/performance_settle.md).

(a) MuJoCo settling with continuation along the sweep, (b) MuJoCo settling of every sample
from rest, (c) a single-start SLSQP solve of eq. 5 (:func:`cablefk.physics.statics.
lowest_equilibrium`, ``starts=1``). The samples are consecutive commanded points from the
middle of the middle layer. Timings interleave the methods over a few repeats and report the
median, so the ratio (c)/(a) is measured side by side in one run. Units: s inside, ms, mm
and deg in the table (named in each column).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from cablefk.data import sweeps
from cablefk.model.robot import Robot, rotation, rotation_angle
from cablefk.physics import sim, statics

FloatArray = NDArray[np.float64]

#: Interleaved repeats of the three methods; the table reports the median.
REPEATS = 3
#: A pose differs from (a) beyond this COM distance (mm) or rotation angle (deg).
DIFFER_MM_DEG = 0.05


def samples(robot: Robot, sweep_params: sweeps.SweepParams, count: int) -> FloatArray:
    """Lengths ``(count, n)`` of consecutive commanded points mid-way along the middle layer."""
    lengths, _, _ = sweeps.sweep_lengths(robot, sweep_params, [sweep_params.n_sweeps // 2])
    start = max(0, (len(lengths) - count) // 2)
    return lengths[start:start + count]


def differences(ref: FloatArray, poses: FloatArray,
                neutral: np.ndarray) -> tuple[float, float, int]:
    """Max COM distance (mm) and rotation angle (deg, strict minima only) between pose sets.

    ``ref`` and ``poses`` are ``(m, 6)``; ``neutral`` ``(m,)`` marks samples compared by
    position only. Also returns how many samples differ beyond :data:`DIFFER_MM_DEG`.
    """
    pos = np.linalg.norm(poses[:, :3] - ref[:, :3], axis=1) * 1e3
    rel = np.swapaxes(rotation(ref[:, 3:]), 1, 2) @ rotation(poses[:, 3:])
    ang = np.degrees(rotation_angle(rel))
    ang = np.where(neutral, 0.0, ang)
    differ = (pos > DIFFER_MM_DEG) | (ang > DIFFER_MM_DEG)
    return np.nanmax(pos), np.nanmax(ang), int(np.sum(differ))


def _timed(fn: Any) -> tuple[float, Any]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def time_methods(robot: Robot, settler: sim.Settler, params: statics.StaticsParams,
                 lengths: FloatArray, repeats: int = REPEATS) -> tuple[dict[str, float], dict]:
    """ms per sample of (a), (b), (c) (median over ``repeats``) and the last results of each."""
    times: dict[str, list[float]] = {"a": [], "b": [], "c": []}
    runs = {"a": lambda: settler.settle_many(lengths, continuation=True),
            "b": lambda: settler.settle_many(lengths, continuation=False),
            "c": lambda: [statics.lowest_equilibrium(robot, L, starts=1, seed=k, params=params)
                          for k, L in enumerate(lengths)]}
    results: dict[str, Any] = {}
    for _ in range(repeats):
        for key, run in runs.items():
            seconds, results[key] = _timed(run)
            times[key].append(seconds)
    ms = {k: 1e3 * float(np.median(v)) / len(lengths) for k, v in times.items()}
    return ms, results


def settle_table(ms: dict[str, float], results: dict) -> pd.DataFrame:
    """One row per method: converged count, ms per sample, steps, differences against (a)."""
    res_a, res_b, res_c = results["a"], results["b"], results["c"]
    pose_c = np.array([r.pose for r in res_c])
    ok_c = np.array([r.status == statics.OPTIMAL for r in res_c])
    neutral = np.asarray(res_a.neutral)
    rows = []
    for key, name, conv, poses, steps in (
            ("a", "MuJoCo settle, continuation along the sweep", res_a.converged, res_a.pose,
             res_a.steps),
            ("b", "MuJoCo settle from rest (zero-angle lowest point)", res_b.converged,
             res_b.pose, res_b.steps),
            ("c", "single-start SLSQP of eq. 5 (statics.lowest_equilibrium)", ok_c, pose_c,
             None)):
        dpos, dang, count = differences(res_a.pose, poses, neutral)
        rows.append({"method": f"({key}) {name}", "samples": len(poses),
                     "converged": int(np.sum(conv)), "ms_per_sample": ms[key],
                     "mean_steps": float(np.mean(steps)) if steps is not None else np.nan,
                     "max_position_diff_vs_a_mm": dpos, "max_angle_diff_vs_a_deg": dang,
                     "samples_differing_vs_a": count, "ratio_c_over_this": ms["c"] / ms[key]})
    return pd.DataFrame(rows)


def settle_notes(ms: dict[str, float], m: int, n_neutral: int, speedup: float,
                 repeats: int = REPEATS) -> str:
    """The notes under the table: the headline ratio (c)/(a) and how it was measured."""
    return f"""
Headline: (c)/(a) = {ms['c'] / ms['a']:.1f}, settling with continuation is that many times
faster per sample than one single-start SLSQP solve of eq. 5, measured side by side in this
run (median of {repeats} interleaved repeats, one core; timings are noisy on a shared
machine, the ratio less so). Samples: {m} consecutive commanded points from the middle of
the middle layer. Differences are against (a): COM distance, and rotation angle for strict
minima ({n_neutral} neutral samples, whose angles are not set by the lengths, are
compared by position only); "differing" counts samples beyond 0.05 mm or 0.05 deg. MuJoCo
settling: fictitious-mass relaxation (speedup {speedup:.0f}), then Newton refinement
to the KKT point of eq. 5 (see cablefk.physics.sim).
"""
