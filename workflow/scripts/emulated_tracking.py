"""Rule emulated_tracking: the closed loop with FK feedback on the emulated plant, per case.

Cases: ``nominal`` (every imperfection off: the simulated plant), each imperfection alone,
and ``all`` together (magnitudes from config ``emulated.imperfections``); ``nominal_exact_fk``
and ``all_exact_fk``: the same plants with the exact FK (``FKModel.solve`` on the nominal robot)
as feedback, so that the cost of model mismatch shows apart from the cost of FK error.
Emulated, not a hardware run.
"""

import pandas as pd

from cablefk.control.emulated import EmulatedPlant, Imperfections
from cablefk.control.loop import TrackingSetup, track, zero_angle_lengths
from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log
from cablefk.learn.fk import FKModel

EXACT = "_exact_fk"  # case suffix: the exact FK (FKModel.solve) as feedback


def main(sm) -> None:
    setup = TrackingSetup.from_config(sm.params.robot, sm.params.control, sm.params.sim)
    robot = setup.robot
    base = Imperfections.from_config(sm.params.emulated["imperfections"], seed=sm.params.seed)
    model = FKModel.load(sm.input.model)
    L, P = dataset_arrays(pd.read_parquet(sm.input.dataset), "train",
                          sm.params.angle_limit_deg)
    length_box, position_box = setup.training_boxes(L, P)
    start = zero_angle_lengths(robot, setup.helix.position(0.0))
    for case, path in zip(sm.params.cases, sm.output.logs, strict=True):
        exact = case.endswith(EXACT)
        plant = EmulatedPlant(robot, base.case(case.removesuffix(EXACT)), setup.sim_params,
                              lengths=start, **setup.limits)
        estimator = (lambda lengths: model.solve(lengths).pose) if exact else model.predict
        result = track(robot, plant, setup.helix, setup.params, feedback="estimate",
                       estimator=estimator, length_box=None if exact else length_box,
                       position_box=position_box, domain=model.extrapolated)
        result.to_parquet(path)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
