"""Rule dataset_merge: shards -> results/dataset.parquet with the seeded train/test split."""

import pandas as pd

from cablefk import dataset, io

sm = snakemake  # noqa: F821


def main() -> None:
    frames = [pd.read_parquet(path) for path in sm.input.shards]
    params = dataset.DatasetParams.from_config(sm.params.dataset)
    df = dataset.assign_split(dataset.merge_shards(frames), params, sm.params.seed,
                              sm.params.angle_limit_deg)
    dataset.write_parquet(df, sm.output[0])


with io.rule_log(sm):
    main()
