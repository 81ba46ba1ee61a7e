"""Rule dataset_shard: settle the sweeps (whole layers) of one shard, written atomically."""

import sys
import time

from cablefk.data import shards, sweeps
from cablefk.model.robot import Robot
from cablefk.physics import sim

sm = snakemake  # noqa: F821
robot = Robot.from_config(sm.params.robot)
sweep_params = sweeps.SweepParams.from_config(sm.params.sweeps)
ids = shards.shard_sweeps(sweep_params.n_sweeps, int(sm.params.shards), int(sm.wildcards.shard))
t0 = time.perf_counter()
df = shards.settle_sweeps(robot, sweep_params, sim.SimParams.from_config(sm.params.sim), ids)
seconds = time.perf_counter() - t0
shards.write_parquet(df, sm.output[0])
with open(sm.log[0], "w") as log:
    msg = (f"shard {sm.wildcards.shard}: sweeps {ids.tolist()}, {len(df)} samples, "
           f"{int(df['converged'].sum())} converged, {seconds:.1f} s "
           f"({1e3 * seconds / max(len(df), 1):.3f} ms per sample)\n")
    log.write(msg)
    sys.stderr.write(msg)
