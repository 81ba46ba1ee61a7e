"""Per-query time of every FK method on the same samples: the rows and the verdict.

The paper claims optimisation is too slow online; reports/performance_fk_methods.md times
each method one query after another in one run and words the comparison with the control
period. Times are wall-clock and the machine may be shared: the ratios are the result.
Units: s inside, ms and mm and deg in the table (named in each column).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from cablefk.learn.fk import FKModel
from cablefk.model.robot import Robot, rotation, rotation_angle
from cablefk.physics import sim, statics

FloatArray = NDArray[np.float64]


def timed(fn: Callable[[Any], Any], items: Iterable[Any]) -> tuple[FloatArray, list[Any]]:
    """Call ``fn`` on each item; per-call wall times (s) and results."""
    times, out = [], []
    for item in items:
        t0 = time.perf_counter()
        out.append(fn(item))
        times.append(time.perf_counter() - t0)
    return np.array(times), out


def row(key: str, method: str, times: ArrayLike, positions: ArrayLike, poses: ArrayLike | None,
        truth: FloatArray, note: str) -> dict[str, Any]:
    """One table row: per-query times (s) and errors against the dataset rest poses.

    ``positions`` ``(m, 3)`` m, ``poses`` ``(m, 6)`` (m, rad; None for position-only
    methods) and ``truth`` ``(m, 6)``: one row per query.

    Queries that returned no pose (NaN) are counted in ``failed`` and left out of the errors.
    """
    per_query = np.asarray(times, dtype=float)
    err = 1e3 * np.linalg.norm(np.asarray(positions) - truth[:, :3], axis=1)
    ok = np.isfinite(err)
    ang = np.full(len(truth), np.nan)
    if poses is not None:
        p = np.asarray(poses, dtype=float)
        rel = np.swapaxes(rotation(truth[ok, 3:]), 1, 2) @ rotation(p[ok, 3:])
        ang[ok] = np.degrees(rotation_angle(rel))

    def stat(fn, values):
        return float(fn(values[ok])) if ok.any() and np.isfinite(values[ok]).any() else np.nan

    return {"id": key, "method": method, "queries": len(truth), "failed": int((~ok).sum()),
            "median_ms": 1e3 * float(np.median(per_query)),
            "mean_ms": 1e3 * float(per_query.mean()),
            "position_error_median_mm": stat(np.median, err),
            "position_error_max_mm": stat(np.max, err),
            "rotation_error_median_deg": stat(np.median, ang),
            "rotation_error_max_deg": stat(np.max, ang), "note": note}


def batched(fn: Callable[[], Any], reps: int, m: int) -> tuple[FloatArray, Any]:
    """Amortised per-sample time (s) of ``fn()`` over ``reps`` calls on ``m`` samples."""
    fn()  # warm up (compiles the cvxpy problem)
    t0 = time.perf_counter()
    for _ in range(reps):
        out = fn()
    return np.full(m, (time.perf_counter() - t0) / (reps * m)), out


def optimisation_rows(robot: Robot, params: statics.StaticsParams, L: FloatArray,
                      truth: FloatArray) -> list[dict[str, Any]]:
    """Rows of eq. 5 by SLSQP, multi-start and single-start, on lengths ``L`` ``(m, n)``."""
    t, res = timed(lambda x: statics.lowest_equilibrium(robot, x[1], seed=int(x[0]),
                                                       params=params), enumerate(L))
    multi = row("eq5_multistart", f"eq. 5 multi-start SLSQP ({params.starts} starts)", t,
                [r.pose[:3] for r in res], [r.pose for r in res], truth,
                "the paper's optimisation route; full pose")
    t, res = timed(lambda x: statics.lowest_equilibrium(robot, x, starts=1, params=params), L)
    single = row("eq5_single", "eq. 5 single-start SLSQP (level start)", t,
                 [r.pose[:3] for r in res], [r.pose for r in res], truth,
                 "may stop at a non-lowest minimum; full pose")
    return [multi, single]


def socp_rows(robot: Robot, params: statics.StaticsParams, L: FloatArray, truth: FloatArray,
              reps: int) -> list[dict[str, Any]]:
    """Rows of the fixed-orientation SOCP (cvxpy one by one and stacked, Clarabel direct)."""
    rot = rotation(truth[:, 3:])
    note = "needs the orientation (here MuJoCo's): a check, not an FK method"
    one = statics.FixedOrientationSOCP(robot, params, batch_size=1)
    one.solve(L[0], rot[0])  # compile outside the timing
    t, res = timed(lambda k: one.solve(L[k], rot[k]), range(len(L)))
    rows = [row("socp_cvxpy", "SOCP fixed orientation, cvxpy, one per call", t,
                [r.position for r in res], None, truth, note)]
    stacked = statics.FixedOrientationSOCP(robot, params)
    t, res_b = batched(lambda: stacked.solve_many(L, rot), reps, len(L))
    rows.append(row("socp_cvxpy_batched",
                    f"SOCP fixed orientation, cvxpy, {params.batch_size} stacked per problem",
                    t, res_b.position, None, truth, "the validation path; per sample"))
    direct = statics.ClarabelSOCP(robot, params)
    direct.solve(L[0], rot[0])
    t, res = timed(lambda k: direct.solve(L[k], rot[k]), range(len(L)))
    rows.append(row("socp_clarabel", "SOCP fixed orientation, Clarabel direct", t,
                    [r.position for r in res], None, truth,
                    "same program without cvxpy (b-vector update)"))
    t, res = timed(lambda k: direct.solve(L[k], rot[k], tensions=False), range(len(L)))
    rows.append(row("socp_clarabel_position", "SOCP fixed orientation, Clarabel direct, "
                    "position only", t, [r.position for r in res], None, truth,
                    "without the moment-balanced tensions (the duals only)"))
    return rows


def model_rows(robot: Robot, sim_params: sim.SimParams, model: FKModel, L: FloatArray,
               truth: FloatArray, reps: int) -> list[dict[str, Any]]:
    """Rows of MuJoCo settling and of the LoLiMoT FK ``model`` (one per call, batched)."""
    settler = sim.Settler(robot, sim_params)
    settler.settle(L[0])
    t, res = timed(settler.settle, L)
    rows = [row("mujoco_settle", "MuJoCo settling from the default start", t,
                [r.pose[:3] for r in res], [r.pose for r in res], truth,
                "the data generator; full pose")]
    model.predict(L[0])
    t, res = timed(model.predict, L)
    rows.append(row("lolimot_single", "LoLiMoT FK model, one sample per call", t,
                    [p[:3] for p in res], res, truth, "the paper's online method; full pose"))
    t, pred = batched(lambda: model.predict(L), reps, len(L))
    rows.append(row("lolimot_batched", "LoLiMoT FK model, batched", t, pred[:, :3], pred,
                    truth, "per sample"))
    return rows


def method_table(rows: list[dict[str, Any]]) -> pd.DataFrame:
    """The rows as a table with the speed-up over multi-start eq. 5 beside each mean time."""
    table = pd.DataFrame(rows)
    base = table.set_index("id")["mean_ms"]["eq5_multistart"]
    table.insert(6, "eq5_multistart_speedup", base / table["mean_ms"])
    return table


def control_verdict(eq5_ms: float, lolimot_ms: float, cycle_ms: float) -> str:
    """Whether multi-start eq. 5 and the network fit in one control period (all in ms)."""
    if eq5_ms > cycle_ms and lolimot_ms < cycle_ms:
        return ("multi-start eq. 5 does not fit in it and the network does, as the paper "
                "claims")
    if eq5_ms <= cycle_ms:
        return "multi-start eq. 5 fits in it here, against the paper's claim"
    return "neither multi-start eq. 5 nor the network fits in it here"


def method_notes(table: pd.DataFrame, starts: int, control_rate: float) -> str:
    """The notes under the table: what was timed and the verdict against the control period.

    Args:
        table: from :func:`method_table` (ids ``eq5_multistart``, ``eq5_single``,
            ``mujoco_settle``, ``lolimot_single`` must be present).
        starts: starts of multi-start eq. 5.
        control_rate: control loop rate, Hz.
    """
    ms = table.set_index("id")["mean_ms"]
    base, lolimot = ms["eq5_multistart"], ms["lolimot_single"]
    cycle = 1e3 / float(control_rate)  # ms per control period
    m = int(table["queries"].iloc[0])
    return (
        f"{m} kept test samples of the dataset (seeded), timed one after another in one run "
        f"(1 thread; the machine is shared, so the ratios are the result). Errors are against "
        f"the dataset's MuJoCo rest pose; a large largest rotation error of an exact method "
        f"comes from a sample whose rest orientation is not unique (see reports/uniqueness.md)."
        f"\n\n"
        f"Optimisation (eq. 5, {starts} starts) takes {base:.3g} ms per query, at most "
        f"{1e3 / base:.3g} Hz; one start takes {ms['eq5_single']:.3g} ms. The LoLiMoT "
        f"model answers one query in {lolimot:.3g} ms, {base / lolimot:.3g} times faster than "
        f"multi-start eq. 5 and {ms['mujoco_settle'] / lolimot:.3g} times faster than "
        f"settling MuJoCo. Against the control period of {cycle:.3g} ms (control.rate "
        f"{control_rate:g} Hz): {control_verdict(base, lolimot, cycle)}. The fixed-"
        f"orientation SOCP is fast but needs the orientation, which the FK problem does not give.")
