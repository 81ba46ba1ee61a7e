"""Rule offmanifold_samples: commanded lengths off the zero-angle IK manifold, settled.

The paper's inputs are lengths that IK at zero angles produces (a 3-D set in the length
space); a controller commands others. Each sample takes a random kept sample of one split.
``test``: its lengths plus seeded Gaussian noise (``offmanifold.length_noise_m``) per cable.
``train`` (the augmentation of the controller's model): IK lengths of its commanded position at
angles uniform in +-``offmanifold.train_tilt_deg``, plus noise whose std per sample is uniform
in [0, ``offmanifold.train_noise_max_m``]. Then the robot is settled in MuJoCo.
"""

import numpy as np
import pandas as pd

from cablefk import streams
from cablefk.data.dataset import dataset_arrays, row_mask
from cablefk.data.offmanifold import MIN_LENGTH, commanded_lengths
from cablefk.files import atomic_path, rule_log
from cablefk.learn.fk import OUTPUTS
from cablefk.model.robot import Robot
from cablefk.physics.sim import SimParams, settle_many

COMMANDED = ["commanded_x", "commanded_y", "commanded_z"]


def main(sm) -> None:
    part = sm.wildcards.part
    robot = Robot.from_config(sm.params.robot)
    frame = pd.read_parquet(sm.input.dataset)
    L, P = dataset_arrays(frame, part)
    count = int(sm.params.n_samples)
    rng = streams.rng(sm.params.seed, f"offmanifold_{part}")
    pick = np.sort(rng.choice(len(L), size=min(count, len(L)), replace=False))
    off = sm.params.perturbation
    if part == "test":
        noise = rng.normal(0.0, float(off["length_noise_m"]), size=(len(pick), L.shape[1]))
        perturbed = np.maximum(L[pick] + noise, MIN_LENGTH)
    else:
        commanded = frame.loc[row_mask(frame, part), COMMANDED].to_numpy(dtype=float)[pick]
        std = rng.uniform(0.0, float(off["train_noise_max_m"]), len(pick))
        perturbed = commanded_lengths(robot, commanded, rng, std, float(off["train_tilt_deg"]))
    res = settle_many(robot, perturbed, continuation=False,
                      params=SimParams.from_config(sm.params.sim or None))

    df = pd.DataFrame(perturbed, columns=[f"l{i + 1}" for i in range(L.shape[1])])
    for j, o in enumerate(OUTPUTS):
        df[o] = res.pose[:, j]
        df[f"base_{o}"] = P[pick, j]
    for i in range(L.shape[1]):
        df[f"base_l{i + 1}"] = L[pick, i]
        df[f"tension{i + 1}"] = res.tension[:, i]
    df["n_taut"] = np.asarray(res.taut).sum(axis=1)
    df["converged"] = np.asarray(res.converged, dtype=bool)
    df["residual"] = np.asarray(res.residual, dtype=float)
    df["split"] = part
    with atomic_path(sm.output[0]) as tmp:
        df.to_parquet(tmp, index=False)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
