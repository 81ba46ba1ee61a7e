"""Rule simulate_tracking: the helix tracking runs on the MuJoCo plant, logged per tick.

Cases: ``closed_loop_fk`` (the controller's FK model as feedback), ``closed_loop_fk_paper``
(the paper-faithful FK model as feedback), ``closed_loop_perfect`` (the true position as
feedback: the controller's own limit), ``open_loop`` (IK lengths of the helix at zero
angles) and ``closed_loop_exact_fk`` (the controller's model refined to the exact equilibrium of
the measured lengths, ``FKModel.solve``, as feedback; no training box: the refinement does not
need one). Every case logs the controller's FK estimate beside the true pose (the paper case
logs its own model's).
"""

import pandas as pd

from cablefk.control.loop import TrackingSetup, track
from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log
from cablefk.learn.fk import FKModel

FEEDBACK = {"closed_loop_fk": ("estimate", "model"), "closed_loop_fk_paper": ("estimate", "paper"),
            "closed_loop_perfect": ("true", "model"), "open_loop": ("open_loop", "model"),
            "closed_loop_exact_fk": ("estimate", "exact")}


def main(sm) -> None:
    setup = TrackingSetup.from_config(sm.params.robot, sm.params.control, sm.params.sim)
    model = FKModel.load(sm.input.model)
    estimators = {"model": model.predict, "paper": FKModel.load(sm.input.paper).predict,
                  "exact": lambda lengths: model.solve(lengths).pose}
    L, P = dataset_arrays(pd.read_parquet(sm.input.dataset), "train",
                          sm.params.angle_limit_deg)
    length_box, position_box = setup.training_boxes(L, P)
    for case, path in zip(sm.params.cases, sm.output.logs, strict=True):
        feedback, which = FEEDBACK[case]
        # A desired point outside the trained positions raises here, naming its time and place.
        result = track(setup.robot, setup.plant(), setup.helix, setup.params, feedback=feedback,
                       estimator=estimators[which],
                       length_box=length_box if feedback == "estimate" and which != "exact"
                       else None,
                       position_box=position_box,
                       domain=model.extrapolated if which == "exact" else None)
        result.to_parquet(path)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
