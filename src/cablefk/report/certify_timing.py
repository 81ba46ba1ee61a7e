"""Timing of the certified lowest equilibrium (rule performance_certify), side by side with
eq. 5 multi-start on the same lengths and with the control period.

Rows (:func:`timing_table`): one certified query at a time (the root-settled paper robot),
the same lengths as one batch through :func:`cablefk.physics.certify.Certifier.certify_many`,
eq. 5 multi-start (SLSQP) on a subset of them, and a top-heavy variant of the robot (every
attachment moved below the centre of mass), where the root relaxation is loose and branch
and bound closes the gap.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cablefk.model.robot import Robot
from cablefk.physics import statics
from cablefk.physics.certify import Certifier, CertifyParams, certify_batch

FloatArray = NDArray[np.float64]


def top_heavy(robot: Robot, drop: float) -> Robot:
    """The robot with every attachment moved ``drop`` m below the centre of mass."""
    if not drop > 0:
        raise ValueError(f"benchmarks.certify_top_heavy_drop_m: must be positive, got {drop}")
    b = np.array(robot.attachments, dtype=float)
    b[:, 2] -= drop
    return robot.replace(attachments=b)


def _row(row_id: str, method: str, seconds: FloatArray, period: float,
         certs: list | None = None, eq5_ms: float | None = None) -> dict[str, Any]:
    ms = np.asarray(seconds, dtype=float) * 1e3
    out = {"id": row_id, "method": method, "queries": int(ms.size),
           "median_ms": float(np.median(ms)), "p95_ms": float(np.percentile(ms, 95)),
           "p99_ms": float(np.percentile(ms, 99)),
           "queries_per_s": float(1e3 / np.mean(ms)),
           "control_periods": float(np.median(ms) / (period * 1e3))}
    out["eq5_over_this"] = (eq5_ms / out["median_ms"]) if eq5_ms else np.nan
    if certs is not None:
        solved = np.array([c.solved for c in certs])
        out["certified_pct"] = 100.0 * float(solved.mean())
        out["root_pct"] = 100.0 * float(np.mean([c.nodes == 1 for c in certs]))
        out["median_nodes"] = float(np.median([c.nodes for c in certs]))
    return out


def timing_table(robot: Robot, lengths: FloatArray, heavy_lengths: FloatArray,
                 heavy: Robot, params: CertifyParams, statics_params: statics.StaticsParams,
                 eq5_count: int, control_rate: float, workers: int = 1
                 ) -> list[dict[str, Any]]:
    """Rows of the certified-query timing (see the module doc).

    Args:
        robot: the configured robot; lengths: ``(m, n)`` its kept dataset lengths, m.
        heavy: the top-heavy variant; heavy_lengths: ``(k, n)`` its lengths, m.
        params: certifier settings; statics_params: eq. 5 multi-start settings.
        eq5_count: how many of ``lengths`` eq. 5 multi-start solves (it is ~100x slower).
        control_rate: control loop rate, Hz (the period the queries are compared with).
        workers: processes of the batch row (:func:`cablefk.physics.certify.certify_batch`).
    """
    period = 1.0 / float(control_rate)
    certifier = Certifier(robot, params)
    certifier.certify(lengths[0])  # build the solver outside the timing
    single, certs = [], []
    for row in lengths:
        t0 = time.perf_counter()
        certs.append(certifier.certify(row))
        single.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    batch = certify_batch(robot, lengths, params, workers=workers,
                          chunk=max(1, -(-len(lengths) // max(1, workers))))
    per_query = (time.perf_counter() - t0) / len(lengths)
    eq5 = []
    for k, row in enumerate(lengths[:max(1, int(eq5_count))]):
        t0 = time.perf_counter()
        statics.lowest_equilibrium(robot, row, seed=k, params=statics_params)
        eq5.append(time.perf_counter() - t0)
    eq5_ms = float(np.median(eq5)) * 1e3
    heavy_certifier = Certifier(heavy, params)
    heavy_certifier.certify(heavy_lengths[0])
    heavy_t, heavy_certs = [], []
    for row in heavy_lengths:
        t0 = time.perf_counter()
        heavy_certs.append(heavy_certifier.certify(row))
        heavy_t.append(time.perf_counter() - t0)
    return [
        _row("certify_single", "certified lowest equilibrium, one query per call", single,
             period, certs, eq5_ms),
        _row("certify_batch", f"certified lowest equilibrium, certify_batch on {workers} "
             "processes (wall time per query, process start included)",
             np.full(len(lengths), per_query), period, batch, eq5_ms),
        _row("eq5_multistart", f"eq. 5 multi-start SLSQP ({statics_params.starts} starts), "
             "not certified", eq5, period),
        _row("certify_top_heavy", "certified lowest, top-heavy variant (branch and bound)",
             heavy_t, period, heavy_certs, eq5_ms),
    ]


def notes(rows: list[dict[str, Any]], drop: float, control_rate: float) -> str:
    """The table's notes (what each row times)."""
    return "\n".join([
        f"control period {1e3 / control_rate:g} ms (control.rate {control_rate:g} Hz); "
        "control_periods = median_ms / period (< 1: fits inside one tick).",
        "eq5_over_this = eq. 5 multi-start median / this row's median, measured in this run.",
        f"top-heavy variant: the configured robot with every attachment {drop * 1e3:g} mm below "
        "the centre of mass (its lengths: IK of kept dataset poses); the root relaxation is "
        "loose there and branch and bound over unit quaternions closes the gap.",
        "Timings of this machine and run: compare ratios, not absolute numbers.",
    ])
