# Smoke config on a 3-cable robot: merged over config.yaml and tests/smoke_config.yaml (in that
# order) by tests/test_pipeline.py, so every rule is built for a robot that is not the paper's.
# The robot is tests/conftest.py three_cable_robot(); the smoke ranges (sweeps, helix, emulated
# points, settling figure) lie inside its anchor triangle, so only the robot and sizes change.
robot:
  anchors:              # m: an equilateral triangle of circumradius 0.3 m at z = 0.4 m
    - [0.0, 0.3, 0.4]
    - [-0.259808, -0.15, 0.4]
    - [0.259808, -0.15, 0.4]
  attachments:          # m: a triangle of circumradius 0.03 m, 0.01 m above the COM
    - [0.0, 0.03, 0.01]
    - [-0.025981, -0.015, 0.01]
    - [0.025981, -0.015, 0.01]
  mass: 0.4             # kg
  inertia: [0.002, 0.002, 0.003]  # kg m^2, about the COM
figures:                # a shorter settling figure: this run is built once, beside the smoke run
  settling:
    releases: 2         # count
    duration: 1.5       # s
uniqueness:             # fewer length sets
  n_length_sets: 2      # count
