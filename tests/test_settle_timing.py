"""The settling-performance table on hand-made results (no timing, no simulation)."""

from types import SimpleNamespace

import numpy as np
import pytest

from cablefk.physics import statics
from cablefk.report import settle_timing

REF = np.array([[0.0, 0.0, 0.1, 0.0, 0.0, 0.0], [0.01, 0.0, 0.1, 0.0, 0.0, 0.0]])


def test_differences_skip_the_angles_of_neutral_samples():
    other = REF.copy()
    other[0, 0] += 1e-4    # 0.1 mm
    other[1, 5] += 0.5     # turned, but neutral: compared by position only
    dpos, dang, count = settle_timing.differences(REF, other, np.array([False, True]))
    assert dpos == pytest.approx(0.1) and dang == pytest.approx(0.0) and count == 1
    _, dang, count = settle_timing.differences(REF, other, np.array([False, False]))
    assert dang == pytest.approx(np.degrees(0.5)) and count == 2


def test_table_and_notes_from_the_results():
    mujoco = SimpleNamespace(converged=np.array([True, True]), pose=REF,
                             steps=np.array([10, 20]), neutral=np.array([False, False]))
    slsqp = [SimpleNamespace(pose=p, status=statics.OPTIMAL) for p in REF]
    ms = {"a": 0.5, "b": 1.0, "c": 5.0}
    table = settle_timing.settle_table(ms, {"a": mujoco, "b": mujoco, "c": slsqp})
    assert table["ratio_c_over_this"].tolist() == pytest.approx([10.0, 5.0, 1.0])
    assert table["converged"].tolist() == [2, 2, 2] and table["samples"].tolist() == [2, 2, 2]
    assert table["mean_steps"].iloc[0] == 15 and np.isnan(table["mean_steps"].iloc[2])
    notes = settle_timing.settle_notes(ms, 2, 0, 300.0)
    assert "(c)/(a) = 10.0" in notes and "speedup 300" in notes
