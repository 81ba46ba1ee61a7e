"""Rows of reports/fk_exact.csv and reports/performance_exact_fk.csv (the exact FK, issue 11).

Every case has a reference answer from the independent eq. 5 multi-start optimiser
(:func:`cablefk.physics.statics.lowest_equilibrium`), the learned estimate
(``FKModel.predict``) and the exact answer (``FKModel.solve``). Errors: position distance in
mm, angle as the rotation angle between the two orientations in deg.

Angles are compared only where the orientation is unique: not where the exact FK answers
``neutral`` (a family of minima of equal height: the EE can turn without raising its COM).
There the reference's angles are one arbitrary member of the family (which one depends on
floating-point noise: another CPU picks another), so an angle error against them measures
nothing. Positions stay compared: the COM of such a family is unique. The reference's own
tie flag (a second minimum within the height tolerance of its lowest) is recorded
(``reference_unique``) but not used: in a nearly flat valley its starts stop at points 0.1 mm
apart within 1e-7 m of height, so the flag flips with summation order (measured: one case of
600 between one and two BLAS threads) while the exact FK's classification, from the KKT
conditions, does not; where the exact FK says ``exact`` its angles agree with the reference's
(``exact_angle_deg``), which checks that classification.

The exact answer's errors are at the reference's noise (SLSQP, about 1e-5 mm and 1e-3 deg
between CPUs); the table writes them at a resolution above it
(cablefk.files.TABLE_RESOLUTION) rather than polishing the reference with the code under
test's own Newton steps, which would make the reference depend on it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from cablefk.model.robot import rotation
from cablefk.physics.exact import STATUSES

FloatArray = NDArray[np.float64]

#: An exact or neutral answer counts as right within this distance of the reference, m (1 um).
AGREE_TOL = 1e-6
#: An answer further than this from the reference is wrong, m (0.1 mm).
WRONG_TOL = 1e-4


def position_error(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """``(m,)`` distances (m) between the positions of ``(m, 6)`` poses."""
    return np.linalg.norm(np.asarray(a, float)[:, :3] - np.asarray(b, float)[:, :3], axis=1)


def angle_error(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """``(m,)`` rotation angles (rad) between the orientations of ``(m, 6)`` poses."""
    ra, rb = rotation(np.asarray(a, float)[:, 3:]), rotation(np.asarray(b, float)[:, 3:])
    cos = (np.trace(np.swapaxes(ra, 1, 2) @ rb, axis1=1, axis2=2) - 1) / 2
    return np.arccos(np.clip(cos, -1.0, 1.0))


def orientation_unique(status: ArrayLike) -> NDArray:
    """``(m,)`` bool: the orientation of the case's lowest equilibrium is unique, so angle
    errors against the reference mean something: the exact FK did not answer ``neutral``."""
    return np.asarray(status) != "neutral"


def case_frame(domain: str, reference: FloatArray, ref_status: ArrayLike, estimate: FloatArray,
               pose: FloatArray, status: ArrayLike, seconds: ArrayLike,
               ref_unique: ArrayLike | None = None,
               certified: ArrayLike | None = None) -> pd.DataFrame:
    """One row per case: statuses, errors of the estimate and of the exact answer, time.

    Args:
        domain: the domain's name; reference: ``(m, 6)`` eq. 5 multi-start poses (NaN where
            it found none); ref_status: ``(m,)`` its statuses; estimate, pose: ``(m, 6)``
            learned and exact poses; status: ``(m,)`` exact-FK statuses; seconds: ``(m,)``
            wall time of each one-query ``solve``, s; ref_unique: ``(m,)`` the reference's
            lowest minimum has no tie in height (``EquilibriumResult.unique_lowest``), kept
            as ``reference_unique`` for inspection, not used (see the module's notes);
            certified: ``(m,)`` the answer's height is proved the global lowest
            (``FKSolution.certified``), kept as ``certified``.

    Angle errors (learned and exact) are NaN where the orientation is not unique
    (:func:`orientation_unique`): the reference's angles are arbitrary there.
    """
    unique = orientation_unique(status)
    ang = np.degrees(angle_error(pose, reference))
    frame = pd.DataFrame({
        "domain": domain, "reference_status": np.asarray(ref_status, dtype=str),
        "status": np.asarray(status, dtype=str),
        "orientation_unique": unique,
        "learned_position_mm": 1e3 * position_error(estimate, reference),
        "learned_angle_deg": np.where(unique, np.degrees(angle_error(estimate, reference)),
                                      np.nan),
        "exact_position_mm": 1e3 * position_error(pose, reference),
        "exact_angle_deg": np.where(unique, ang, np.nan),
        "exact_abs_x_mm": 1e3 * np.abs(pose[:, 0] - reference[:, 0]),
        "exact_abs_y_mm": 1e3 * np.abs(pose[:, 1] - reference[:, 1]),
        "exact_abs_z_mm": 1e3 * np.abs(pose[:, 2] - reference[:, 2]),
        "seconds": np.asarray(seconds, dtype=float)})
    if ref_unique is not None:
        frame.insert(3, "reference_unique", np.asarray(ref_unique, dtype=bool))
    if certified is not None:
        frame.insert(4, "certified", np.asarray(certified, dtype=bool))
    return frame


def _stats(values: pd.Series, prefix: str) -> dict[str, float]:
    v = values.to_numpy(dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return {f"{prefix}_median": np.nan, f"{prefix}_p99": np.nan, f"{prefix}_max": np.nan}
    return {f"{prefix}_median": float(np.median(v)), f"{prefix}_p99": float(np.percentile(v, 99)),
            f"{prefix}_max": float(v.max())}


def domain_row(cases: pd.DataFrame) -> dict[str, Any]:
    """The summary row of one domain's :func:`case_frame` (shares in %, mm, deg, us)."""
    n = len(cases)
    solved = cases["status"].isin(["exact", "neutral"])
    ref_ok = cases["reference_status"] == "optimal"
    err = cases["exact_position_mm"] * 1e-3
    row: dict[str, Any] = {"domain": str(cases["domain"].iloc[0]), "n": n,
                           "reference_optimal_pct": 100 * float(ref_ok.mean())}
    for s in STATUSES:
        row[f"{s}_pct"] = 100 * float((cases["status"] == s).mean())
    row["agree_1um_pct"] = 100 * float((solved & ref_ok & (err <= AGREE_TOL)).sum()
                                       / max(int(ref_ok.sum()), 1))
    row["wrong_over_0p1mm"] = int((solved & ((err > WRONG_TOL) | ~ref_ok)).sum())
    if "certified" in cases:
        # Exact or neutral answers whose height is proved the global lowest (certify).
        row["certified_pct_of_answered"] = (100 * float(cases.loc[solved, "certified"].mean())
                                            if solved.any() else np.nan)
    row["infeasible_flagged_pct"] = 100 * float(
        (cases["status"][cases["reference_status"] == "infeasible"] == "infeasible").mean()
    ) if (cases["reference_status"] == "infeasible").any() else np.nan
    row.update(_stats(cases.loc[ref_ok, "learned_position_mm"], "learned_position_mm"))
    unique = cases["orientation_unique"].to_numpy(bool) if "orientation_unique" in cases \
        else np.ones(n, bool)
    row["n_angle_compared"] = int((ref_ok & unique).sum())
    row.update(_stats(cases.loc[ref_ok & unique, "learned_angle_deg"], "learned_angle_deg"))
    row.update(_stats(cases.loc[ref_ok & solved, "exact_position_mm"], "exact_position_mm"))
    row.update(_stats(cases.loc[ref_ok & solved, "exact_angle_deg"], "exact_angle_deg"))
    axes = cases.loc[ref_ok & solved, ["exact_abs_x_mm", "exact_abs_y_mm", "exact_abs_z_mm"]]
    row["exact_mae_xyz_mm"] = float(axes.to_numpy().mean()) if len(axes) else np.nan
    row["median_us"] = 1e6 * float(cases["seconds"].median())
    return row


def overall_row(cases: pd.DataFrame) -> dict[str, Any]:
    """:func:`domain_row` over every domain together (``domain = "all"``)."""
    return domain_row(cases.assign(domain="all"))


def performance_row(single_s: ArrayLike, eq5_s: ArrayLike, batch_per_s: float,
                    backend: str, batch_threads: int) -> Mapping[str, Any]:
    """The three speed numbers of the exact FK, measured side by side.

    Args:
        single_s: wall times (s) of one-query ``solve`` calls (every status);
        eq5_s: wall times (s) of eq. 5 multi-start solves of the same cases;
        batch_per_s: queries per second of one batched ``solve`` call;
        backend: ``"c"`` or ``"numpy"``; batch_threads: threads of the batched call.
    """
    single_us = 1e6 * float(np.median(single_s))
    eq5_us = 1e6 * float(np.median(eq5_s))
    return {"method": "exact FK (FKModel.solve)", "backend": backend,
            "single_query_us": single_us, "eq5_query_us": eq5_us,
            "speedup_vs_eq5": eq5_us / single_us, "batch_threads": int(batch_threads),
            "batch_per_s": float(batch_per_s)}


def _reference_one(robot, params, task) -> tuple[FloatArray, str, float, bool]:
    from cablefk.physics.statics import lowest_equilibrium

    lengths, seed = task
    res = lowest_equilibrium(robot, lengths, seed=seed, params=params)
    return res.pose, res.status, res.seconds, bool(res.unique_lowest)


def reference_equilibria(robot, lengths: ArrayLike, params, root: np.random.SeedSequence,
                         workers: int = 1) -> tuple[FloatArray, NDArray, FloatArray, NDArray]:
    """Eq. 5 multi-start of each of ``(m, n)`` lengths, on ``workers`` processes.

    Case ``k`` draws its random starts from ``root.spawn(m)[k]``, so the answer does not depend
    on ``workers``.

    Returns:
        ``(poses (m, 6), statuses (m,), seconds (m,), unique (m,))``: poses NaN where none was
        found; ``seconds`` is each solve's own wall time; ``unique``: no second minimum
        within the height tolerance of the lowest (``EquilibriumResult.unique_lowest``).
    """
    from concurrent.futures import ProcessPoolExecutor
    from functools import partial

    L = np.atleast_2d(np.asarray(lengths, dtype=float))
    tasks = list(zip(L, root.spawn(len(L)), strict=True))
    run = partial(_reference_one, robot, params)
    if workers > 1 and len(L) > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            out = list(pool.map(run, tasks, chunksize=max(1, len(L) // (4 * workers))))
    else:
        out = [run(t) for t in tasks]
    return (np.array([o[0] for o in out]).reshape(len(L), 6), np.array([o[1] for o in out]),
            np.array([o[2] for o in out]), np.array([o[3] for o in out], dtype=bool))


def solve_domains(model, commanded: FloatArray, rng: np.random.Generator,
                  roots: list, count: int, params, workers: int
                  ) -> tuple[pd.DataFrame, FloatArray, list[FloatArray]]:
    """Every domain's cases solved by ``model`` one query at a time (timed) and as a
    certified batch, beside the eq. 5 multi-start reference.

    Args:
        model: the FK model; commanded: ``(k, 3)`` commanded test positions, m; rng: draws
            the cases; roots: one seed sequence per domain (the reference's starts); count:
            cases per domain; params: eq. 5 settings; workers: processes of the reference.

    Returns:
        ``(cases, eq5_seconds, lengths)``: the :func:`case_frame` of every domain, the
        reference's wall times (s) of its feasible cases, and each domain's ``(count, n)``
        lengths.
    """
    import time

    from cablefk.data.offmanifold import DOMAINS, domain_lengths

    parts, eq5_s, all_L = [], [], []
    for k, (name, *_) in enumerate(DOMAINS):
        L = domain_lengths(model.robot, commanded[rng.choice(len(commanded), count,
                                                             replace=False)], name, rng)
        ref, ref_status, ref_s, ref_unique = reference_equilibria(
            model.robot, L, params, roots[k], workers=workers)
        eq5_s.append(ref_s[ref_status != "infeasible"])
        seconds = []
        for row in L:  # one query at a time, as a controller asks
            t0 = time.perf_counter()
            model.solve(row)
            seconds.append(time.perf_counter() - t0)
        sol = model.solve(L, certify=True)
        parts.append(case_frame(name, ref, ref_status, sol.estimate, sol.pose, sol.status,
                                seconds, ref_unique, sol.certified))
        all_L.append(L)
    return pd.concat(parts, ignore_index=True), np.concatenate(eq5_s), all_L


def notes(count: int, label: str, starts: int) -> str:
    """The notes of reports/fk_exact.md."""
    return f"""
    {count} cases per domain from commanded test positions (seeded), solved by the controller's
    FK model `{label}` (results/fk_model.json): `learned` is FKModel.predict, `exact`
    FKModel.solve (cablefk.physics.exact: the estimate refined by damped Newton on the KKT
    conditions of eq. 5 from the estimate and the settler's level start, and from four tilted
    starts where those two disagree; the lowest strict minimum kept). Reference: eq. 5
    multi-start SLSQP ({starts} starts, cablefk.physics.statics.lowest_equilibrium).
    Shares in % of the domain; `agree_1um_pct`: exact or neutral answers within 1 um of the
    reference, in % of the cases the reference solved; `wrong_over_0p1mm`: answers marked exact or
    neutral more than 0.1 mm from the reference (or where it found none);
    `certified_pct_of_answered`: exact or neutral answers whose height is proved the global
    lowest (FKModel.solve(..., certify=True), cablefk.physics.certify: within certify.tol_m of
    the relaxation's dual lower bound). Errors over the
    cases the reference solved (exact errors over the answered ones; a neutral answer's angles
    are not compared). Angles are compared only where the orientation is unique
    (`n_angle_compared` cases): not where the exact FK answers `neutral`, since there the EE
    can turn without raising its COM and the reference's angles are an arbitrary member of
    that family (which one depends on floating-point noise); the exact answer's angle errors
    elsewhere check that classification. The reference's own tie flag is not used: in nearly
    flat valleys it flips with summation order (cablefk.report.exact_fk).
    The reference (SLSQP) differs between CPUs by about
    1e-5 mm and 1e-3 deg: the exact answer's errors, which are that noise, are written in
    1 um and 0.01 deg steps, the learned estimate's in 10 um and 0.1 deg steps (0: below half a
    step; cablefk.files.TABLE_RESOLUTION); the reference is not polished by the exact FK's own
    Newton steps, so that it stays independent of the code under test. One-query solve times
    per domain: reports/performance_exact_fk.csv.
    """
