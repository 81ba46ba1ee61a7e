"""cablefk: forward kinematics of under-constrained cable-driven parallel robots.

Library parts, each usable without the pipeline:

- :mod:`cablefk.robot`   the robot as an immutable value (geometry, mass), IK, Jacobians
- :mod:`cablefk.config`  loading and schema validation of ``config.yaml``
- :mod:`cablefk.sim`     MuJoCo model and settling to static equilibrium
- :mod:`cablefk.sweeps`  layer-by-layer IK sweeps that make the dataset
- :mod:`cablefk.statics` eq. 5 optimiser and convex (SOCP) equilibrium programs
- :mod:`cablefk.lolimot` the LoLiMoT neuro-fuzzy regressor
- :mod:`cablefk.fk`      the multi-output FK model built from LoLiMoT regressors
- :mod:`cablefk.control` PD helix tracking with FK feedback

Units are SI throughout (m, kg, s, rad, N).
"""

__version__ = "0.1.0"
