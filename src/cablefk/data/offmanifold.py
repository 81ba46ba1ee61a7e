"""Cable lengths off the zero-angle IK manifold: perturbed, tilted and infeasible commands.

The dataset's lengths are IK lengths of level poses (a 3-D set in the n-D length space); a
controller, an encoder or an anchor error gives others. :func:`commanded_lengths` makes them
from commanded positions: IK at tilted angles plus Gaussian noise per cable. :data:`DOMAINS`
are the test domains of the exact FK (reports/fk_exact.csv). Units: m, deg in names.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.model.robot import Robot

FloatArray = NDArray[np.float64]

#: Shortest length a perturbed cable may get, m (a cable length stays positive).
MIN_LENGTH = 1e-4

#: Test domains of the exact FK: (name, noise std per cable in m, tilt bound in deg,
#: infeasible). ``infeasible``: every length scaled by a factor in :data:`INFEASIBLE_SCALE`,
#: so short that the outer balls of eq. 6 cannot meet for the paper's robot.
DOMAINS = (("on manifold", 0.0, 0.0, False), ("2 mm off", 0.002, 0.0, False),
           ("5 mm off", 0.005, 0.0, False), ("10 mm off", 0.010, 0.0, False),
           ("tilted 15 deg", 0.0, 15.0, False), ("infeasible", 0.0, 0.0, True))
#: Range of the length scale factor of the infeasible domain, dimensionless.
INFEASIBLE_SCALE = (0.1, 0.3)


def commanded_lengths(robot: Robot, positions: ArrayLike, rng: np.random.Generator,
                      noise_std: ArrayLike = 0.0, tilt_deg: float = 0.0) -> FloatArray:
    """IK lengths ``(m, n)`` of positions ``(m, 3)`` at random tilts, plus Gaussian noise.

    Args:
        robot: the robot.
        positions: ``(m, 3)`` commanded centre-of-mass positions, m.
        rng: seeded generator.
        noise_std: noise std per cable, m: one value or ``(m,)`` per sample.
        tilt_deg: each commanded angle uniform in ``[-tilt_deg, tilt_deg]``, deg (0: level).

    Returns:
        ``(m, n)`` lengths, m, at least :data:`MIN_LENGTH`.
    """
    p = np.asarray(positions, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"positions: expected shape (m, 3), got {p.shape}")
    if tilt_deg < 0 or np.any(np.asarray(noise_std) < 0):
        raise ValueError("noise_std, tilt_deg: must be >= 0")
    angles = np.radians(tilt_deg) * rng.uniform(-1.0, 1.0, (len(p), 3))
    L = robot.ik(np.hstack([p, angles]))
    std = np.broadcast_to(np.asarray(noise_std, dtype=float), (len(p),))
    L = L + rng.normal(0.0, 1.0, L.shape) * std[:, None]
    return np.maximum(L, MIN_LENGTH)


def domain_lengths(robot: Robot, positions: ArrayLike, domain: str,
                   rng: np.random.Generator) -> FloatArray:
    """Lengths ``(m, n)`` of one of :data:`DOMAINS` at commanded positions ``(m, 3)``, m."""
    spec = {d[0]: d[1:] for d in DOMAINS}
    if domain not in spec:
        raise ValueError(f"domain: expected one of {sorted(spec)}, got {domain!r}")
    noise, tilt, infeasible = spec[domain]
    L = commanded_lengths(robot, positions, rng, noise, tilt)
    if infeasible:
        L = L * rng.uniform(*INFEASIBLE_SCALE, (len(L), 1))
    return L
