"""The settler's guess of the taut cables at its boundary (cablefk.physics.sim.taut_guess)."""

from __future__ import annotations

import numpy as np

from cablefk.physics.sim import TAUT_TOLERANCE, taut_guess


def test_a_cable_within_the_tolerance_below_its_length_is_taut():
    L = np.array([0.4, 0.4, 0.4, 0.4, 0.4])
    d = L + np.array([1e-6, 0.0, -0.5 * TAUT_TOLERANCE, -2 * TAUT_TOLERANCE, -1e-3])
    assert taut_guess(d, L).tolist() == [True, True, True, False, False]


def test_the_guess_is_vectorised_over_samples():
    L = np.full((2, 3), 0.5)
    d = np.array([[0.5, 0.49, 0.5 + 1e-9], [0.4, 0.5 - 0.9 * TAUT_TOLERANCE, 0.6]])
    assert taut_guess(d, L).tolist() == [[True, False, True], [False, True, True]]
