"""Rule nn_errors: per output, selection and split, the FK model errors (mm, deg)."""

import json

import numpy as np
import pandas as pd

from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, write_table
from cablefk.learn.fk import DISPLAY, OUTPUTS, FKModel
from cablefk.report.lolimot_tables import error_rows


def main(sm) -> None:
    limit = sm.params.angle_limit_deg  # deg
    lolimot = sm.params.lolimot
    df = pd.read_parquet(sm.input.dataset)
    published = pd.read_csv(sm.input.published).set_index("id")["value"]
    selection = json.loads(open(sm.input.summary).read())["selection"]
    # Workspace extent: the range of each coordinate over all kept samples (train and test).
    _, everything = dataset_arrays(df, None, limit)
    extent = {o: float(np.ptp(everything[:, j])) * DISPLAY[o][1] for j, o in enumerate(OUTPUTS)}
    data = {split: dataset_arrays(df, split, limit) for split in ("train", "test")}
    rows = []
    for name in ("paper", "validation", "improved"):
        model = FKModel.load(getattr(sm.input, name))
        for split, (L, poses) in data.items():
            rows += error_rows(name, split, model.predict(L), poses, model.neurons, extent,
                               selection.get(name))
    table = pd.DataFrame(rows)
    unit = table["unit"]
    table["paper_mae"] = np.where(unit == "mm", published["nn_mae_position"],
                                  published["nn_mae_angle"])
    table["paper_pct"] = np.where(unit == "mm", published["nn_error_position_pct"],
                                  published["nn_error_angle_pct"])
    binds = table[table["cap_binds"].fillna(False).astype(bool)]
    cap_note = ("The search cap bound for: " + ", ".join(
        sorted(set(binds["selection"] + " " + binds["output"]))) + "."
        if len(binds) else "The search cap bound for no output: the rule stopped every growth.")
    notes = f"""
    Errors |predicted - settled| of each output on the dataset's train and test splits
    ({len(data['train'][0])} and {len(data['test'][0])} kept samples), in mm for x, y, z and deg
    for alpha, beta, gamma. Selections: `paper` (raw lengths, the paper's neuron counts; alpha
    and beta assumed 10), `validation` (raw lengths) and `improved` (inputs
    `{FKModel.load(sm.input.improved).features}` computed from the lengths; k_sigma per output
    chosen on held-out data). Both grow each output on
    {100 - 100 * lolimot['validation_fraction']:g} % of the training split until the held-out
    rest says the error stopped falling: growth ends once the last {lolimot['stop_window']}
    neurons lowered the best held-out RMSE by at most
    {100 * lolimot['stop_min_rel_gain']:g} % (`grown`; search cap `cap` = {lolimot['max_neurons']}
    raw, {lolimot['improved_max_neurons']} improved; `cap_binds` true if growth reached it). The
    rule keeps the fewest neurons within that fraction of the held-out minimum (`rule_neurons`);
    `neurons` is that count after trimming the six outputs to the one-sample query budget of
    {lolimot['query_neuron_budget']} neurons in total (the neurons that buy least held-out
    accuracy go first). `paper_rule_neurons`: what the paper's "trial and error until train and
    test errors were lowest and closest" picks on the same curves (held-out RMSE plus its gap to
    the training RMSE, lowest). {cap_note} The test split is never used to choose.
    `extent` is the range (max - min) of that coordinate over all kept samples.
    `paper_mae` / `paper_pct`: the paper's ~{published['nn_mae_position']:g} mm and
    ~{published['nn_mae_angle']:g} deg (Sec. 3) and {published['nn_error_position_pct']:g} % /
    {published['nn_error_angle_pct']:g} % (Sec. 6), whose reference quantity the paper does not
    state.
    """
    write_table(table, sm.output.csv, title="LoLiMoT FK errors", notes=notes, md_path=sm.output.md)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
