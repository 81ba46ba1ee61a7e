"""Rule dataset_merge: shards -> results/dataset.parquet with the seeded train/test split.

Refuses shards that are not exactly the sweeps of this config, once each (a copied, stale or
foreign shard file), naming the file; stops a run whose samples rest far from where the sweeps
command them (dataset.check_reach, naming robot and sweeps).
"""

from cablefk import files
from cablefk.data import dataset, shards, sweeps


def main(sm) -> None:
    parts = [(path, *shards.read_shard(path)) for path in sm.input.shards]
    sweep_params = sweeps.SweepParams.from_config(sm.params.sweeps)
    shards.check_shards(
        parts, shards.config_digest(sm.params.robot, sm.params.sweeps, sm.params.sim),
        n_sweeps=sweep_params.n_sweeps,
        samples_per_sweep=sweep_params.n_samples // sweep_params.n_sweeps)
    params = shards.DatasetParams.from_config(sm.params.dataset)
    merged = shards.merge_shards([df for _, df, _ in parts])
    dataset.check_reach(merged, params.reach_far_m, params.reach_max_share)
    df = shards.assign_split(merged, params, sm.params.seed, sm.params.angle_limit_deg)
    files.write_parquet(df, sm.output[0])


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
