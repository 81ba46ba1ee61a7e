"""Rule emulated_experiment: reports/emulated_experiment.csv, what each imperfection costs.

Every row is an emulated run (cablefk.control.emulated): the paper's hardware cannot be repeated.
"""

import pandas as pd

from cablefk.control.emulated import IMPERFECTIONS, Imperfections
from cablefk.control.loop import TrackingResult
from cablefk.files import rule_log, write_table

EXACT = "_exact_fk"  # case suffix: the exact FK (FKModel.solve) as feedback

UNITS = {"cable_axial_stiffness": "N (EA)", "cable_density": "kg/m", "anchor_error": "m (std)",
         "encoder_resolution": "m/count", "actuator_lag": "s"}


def main(sm) -> None:
    imp = Imperfections.from_config(sm.params.emulated["imperfections"], seed=sm.params.seed)
    rows = []
    for case, path in zip(sm.params.cases, sm.input.logs, strict=True):
        log = TrackingResult.from_parquet(path)
        exact = case.endswith(EXACT)
        active = imp.case(case.removesuffix(EXACT)).active
        magnitude = ", ".join(f"{name} = {getattr(imp, name):g} {UNITS[name]}" for name in active)
        summary = log.summary(1.0)
        rows.append({"plant": "emulated", "case": case, "imperfections": magnitude or "none",
                     "feedback": "exact FK" if exact else "learned FK",
                     "max_error_mm": summary["max_error_mm"],
                     "rms_error_mm": summary["rms_error_mm"],
                     "final_error_mm": summary["final_error_mm"],
                     "fk_max_error_mm": 1e3 * float(log.estimate_errors.max()),
                     "completed": log.completed, "stop_reason": log.reason})
    table = pd.DataFrame(rows)
    # Each run against the nominal plant with the same feedback.
    nominal = table[table["imperfections"] == "none"].set_index("feedback")["max_error_mm"]
    table["max_error_increase_mm"] = table["max_error_mm"] - table["feedback"].map(nominal)
    notes = f"""
    EMULATED experiment, not a hardware run (the paper's TaarLab robot cannot be repeated here).
    Closed loop with the controller's FK model (results/fk_model.json) along the helix of
    reports/tracking.csv, on a plant that differs from the model the FK network learned: each
    imperfection alone, then all together ({', '.join(IMPERFECTIONS)}; magnitudes from config
    `emulated.imperfections`; cable mass as a chain of {imp.cable_segments} capsules per cable
    joined by ball joints). `nominal` is the same loop on the simulated plant (every imperfection
    off; it equals the closed_loop_fk case). Errors: true minus desired position over every tick;
    `fk_max_error_mm`: the FK estimate against the plant's true position;
    `max_error_increase_mm`: the cost of the imperfection over the nominal plant with the same
    feedback. `feedback`: the learned FK (FKModel.predict) or the exact FK (FKModel.solve on the
    nominal robot, cases `*_exact_fk`): with exact FK the error left is the cost of the model
    mismatch alone.
    """
    write_table(table, sm.output.csv, title="Emulated experiment: tracking error per imperfection",
                notes=" ".join(notes.split()), md_path=sm.output.md)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
