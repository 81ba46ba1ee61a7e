"""Rule ee_size_paths: open-loop helix runs for end-effectors of several diameters (Fig. 3).

The helix's IK lengths at zero angles are commanded to the MuJoCo plant of a robot whose
attachments are scaled to each diameter (cablefk.control.scaled_end_effector).
"""

import numpy as np
import pandas as pd

from cablefk.control import (
    ControlParams,
    MujocoPlant,
    plant_limits,
    scaled_end_effector,
    track,
)
from cablefk.helix import Helix
from cablefk.io import atomic_path, rule_log
from cablefk.robot import Robot
from cablefk.sim import SimParams


def main(sm) -> None:
    cfg, size = sm.params.control, sm.params.ee_size
    base = Robot.from_config(sm.params.robot)
    helix = Helix.from_config(cfg["helix"])
    params = ControlParams.from_config(cfg)
    sim_params = SimParams.from_config(sm.params.sim)
    diameters = sorted(set(map(float, size["diameters"])) | {float(size["small"]),
                                                             float(size["large"])})
    frames = []
    for d in diameters:
        robot = scaled_end_effector(base, d, size["reference_diameter"])
        plant = MujocoPlant(robot, sim_params=sim_params, **plant_limits(cfg))
        result = track(robot, plant, helix, params, feedback="open_loop")
        f = result.frame[["time", "x_d", "y_d", "z_d", "x", "y", "z", "alpha", "beta", "gamma"]]
        frames.append(f.assign(diameter=d, completed=result.completed,
                               attachment_radius=float(np.linalg.norm(robot.attachments,
                                                                      axis=1).max())))
    with atomic_path(sm.output[0]) as tmp:
        pd.concat(frames, ignore_index=True).to_parquet(tmp, index=False)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
