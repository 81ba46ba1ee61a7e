"""Rule dataset_merge: shards -> results/dataset.parquet with the seeded train/test split.

Refuses shards that are not exactly the sweeps of this config, once each (a copied, stale or
foreign shard file), naming the file.
"""

from cablefk import files
from cablefk.data import shards, sweeps


def main(sm) -> None:
    parts = [(path, *shards.read_shard(path)) for path in sm.input.shards]
    sweep_params = sweeps.SweepParams.from_config(sm.params.sweeps)
    shards.check_shards(
        parts, shards.config_digest(sm.params.robot, sm.params.sweeps, sm.params.sim),
        n_sweeps=sweep_params.n_sweeps,
        samples_per_sweep=sweep_params.n_samples // sweep_params.n_sweeps)
    params = shards.DatasetParams.from_config(sm.params.dataset)
    df = shards.assign_split(shards.merge_shards([df for _, df, _ in parts]), params,
                             sm.params.seed, sm.params.angle_limit_deg)
    files.write_parquet(df, sm.output[0])


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
