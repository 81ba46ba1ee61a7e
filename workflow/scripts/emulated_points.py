"""Rule emulated_points: simulated, emulated and FK-estimated positions on a grid (Fig. 15).

At each grid point the IK lengths at zero angles are commanded; the nominal simulation's
equilibrium (cablefk.physics.sim), the emulated plant's rest position (every imperfection on)
and the FK model's estimate from the emulated plant's measured lengths are recorded.
"""

import numpy as np
import pandas as pd

from cablefk.control.emulated import EmulatedPlant, Imperfections
from cablefk.control.loop import zero_angle_lengths
from cablefk.control.plant import plant_limits
from cablefk.files import atomic_path, rule_log
from cablefk.learn.fk import FKModel
from cablefk.model.robot import Robot
from cablefk.physics import sim


def main(sm) -> None:
    emu = sm.params.emulated
    robot = Robot.from_config(sm.params.robot)
    sim_params = sim.SimParams.from_config(sm.params.sim)
    imp = Imperfections.from_config(emu["imperfections"], seed=sm.params.seed)
    lo, hi = np.asarray(emu["points_box"], dtype=float)
    axes = [np.linspace(a, b, int(k)) for a, b, k in zip(lo, hi, emu["points_per_axis"],
                                                         strict=True)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    lengths = zero_angle_lengths(robot, grid)
    nominal = sim.Settler(robot, sim_params).settle_many(lengths, continuation=False)
    model = FKModel.load(sm.input.model)
    plant = EmulatedPlant(robot, imp, sim_params, lengths=lengths[0],
                          **plant_limits(sm.params.control))
    rows = []
    for k, (point, L) in enumerate(zip(grid, lengths, strict=True)):
        plant.reset(L, settle_time=emu["points_settle_time"])
        measured = plant.measured_lengths()
        true, estimate = plant.pose(), model.predict(measured)
        row = {"point": k, "failure": plant.failure() or ""}
        for j, name in enumerate("xyz"):
            row[f"{name}_cmd"] = point[j]
            row[f"{name}_sim"] = nominal.pose[k, j]
            row[f"{name}_emulated"] = true[j]
            row[f"{name}_hat"] = estimate[j]
        row.update({f"l{i + 1}": v for i, v in enumerate(L)})
        row.update({f"lm{i + 1}": v for i, v in enumerate(measured)})
        rows.append(row)
    with atomic_path(sm.output[0]) as tmp:
        pd.DataFrame(rows).to_parquet(tmp, index=False)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
