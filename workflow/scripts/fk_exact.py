"""Rule fk_exact: the exact FK (FKModel.solve) against eq. 5 multi-start, per domain, timed.

Domains (cablefk.data.offmanifold.DOMAINS): IK lengths of commanded test positions on the
zero-angle manifold, 2 / 5 / 10 mm of Gaussian noise per cable off it, tilted commands, and
lengths too short for any pose. The speed numbers are measured in this run, side by side.
"""

import time

import numpy as np
import pandas as pd

from cablefk import streams
from cablefk.data.dataset import row_mask
from cablefk.data.offmanifold import DOMAINS, domain_lengths
from cablefk.files import rule_log, write_parquet, write_table
from cablefk.learn.fk import FKModel
from cablefk.physics import exact
from cablefk.physics.statics import StaticsParams
from cablefk.report import exact_fk

COMMANDED = ["commanded_x", "commanded_y", "commanded_z"]
BATCH_ROWS = 2000  # rows of the timed batched call (the cases repeated)


def main(sm) -> None:
    model = FKModel.load(sm.input.model)
    robot = model.robot
    frame = pd.read_parquet(sm.input.dataset)
    commanded = frame.loc[row_mask(frame, "test"), COMMANDED].to_numpy(dtype=float)
    rng = streams.rng(sm.params.seed, "fk_exact_cases")
    roots = streams.seed_sequence(sm.params.seed, "fk_exact_reference").spawn(len(DOMAINS))
    count = min(int(sm.params.exact_fk["cases_per_domain"]), len(commanded))
    params = StaticsParams.from_config(sm.params.statics)
    parts, eq5_s, all_L = [], [], []
    for k, (name, *_) in enumerate(DOMAINS):
        L = domain_lengths(robot, commanded[rng.choice(len(commanded), count, replace=False)],
                           name, rng)
        ref, ref_status, ref_s, ref_unique = exact_fk.reference_equilibria(
            robot, L, params, roots[k], workers=int(sm.threads))
        eq5_s.append(ref_s[ref_status != "infeasible"])
        seconds = []
        for row in L:  # one query at a time, as a controller asks
            t0 = time.perf_counter()
            model.solve(row)
            seconds.append(time.perf_counter() - t0)
        sol = model.solve(L)
        parts.append(exact_fk.case_frame(name, ref, ref_status, sol.estimate, sol.pose,
                                         sol.status, seconds, ref_unique))
        all_L.append(L)
    cases = pd.concat(parts, ignore_index=True)
    batch = np.vstack(all_L)[np.arange(BATCH_ROWS) % (count * len(DOMAINS))]
    t0 = time.perf_counter()
    threads = min(2, int(sm.threads))  # the goal's two threads (the rule may hold more)
    model.solve(batch, threads=threads)
    batch_per_s = len(batch) / (time.perf_counter() - t0)
    perf = exact_fk.performance_row(cases["seconds"], np.concatenate(eq5_s), batch_per_s,
                                    exact.BACKEND, threads)
    table = pd.DataFrame([exact_fk.domain_row(g) for _, g in cases.groupby("domain", sort=False)]
                         + [exact_fk.overall_row(cases)])
    # The per-domain one-query time is a timing: it goes to the performance table, so that
    # reports/fk_exact.csv holds no timing and is byte-stable between machines.
    per_domain = [{"method": f"exact FK (FKModel.solve), domain {d}", "backend": exact.BACKEND,
                   "single_query_us": us} for d, us in zip(table["domain"], table["median_us"],
                                                           strict=True)]
    table = table.drop(columns="median_us")
    # Wall times stay out of results/: two runs of one config give the same bytes there.
    write_parquet(cases.drop(columns="seconds"), sm.output.cases)
    notes = f"""
    {count} cases per domain from commanded test positions (seeded), solved by the controller's
    FK model `{model.label}` (results/fk_model.json): `learned` is FKModel.predict, `exact`
    FKModel.solve (cablefk.physics.exact: the estimate refined by damped Newton on the KKT
    conditions of eq. 5 from the estimate and the settler's level start, and from four tilted
    starts where those two disagree; the lowest strict minimum kept). Reference: eq. 5
    multi-start SLSQP ({params.starts} starts, cablefk.physics.statics.lowest_equilibrium).
    Shares in % of the domain; `agree_1um_pct`: exact or neutral answers within 1 um of the
    reference, in % of the cases the reference solved; `wrong_over_0p1mm`: answers marked exact or
    neutral more than 0.1 mm from the reference (or where it found none). Errors over the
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
    write_table(table, sm.output.csv, title="Exact FK against eq. 5 multi-start", notes=notes,
                md_path=sm.output.md)
    write_table(pd.DataFrame([perf, *per_domain]), sm.output.perf, title="Exact FK timing",
                notes=f"""
    Measured in one run: `single_query_us` median one-query FKModel.solve over every case above
    (every status; per domain in the rows below); `eq5_query_us` median eq. 5 multi-start time
    of the same feasible cases; `batch_per_s` one batched solve of {BATCH_ROWS} rows on
    `batch_threads` threads.""",
                md_path=sm.output.perf_md)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
