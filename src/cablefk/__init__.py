"""cablefk: forward kinematics of under-constrained cable-driven parallel robots.

The package is laid out by stage, in the order data flows through the pipeline; a stage
imports only the stages above it in this list:

- :mod:`cablefk.files`    atomic writers of tables, JSON and figures (every stage uses them)
- :mod:`cablefk.streams`  the named random streams of the seed tree
- :mod:`cablefk.model`    the robot as a value (geometry, IK, Jacobians); the config loader
- :mod:`cablefk.physics`  MuJoCo settling, eq. 5 and convex equilibrium programs, KKT
  refinement, cable shells, the uniqueness study
- :mod:`cablefk.data`     IK sweeps, settled shards, the dataset's table (one definition)
- :mod:`cablefk.learn`    features, LoLiMoT, the compiled kernel, the FK model, baselines
- :mod:`cablefk.control`  the desired path, plants (MuJoCo, emulated), the PD loop
- :mod:`cablefk.report`   comparison with the paper, assumptions, provenance, plots
- :mod:`cablefk.cli`      the ``cablefk`` command

The main names are importable from the top level (``from cablefk import Robot, FKModel``);
they are loaded on first use, so ``import cablefk`` stays light (no MuJoCo, no cvxpy).

Units are SI throughout (m, kg, s, rad, N).
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

#: Public name -> module that defines it.
_PUBLIC = {
    "Robot": "cablefk.model.robot",
    "rotation": "cablefk.model.robot",
    "angles_from_rotation": "cablefk.model.robot",
    "load_config": "cablefk.model.config",
    "SimParams": "cablefk.physics.sim",
    "Settler": "cablefk.physics.sim",
    "settle": "cablefk.physics.sim",
    "settle_many": "cablefk.physics.sim",
    "refine": "cablefk.physics.kkt",
    "StaticsParams": "cablefk.physics.statics",
    "lowest_equilibrium": "cablefk.physics.statics",
    "socp_solver": "cablefk.physics.statics",
    "certify": "cablefk.physics.certify",
    "Certifier": "cablefk.physics.certify",
    "CertifyParams": "cablefk.physics.certify",
    "Certificate": "cablefk.physics.equilibrium",
    "Equilibrium": "cablefk.physics.equilibrium",
    "solve_exact": "cablefk.physics.exact",
    "SweepParams": "cablefk.data.sweeps",
    "sweep_lengths": "cablefk.data.sweeps",
    "dataset_arrays": "cablefk.data.dataset",
    "kept_mask": "cablefk.data.dataset",
    "LoLiMoTRegressor": "cablefk.learn.lolimot",
    "FKModel": "cablefk.learn.fk",
    "Helix": "cablefk.control.path",
    "ControlParams": "cablefk.control.loop",
    "TrackingSetup": "cablefk.control.loop",
    "track": "cablefk.control.loop",
    "MujocoPlant": "cablefk.control.plant",
    "EmulatedPlant": "cablefk.control.emulated",
    "Imperfections": "cablefk.control.emulated",
}
_ALIASES = {"load_config": "load"}

__all__ = sorted(_PUBLIC)


def __getattr__(name: str) -> Any:
    """Load a public name from its module on first use (PEP 562)."""
    if name not in _PUBLIC:
        raise AttributeError(f"module 'cablefk' has no attribute {name!r}")
    value = getattr(importlib.import_module(_PUBLIC[name]), _ALIASES.get(name, name))
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
