"""Rule dataset_merge: shards -> results/dataset.parquet with the seeded train/test split."""

import pandas as pd

from cablefk import files
from cablefk.data import shards

sm = snakemake  # noqa: F821


def main() -> None:
    frames = [pd.read_parquet(path) for path in sm.input.shards]
    params = shards.DatasetParams.from_config(sm.params.dataset)
    df = shards.assign_split(shards.merge_shards(frames), params, sm.params.seed,
                              sm.params.angle_limit_deg)
    shards.write_parquet(df, sm.output[0])


with files.rule_log(sm):
    main()
