"""Rule offmanifold: FK model errors on lengths perturbed off the zero-angle IK manifold."""

import numpy as np
import pandas as pd

from cablefk.data.dataset import dataset_arrays, row_mask
from cablefk.files import rule_log, write_table
from cablefk.learn.fk import OUTPUTS, FKModel, error_stats


def main(sm) -> None:
    limit = sm.params.angle_limit_deg  # deg
    df = pd.read_parquet(sm.input.samples)
    L, P = dataset_arrays(df, None, limit)
    kept = df[row_mask(df, None, limit)]
    base_L = kept[[c for c in kept.columns if c.startswith("base_l")]].to_numpy()
    base_P = kept[[f"base_{o}" for o in OUTPUTS]].to_numpy()
    rows = []
    for name in ("paper", "validation", "improved"):
        model = FKModel.load(getattr(sm.input, name))
        for which, lengths, truth in (("on manifold (unperturbed)", base_L, base_P),
                                      ("off manifold (perturbed)", L, P)):
            for s in error_stats(model.predict(lengths), truth):
                rows.append({"selection": name, "inputs": which, "n": int(len(truth)), **s})
    table = pd.DataFrame(rows)
    slack = float(np.mean(kept["n_taut"].to_numpy() < L.shape[1])) if len(kept) else float("nan")
    notes = f"""
    {len(df)} test samples whose cable lengths were perturbed by Gaussian noise of std
    {sm.params.offmanifold['length_noise_m'] * 1e3:g} mm per cable and settled in MuJoCo;
    {len(kept)} converged within the angle limit, {100 * slack:.1f} % of them with a slack cable.
    Errors in mm / deg against the settled pose; `on manifold` rows are the same samples before the
    perturbation. Training data: {"with" if sm.params.offmanifold['train_augment'] else "without"}
    {sm.params.offmanifold['train_samples']} perturbed, settled training samples added to the
    improved model (config `offmanifold.train_augment`; the paper-faithful models never get them).
    """
    write_table(table, sm.output.csv, title="FK models off the zero-angle IK manifold",
                notes=notes, md_path=sm.output.md)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
