"""Rule offmanifold_samples: dataset lengths perturbed off the zero-angle IK manifold, settled.

The paper's inputs are lengths that IK at zero angles produces (a 3-D set in the length
space); a controller commands others. Each sample takes a random kept sample of one split,
adds seeded Gaussian noise to every cable length and settles the robot in MuJoCo.
"""

import numpy as np
import pandas as pd

from cablefk import streams
from cablefk.data.dataset import dataset_arrays
from cablefk.files import atomic_path, rule_log
from cablefk.learn.fk import OUTPUTS
from cablefk.model.robot import Robot
from cablefk.physics.sim import SimParams, settle_many

sm = snakemake  # noqa: F821


def main() -> None:
    part = sm.wildcards.part
    robot = Robot.from_config(sm.params.robot)
    L, P = dataset_arrays(pd.read_parquet(sm.input.dataset), part)
    count = int(sm.params.n_samples)
    rng = streams.rng(sm.params.seed, f"offmanifold_{part}")
    pick = np.sort(rng.choice(len(L), size=min(count, len(L)), replace=False))
    noise = rng.normal(0.0, float(sm.params.length_noise_m), size=(len(pick), L.shape[1]))
    perturbed = np.maximum(L[pick] + noise, 1e-4)  # a cable length stays positive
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


with rule_log(sm):
    main()
