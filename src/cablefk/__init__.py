"""cablefk: forward kinematics of under-constrained cable-driven parallel robots.

Library parts, each usable without the pipeline:

- :mod:`cablefk.robot`   the robot as an immutable value (geometry, mass), IK, Jacobians
- :mod:`cablefk.config`  loading and schema validation of ``config.yaml``
- :mod:`cablefk.sim`     MuJoCo model and settling to static equilibrium
- :mod:`cablefk.balls`   exact lowest point of an intersection of balls (the settling start)
- :mod:`cablefk.kkt`     Newton refinement of eq. 5's KKT conditions, second-order test
- :mod:`cablefk.sweeps`  layer-by-layer IK sweeps that make the dataset
- :mod:`cablefk.statics` eq. 5 optimiser and convex (SOCP) equilibrium programs
- :mod:`cablefk.lolimot` the LoLiMoT neuro-fuzzy regressor
- :mod:`cablefk.fk`      the multi-output FK model built from LoLiMoT regressors
- :mod:`cablefk.dataset` sharded dataset: settling sweeps, kept/dropped, the seeded split
- :mod:`cablefk.workspace` cable shells (eq. 6) and their intersection
- :mod:`cablefk.features` inputs computed from the lengths (trilaterated position)
- :mod:`cablefk.baselines` the models the paper dismissed (MLP, RBF) and the no-statics answer
- :mod:`cablefk.helix`   the desired path and its workspace check
- :mod:`cablefk.control` PD helix tracking with FK feedback on the MuJoCo plant
- :mod:`cablefk.emulated` an imperfect plant standing in for the paper's hardware
- :mod:`cablefk.comparison`, :mod:`cablefk.assumptions`, :mod:`cablefk.provenance`,
  :mod:`cablefk.readme`, :mod:`cablefk.io`, :mod:`cablefk.plots` the report and its plumbing

Units are SI throughout (m, kg, s, rad, N).
"""

__version__ = "0.1.0"
