"""Rule ee_size_paths: open-loop helix runs for end-effectors of several diameters (Fig. 3).

The helix's IK lengths at zero angles are commanded to the MuJoCo plant of a robot whose
attachments are scaled to each diameter (cablefk.control.loop.scaled_end_effector).
"""

import numpy as np
import pandas as pd

from cablefk.control.loop import TrackingSetup, scaled_end_effector, track
from cablefk.files import atomic_path, rule_log


def main(sm) -> None:
    size = sm.params.ee_size
    setup = TrackingSetup.from_config(sm.params.robot, sm.params.control, sm.params.sim)
    diameters = sorted(set(map(float, size["diameters"])) | {float(size["small"]),
                                                             float(size["large"])})
    frames = []
    for d in diameters:
        robot = scaled_end_effector(setup.robot, d, size["reference_diameter"])
        result = track(robot, setup.plant(robot), setup.helix, setup.params,
                       feedback="open_loop")
        f = result.frame[["time", "x_d", "y_d", "z_d", "x", "y", "z", "alpha", "beta", "gamma"]]
        frames.append(f.assign(diameter=d, completed=result.completed,
                               attachment_radius=float(np.linalg.norm(robot.attachments,
                                                                      axis=1).max())))
    with atomic_path(sm.output[0]) as tmp:
        pd.concat(frames, ignore_index=True).to_parquet(tmp, index=False)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
