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
from cablefk.data.offmanifold import DOMAINS
from cablefk.files import rule_log, write_parquet, write_table
from cablefk.learn.fk import FKModel
from cablefk.physics import exact
from cablefk.physics.statics import StaticsParams
from cablefk.report import exact_fk

COMMANDED = ["commanded_x", "commanded_y", "commanded_z"]
BATCH_ROWS = 2000  # rows of the timed batched call (the cases repeated)


def main(sm) -> None:
    model = FKModel.load(sm.input.model)
    frame = pd.read_parquet(sm.input.dataset)
    commanded = frame.loc[row_mask(frame, "test"), COMMANDED].to_numpy(dtype=float)
    rng = streams.rng(sm.params.seed, "fk_exact_cases")
    roots = streams.seed_sequence(sm.params.seed, "fk_exact_reference").spawn(len(DOMAINS))
    count = min(int(sm.params.exact_fk["cases_per_domain"]), len(commanded))
    params = StaticsParams.from_config(sm.params.statics)
    cases, eq5_s, all_L = exact_fk.solve_domains(model, commanded, rng, roots, count, params,
                                                 int(sm.threads))
    batch = np.vstack(all_L)[np.arange(BATCH_ROWS) % (count * len(DOMAINS))]
    t0 = time.perf_counter()
    threads = min(2, int(sm.threads))  # the goal's two threads (the rule may hold more)
    model.solve(batch, threads=threads)
    batch_per_s = len(batch) / (time.perf_counter() - t0)
    perf = exact_fk.performance_row(cases["seconds"], eq5_s, batch_per_s,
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
    notes = exact_fk.notes(count, model.label, params.starts)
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
