"""Validation of every dataset sample by the fixed-orientation SOCP (cvxpy + Clarabel).

A rest pose is the lowest COM at its own orientation, so the convex program solved at the
settled orientation must return the settled position, and its tensions the simulator's.
"""

import sys

import numpy as np
import pandas as pd

from cablefk import files
from cablefk.data import dataset
from cablefk.model.robot import Robot
from cablefk.physics import statics
from cablefk.report import validation


def main(sm) -> None:
    robot = Robot.from_config(sm.params.robot)
    params = statics.StaticsParams.from_config(sm.params.statics)
    val = sm.params.validation
    frame = pd.read_parquet(sm.input.dataset)
    n = robot.n_cables
    conv = dataset.converged_mask(frame)
    kept = dataset.kept_mask(frame, sm.params.angle_limit_deg)
    rows = np.flatnonzero(conv)
    sim_tension = frame[dataset.tension_columns(n)].to_numpy(float)[rows]
    solver = statics.socp_solver(robot, val["backend"], params)
    res = statics.validate_rest_poses(
        robot, frame[dataset.length_columns(n)].to_numpy(float)[rows],
        frame[list(dataset.POSE_COLUMNS)].to_numpy(float)[rows], sim_tension, solver)
    # The timing goes to the log (stderr), not into the table: the table stays byte-stable.
    print(f"validation: {len(rows)} SOCPs via {val['backend']}, "
          f"{1e3 * res['seconds'].mean():.3f} ms each", file=sys.stderr)
    goals = (robot.weight, float(val["position_tol_m"]), float(val["tension_tol_fraction"]))
    errors = validation.sample_errors(dataset.sample_ids(frame)[rows], res, sim_tension,
                                      kept[rows], *goals)
    files.write_parquet(errors, sm.output.samples)
    table = validation.summary(errors, validation.subsets(errors), *goals)
    notes = validation.notes(errors, len(frame), int(conv.sum()), int(kept.sum()),
                             val["backend"], *goals)
    files.write_table(table, sm.output.csv, md_path=sm.output.md,
                      title="Validation of the dataset equilibria by the fixed-orientation SOCP",
                      notes=notes)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
