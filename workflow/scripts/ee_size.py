"""Rule ee_size: reports/ee_size.csv, open-loop helix error against the EE diameter."""

import numpy as np
import pandas as pd

from cablefk.files import rule_log, write_table


def main(sm) -> None:
    paths = pd.read_parquet(sm.input.paths)
    rows = []
    for d, f in paths.groupby("diameter", sort=True):
        err = np.linalg.norm(f[["x", "y", "z"]].to_numpy() - f[["x_d", "y_d", "z_d"]].to_numpy(),
                             axis=1)
        rows.append({"diameter_mm": 1e3 * d,
                     "attachment_radius_mm": 1e3 * float(f["attachment_radius"].iloc[0]),
                     "max_error_mm": 1e3 * float(err.max()),
                     "rms_error_mm": 1e3 * float(np.sqrt(np.mean(err**2))),
                     "final_error_mm": 1e3 * float(err[-1]),
                     "max_tilt_deg": float(np.degrees(np.abs(f[["alpha", "beta", "gamma"]]
                                                             .to_numpy()).max())),
                     "completed": bool(f["completed"].iloc[0])})
    table = pd.DataFrame(rows)
    ref = sm.params.ee_size["reference_diameter"]
    notes = f"""
    Open loop: the IK lengths of the helix at zero angles (eq. 1 with the EE's own b_i) are
    commanded to the MuJoCo plant; the error is the distance between the true and the desired
    centre of mass at every control tick. How the diameter enters (docs/PAPER.md sec. 8 item 6
    leaves it open): the robot section of config.yaml is the paper's small EE of
    {ref * 1e3:.0f} mm; an EE of
    diameter d has the same square attachment pattern scaled by d / {ref * 1e3:.0f} mm, with the
    mass and inertia of config.yaml unchanged, so only the cables' lever arms change. Diameter 0 is
    a point mass, which follows the path up to its dynamic lag. The paper's claim
    (claim_small_ee_closer): a smaller EE follows the IK path more closely.
    """
    write_table(table, sm.output.csv, title="End-effector size study (Fig. 3)",
                notes=" ".join(notes.split()), md_path=sm.output.md,
                why_empty="no open-loop run logged a tick (each stopped before its first, "
                "e.g. control.min_length above the cable lengths); see the log of ee_size_paths")


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
