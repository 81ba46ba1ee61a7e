"""Rule nn_errors: per output, selection and split, the FK model errors (mm, deg)."""

import numpy as np
import pandas as pd

from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, write_table
from cablefk.learn.fk import DISPLAY, OUTPUTS, FKModel, error_stats

sm = snakemake  # noqa: F821


def main() -> None:
    limit = sm.params.angle_limit_deg  # deg
    df = pd.read_parquet(sm.input.dataset)
    published = pd.read_csv(sm.input.published).set_index("id")["value"]
    paper_mae = {"mm": published["nn_mae_position"], "deg": published["nn_mae_angle"]}
    paper_pct = {"mm": published["nn_error_position_pct"], "deg": published["nn_error_angle_pct"]}

    # Workspace extent: the range of each coordinate over all kept samples (train and test).
    _, everything = dataset_arrays(df, None, limit)
    extent = {o: float(np.ptp(everything[:, j])) * DISPLAY[o][1] for j, o in enumerate(OUTPUTS)}

    rows = []
    improved_features = FKModel.load(sm.input.improved).features
    for selection in ("paper", "validation", "improved"):
        model = FKModel.load(getattr(sm.input, selection))
        for split in ("train", "test"):
            L, poses = dataset_arrays(df, split, limit)
            for stat in error_stats(model.predict(L), poses):
                o, unit = stat["output"], stat["unit"]
                rows.append({"selection": selection, "output": o, "split": split,
                             "neurons": model.neurons[o], **{k: stat[k] for k in
                                                             ("mae", "rmse", "max", "p99")},
                             "unit": unit, "extent": extent[o],
                             "mae_pct_extent": 100.0 * stat["mae"] / extent[o],
                             "max_pct_extent": 100.0 * stat["max"] / extent[o],
                             "paper_mae": paper_mae[unit], "paper_pct": paper_pct[unit]})
    table = pd.DataFrame(rows)
    notes = f"""
    Errors |predicted - settled| of each output on the dataset's train and test splits
    ({len(dataset_arrays(df, 'train', limit)[0])} and {len(dataset_arrays(df, 'test', limit)[0])}
    kept samples), in mm for x, y, z and deg for alpha, beta, gamma. Selections: `paper` (raw
    lengths, the paper's neuron counts; alpha and beta assumed 10), `validation` (raw lengths,
    count per output with the lowest RMSE on a held-out part of the training split), `improved`
    (inputs `{improved_features}` computed from the lengths: the zero-angle trilaterated position,
    and the lengths; neuron count and k_sigma per output chosen on the same held-out part).
    `extent` is the range (max - min) of that coordinate over all kept samples, the workspace
    extent the percentages refer to.
    Split `train` is the whole training split: `paper` was fitted on all of it, `validation` and
    `improved` on {100 - 100 * sm.params.validation_fraction:g} % of it (the rest chose the counts).
    `paper_mae` / `paper_pct`: the paper's ~{paper_mae['mm']:g} mm and ~{paper_mae['deg']:g} deg
    (Sec. 3) and {paper_pct['mm']:g} % / {paper_pct['deg']:g} % (Sec. 6),
    whose reference quantity the paper does not state.
    """
    write_table(table, sm.output.csv, title="LoLiMoT FK errors", notes=notes, md_path=sm.output.md)


with rule_log(sm):
    main()
