"""Per-query time of every FK method on the same dataset samples (the paper's claim that
optimisation is too slow online). Timings from one run, side by side; the machine is shared,
so read the ratios, not the absolute numbers."""

import time

import numpy as np
import pandas as pd

from cablefk import files, streams
from cablefk.data import dataset
from cablefk.learn.fk import FKModel
from cablefk.model.robot import Robot, rotation
from cablefk.physics import sim, statics


def timed(fn, items) -> tuple[np.ndarray, list]:
    """Call ``fn`` on each item; per-call wall times (s) and results."""
    times, out = [], []
    for item in items:
        t0 = time.perf_counter()
        out.append(fn(item))
        times.append(time.perf_counter() - t0)
    return np.array(times), out


def row(key, method, times, positions, poses, truth, note) -> dict:
    """One table row: per-query times (s) and errors against the dataset rest poses.

    Queries that returned no pose (NaN) are counted in ``failed`` and left out of the errors.
    """
    per_query = np.asarray(times, dtype=float)
    err = 1e3 * np.linalg.norm(np.asarray(positions) - truth[:, :3], axis=1)
    ok = np.isfinite(err)
    ang = np.full(len(truth), np.nan)
    if poses is not None:
        p = np.asarray(poses, dtype=float)
        rel = np.swapaxes(rotation(truth[ok, 3:]), 1, 2) @ rotation(p[ok, 3:])
        cos = np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1)
        ang[ok] = np.degrees(np.arccos(cos))

    def stat(fn, values):
        return float(fn(values[ok])) if ok.any() and np.isfinite(values[ok]).any() else np.nan

    return {"id": key, "method": method, "queries": len(truth), "failed": int((~ok).sum()),
            "median_ms": 1e3 * float(np.median(per_query)),
            "mean_ms": 1e3 * float(per_query.mean()),
            "position_error_median_mm": stat(np.median, err),
            "position_error_max_mm": stat(np.max, err),
            "rotation_error_median_deg": stat(np.median, ang),
            "rotation_error_max_deg": stat(np.max, ang), "note": note}


def batched(fn, reps: int, m: int) -> tuple[np.ndarray, object]:
    """Amortised per-sample time (s) of ``fn()`` over ``reps`` calls on ``m`` samples."""
    fn()  # warm up (compiles the cvxpy problem)
    t0 = time.perf_counter()
    for _ in range(reps):
        out = fn()
    return np.full(m, (time.perf_counter() - t0) / (reps * m)), out


def optimisation_rows(robot, params, L, truth) -> list[dict]:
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


def socp_rows(robot, params, L, truth, reps) -> list[dict]:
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


def model_rows(robot, sim_config, fk_path, L, truth, reps) -> list[dict]:
    settler = sim.Settler(robot, sim.SimParams.from_config(sim_config))
    settler.settle(L[0])
    t, res = timed(settler.settle, L)
    rows = [row("mujoco_settle", "MuJoCo settling from the default start", t,
                [r.pose[:3] for r in res], [r.pose for r in res], truth,
                "the data generator; full pose")]
    model = FKModel.load(fk_path)
    model.predict(L[0])
    t, res = timed(model.predict, L)
    rows.append(row("lolimot_single", "LoLiMoT FK model, one sample per call", t,
                    [p[:3] for p in res], res, truth, "the paper's online method; full pose"))
    t, pred = batched(lambda: model.predict(L), reps, len(L))
    rows.append(row("lolimot_batched", "LoLiMoT FK model, batched", t, pred[:, :3], pred,
                    truth, "per sample"))
    return rows


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    params = statics.StaticsParams.from_config(sm.params.statics)
    cfg = sm.params.benchmarks
    frame = pd.read_parquet(sm.input.dataset)
    mask = dataset.kept_mask(frame, sm.params.angle_limit_deg)
    if "split" in frame and (mask & (frame["split"] == "test").to_numpy()).any():
        mask &= (frame["split"] == "test").to_numpy()
    rows = np.flatnonzero(mask)
    rng = streams.rng(sm.params.seed, "fk_methods")
    rows = np.sort(rng.choice(rows, size=min(int(cfg["fk_methods_samples"]), len(rows)),
                              replace=False))
    L = frame[dataset.length_columns(robot.n_cables)].to_numpy(float)[rows]
    truth = frame[list(dataset.POSE_COLUMNS)].to_numpy(float)[rows]
    reps = int(cfg["batch_repeats"])
    out = (optimisation_rows(robot, params, L, truth)
           + socp_rows(robot, params, L, truth, reps)
           + model_rows(robot, sm.params.sim, sm.input.fk_model, L, truth, reps))
    m = len(rows)
    table = pd.DataFrame(out)
    ms = table.set_index("id")["mean_ms"]
    base, lolimot = ms["eq5_multistart"], ms["lolimot_single"]
    table.insert(6, "eq5_multistart_speedup", base / table["mean_ms"])
    cycle = 1e3 / float(sm.params.control_rate)  # ms per control period
    if base > cycle and lolimot < cycle:
        verdict = ("multi-start eq. 5 does not fit in it and the network does, as the paper "
                   "claims")
    elif base <= cycle:
        verdict = "multi-start eq. 5 fits in it here, against the paper's claim"
    else:
        verdict = "neither multi-start eq. 5 nor the network fits in it here"
    notes = (
        f"{m} kept test samples of the dataset (seeded), timed one after another in one run "
        f"(1 thread; the machine is shared, so the ratios are the result). Errors are against "
        f"the dataset's MuJoCo rest pose; a large largest rotation error of an exact method "
        f"comes from a sample whose rest orientation is not unique (see reports/uniqueness.md)."
        f"\n\n"
        f"Optimisation (eq. 5, {params.starts} starts) takes {base:.3g} ms per query, at most "
        f"{1e3 / base:.3g} Hz; one start takes {ms['eq5_single']:.3g} ms. The LoLiMoT "
        f"model answers one query in {lolimot:.3g} ms, {base / lolimot:.3g} times faster than "
        f"multi-start eq. 5 and {ms['mujoco_settle'] / lolimot:.3g} times faster than "
        f"settling MuJoCo. Against the control period of {cycle:.3g} ms (control.rate "
        f"{sm.params.control_rate:g} Hz): {verdict}. The fixed-"
        f"orientation SOCP is fast but needs the orientation, which the FK problem does not give.")
    files.write_table(table, sm.output.csv, md_path=sm.output.md,
                   title="Per-query time of the FK methods", notes=notes)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
