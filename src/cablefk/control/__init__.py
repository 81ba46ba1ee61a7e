"""Control along a path: the desired helix, the plants (MuJoCo, emulated), the PD loop and its
results."""
