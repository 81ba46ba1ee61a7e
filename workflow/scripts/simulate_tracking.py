"""Rule simulate_tracking: the helix tracking runs on the MuJoCo plant, logged per tick.

Cases: ``closed_loop_fk`` (the controller's FK model as feedback), ``closed_loop_fk_paper``
(the paper-faithful FK model as feedback), ``closed_loop_perfect`` (the true position as
feedback: the controller's own limit) and ``open_loop`` (IK lengths of the helix at zero
angles). Every case logs the controller's FK estimate beside the true pose (the paper case
logs its own model's).
"""

import numpy as np
import pandas as pd

from cablefk.control import ControlParams, MujocoPlant, plant_limits, track, training_region
from cablefk.fk import FKModel, dataset_arrays
from cablefk.helix import Helix
from cablefk.io import rule_log
from cablefk.robot import Robot
from cablefk.sim import SimParams

FEEDBACK = {"closed_loop_fk": ("estimate", "model"), "closed_loop_fk_paper": ("estimate", "paper"),
            "closed_loop_perfect": ("true", "model"), "open_loop": ("open_loop", "model")}


def main(sm) -> None:
    cfg = sm.params.control
    robot = Robot.from_config(sm.params.robot)
    helix, params = Helix.from_config(cfg["helix"]), ControlParams.from_config(cfg)
    sim_params = SimParams.from_config(sm.params.sim)
    models = {"model": FKModel.load(sm.input.model), "paper": FKModel.load(sm.input.paper)}
    L, P = dataset_arrays(pd.read_parquet(sm.input.dataset), "train",
                          np.deg2rad(sm.params.angle_limit_deg))
    length_box, position_box = training_region(L, P, cfg["training_box_margin"])
    for case, path in zip(sm.params.cases, sm.output.logs, strict=True):
        feedback, which = FEEDBACK[case]
        plant = MujocoPlant(robot, sim_params=sim_params, **plant_limits(cfg))
        # A desired point outside the trained positions raises here, naming its time and place.
        result = track(robot, plant, helix, params, feedback=feedback,
                       estimator=models[which].predict,
                       length_box=length_box if feedback == "estimate" else None,
                       position_box=position_box)
        result.to_parquet(path)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
