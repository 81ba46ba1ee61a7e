# Smoke config on a 4-cable robot with uneven anchors: merged over config.yaml and
# tests/smoke_config.yaml like smoke_config_3cable.yaml, but not part of make test (a 4-cable
# robot that is not the paper's: Table 1 lists every value as changed). Run it by hand:
#   snakemake --configfile tests/smoke_config.yaml tests/smoke_config_uneven.yaml ...
# The robot is tests/conftest.py uneven_robot(); the smoke ranges lie inside its anchors.
robot:
  anchors:              # m: four anchors at different heights
    - [-0.2, 0.25, 0.30]
    - [0.22, 0.2, 0.36]
    - [0.18, -0.24, 0.28]
    - [-0.25, -0.2, 0.33]
  attachments:          # m: above and below the COM
    - [-0.02, 0.015, 0.01]
    - [0.02, 0.02, -0.005]
    - [0.015, -0.02, 0.008]
    - [-0.02, -0.015, -0.01]
  mass: 1.1             # kg
  inertia: [0.01, 0.012, 0.008]  # kg m^2, about the COM
  gravity: 9.80665      # m/s^2
