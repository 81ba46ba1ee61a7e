"""Rule dataset_shard: settle the sweeps (whole layers) of one shard, written atomically with
its record (shard number, sweeps held, digest of the config sections it was made from)."""

import sys
import time

from cablefk import files
from cablefk.data import shards, sweeps
from cablefk.model.robot import Robot
from cablefk.physics import sim


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    sweep_params = sweeps.SweepParams.from_config(sm.params.sweeps)
    count, shard = int(sm.params.shards), int(sm.wildcards.shard)
    ids = shards.shard_sweeps(sweep_params.n_sweeps, count, shard)
    t0 = time.perf_counter()
    df = shards.settle_sweeps(robot, sweep_params, sim.SimParams.from_config(sm.params.sim), ids)
    seconds = time.perf_counter() - t0
    record = shards.ShardRecord(
        shard=shard, shards=count, sweeps=tuple(ids.tolist()),
        config_sha256=shards.config_digest(sm.params.robot, sm.params.sweeps, sm.params.sim))
    shards.write_shard(df, sm.output[0], record)
    sys.stderr.write(f"shard {sm.wildcards.shard}: sweeps {ids.tolist()}, {len(df)} samples, "
                     f"{int(df['converged'].sum())} converged, {seconds:.1f} s "
                     f"({1e3 * seconds / max(len(df), 1):.3f} ms per sample)\n")


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
