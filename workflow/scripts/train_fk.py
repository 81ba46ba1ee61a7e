"""Rule train_fk: the paper-faithful, rule-selected and improved FK models."""

import pandas as pd

from cablefk import streams
from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, write_json
from cablefk.learn.fk import OUTPUTS, train_models
from cablefk.model.robot import Robot


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    limit = sm.params.angle_limit_deg  # deg
    L, poses = dataset_arrays(pd.read_parquet(sm.input.dataset), "train", limit)
    # Off-manifold samples (offmanifold.train_augment) go to the augmented model only.
    extra = (dataset_arrays(pd.read_parquet(sm.input.augment), None, limit)
             if sm.params.train_augment else None)
    rng = streams.rng(sm.params.seed, "fk_training")
    out = train_models(L, poses, robot, sm.params.lolimot, rng, extra=extra)

    # The augmented model is the controller's: its estimate must land in the right basin of
    # eq. 5 off the manifold (FKModel.solve), which the on-manifold RMSE does not measure.
    if sm.params.train_augment:
        out["controller"] = "augmented"
    out[out["controller"]].save(sm.output.controller)
    for name in ("paper", "validation", "improved", "validation_full", "improved_full"):
        out[name].save(getattr(sm.output, name))
    write_json({
        "controller": out["controller"],
        "position_val_rmse_m": out["position_val_rmse"],
        "neurons": {name: out[name].neurons for name in ("paper", "validation", "improved")},
        "controller_neurons": out[out["controller"]].neurons,
        "selection": out["selection"],
        "k_sigma": {name: [m.k_sigma for m in out[name].models]
                    for name in ("validation", "improved")},
        "n_train": int(len(L)), "n_augment": out["n_extra"],
        "n_fit": out["n_fit"], "n_val": out["n_val"], "outputs": list(OUTPUTS),
    }, sm.output.summary)
    write_json({"fit_seconds": out["seconds"], "n_train": int(len(L)), "n_augment": out["n_extra"],
                "max_neurons": int(sm.params.lolimot["max_neurons"]),
                "grown": {name: {o: r["grown"] for o, r in out["selection"][name].items()}
                          for name in out["selection"]}}, sm.output.timing)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
