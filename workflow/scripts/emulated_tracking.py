"""Rule emulated_tracking: the closed loop with FK feedback on the emulated plant, per case.

Cases: ``nominal`` (every imperfection off: the simulated plant), each imperfection alone,
and ``all`` together (magnitudes from config ``emulated.imperfections``). Emulated, not a
hardware run.
"""

import numpy as np
import pandas as pd

from cablefk.control import (
    ControlParams,
    plant_limits,
    track,
    training_region,
    zero_angle_lengths,
)
from cablefk.emulated import EmulatedPlant, Imperfections
from cablefk.fk import FKModel, dataset_arrays
from cablefk.helix import Helix
from cablefk.io import rule_log
from cablefk.robot import Robot
from cablefk.sim import SimParams


def main(sm) -> None:
    cfg = sm.params.control
    robot = Robot.from_config(sm.params.robot)
    helix, params = Helix.from_config(cfg["helix"]), ControlParams.from_config(cfg)
    sim_params = SimParams.from_config(sm.params.sim)
    base = Imperfections.from_config(sm.params.emulated["imperfections"], seed=sm.params.seed)
    model = FKModel.load(sm.input.model)
    L, P = dataset_arrays(pd.read_parquet(sm.input.dataset), "train",
                          np.deg2rad(sm.params.angle_limit_deg))
    length_box, position_box = training_region(L, P, cfg["training_box_margin"])
    start = zero_angle_lengths(robot, helix.position(0.0))
    for case, path in zip(sm.params.cases, sm.output.logs, strict=True):
        plant = EmulatedPlant(robot, base.case(case), sim_params, lengths=start,
                              **plant_limits(cfg))
        result = track(robot, plant, helix, params, feedback="estimate", estimator=model.predict,
                       length_box=length_box, position_box=position_box)
        result.to_parquet(path)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
