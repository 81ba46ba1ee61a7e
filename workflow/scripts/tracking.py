"""Rule tracking: reports/tracking.csv, max / RMS / final helix error per case, and the paper's."""

import numpy as np
import pandas as pd

from cablefk.control.loop import TrackingResult
from cablefk.data.dataset import dataset_arrays
from cablefk.files import rule_log, write_table
from cablefk.model.robot import Robot

FEEDBACK = {
    "closed_loop_fk": "FK model results/fk_model.json (the controller's)",
    "closed_loop_fk_paper": "FK model results/fk_model_paper.json (the paper's inputs and neurons)",
    "closed_loop_perfect": "true position (the controller's own limit)",
    "open_loop": "none: IK lengths of the helix at zero angles",
    "closed_loop_exact_fk": "exact FK: results/fk_model.json refined to the equilibrium "
                            "(FKModel.solve)",
}


def main(sm) -> None:
    published = pd.read_csv(sm.input.published).set_index("id")["value"]
    _, poses = dataset_arrays(pd.read_parquet(sm.input.dataset),
                              angle_limit_deg=sm.params.angle_limit_deg)
    box = np.ptp(poses[:, :3], axis=0)
    extent = float(np.linalg.norm(box))

    robot = Robot.from_config(sm.params.robot)
    rows = []
    for case, path in zip(sm.params.cases, sm.input.logs, strict=True):
        log = TrackingResult.from_parquet(path)
        rows.append({"case": case, **log.summary(extent),
                     "fk_max_error_mm": _max_mm(log.estimate_errors),
                     "static_gap_max_mm": _max_mm(log.static_gaps(robot)),
                     "paper_max_error_mm": float(published["tracking_max_error"]),
                     "paper_max_error_pct": float(published["tracking_max_error_pct"]),
                     "completed": log.completed, "stop_reason": log.reason,
                     "feedback": FEEDBACK[case]})
    table = pd.DataFrame(rows)
    helix = sm.params.control["helix"]
    notes = f"""
    Helix of eq. H, x = {helix['coefficient']} t sin t, y = {helix['coefficient']} t cos t,
    z = {helix['coefficient']} t, plus the offset {helix['offset']} m, t from {helix['t_start']} to
    {helix['t_end']} rad in {helix['duration']} s ({helix['time_law']} time law), then
    {sm.params.control['hold']} s at the end point; PD kp = {sm.params.control['kp']} 1/s,
    kd = {sm.params.control['kd']}, {sm.params.control['rate']} Hz, feedforward
    {sm.params.control['feedforward']}. Plant: the MuJoCo rigid body of cablefk.physics.sim
    stepped in time.
    Errors are the distance between the true and the desired position over every tick
    (`final` at the last tick). `fk_max_error_mm`: the largest distance between the FK model's
    estimate and the true position in the run; for `closed_loop_exact_fk` that estimate is the
    static equilibrium of the commanded lengths to 1e-6 mm, so its `fk_max_error_mm` is how far
    the moving EE is from rest at its lengths (its swing, and the cables' lag), which no static
    FK can see. `static_gap_max_mm`: that distance for every case, the largest over the run
    between the true position and the rest position of the measured lengths (the lowest
    equilibrium of eq. 5, ticks without one left out): the floor of the error of any static
    FK on this run, however exact; the true-position loop, which tracks within its own limit,
    has its EE as far from rest as the others. `max_error_pct` is relative to the workspace
    extent {extent * 1e3:.1f} mm: the diagonal of the box of every kept dataset position
    ({', '.join(f'{v * 1e3:.0f}' for v in box)} mm along x, y, z), the workspace the FK model was
    trained on. The paper's numbers (about
    {published['tracking_max_error']:g} mm, {published['tracking_max_error_pct']:g} %) are for a
    MATLAB simulation of its own.
    """
    write_table(table, sm.output.csv, title="Helix tracking error", notes=" ".join(notes.split()),
                md_path=sm.output.md)


def _max_mm(values: np.ndarray) -> float:
    """Largest finite value in mm (NaN when there is none)."""
    finite = values[np.isfinite(values)]
    return 1e3 * float(finite.max()) if finite.size else float("nan")


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
