"""Rule simulate_tracking: the helix tracking runs on the MuJoCo plant, logged per tick.

Cases: ``closed_loop_fk`` (the controller's FK model as feedback), ``closed_loop_fk_paper``
(the paper-faithful FK model as feedback), ``closed_loop_perfect`` (the true position as
feedback: the controller's own limit) and ``open_loop`` (IK lengths of the helix at zero
angles). Every case logs the controller's FK estimate beside the true pose (the paper case
logs its own model's).
"""

import pandas as pd

from cablefk.control.loop import TrackingSetup, track
from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log
from cablefk.learn.fk import FKModel

FEEDBACK = {"closed_loop_fk": ("estimate", "model"), "closed_loop_fk_paper": ("estimate", "paper"),
            "closed_loop_perfect": ("true", "model"), "open_loop": ("open_loop", "model")}


def main(sm) -> None:
    setup = TrackingSetup.from_config(sm.params.robot, sm.params.control, sm.params.sim)
    models = {"model": FKModel.load(sm.input.model), "paper": FKModel.load(sm.input.paper)}
    L, P = dataset_arrays(pd.read_parquet(sm.input.dataset), "train",
                          sm.params.angle_limit_deg)
    length_box, position_box = setup.training_boxes(L, P)
    for case, path in zip(sm.params.cases, sm.output.logs, strict=True):
        feedback, which = FEEDBACK[case]
        # A desired point outside the trained positions raises here, naming its time and place.
        result = track(setup.robot, setup.plant(), setup.helix, setup.params, feedback=feedback,
                       estimator=models[which].predict,
                       length_box=length_box if feedback == "estimate" else None,
                       position_box=position_box)
        result.to_parquet(path)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
