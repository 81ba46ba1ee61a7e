# Smoke config: merged over config.yaml by tests/test_pipeline.py; every size shrunk.
seed: 7                 # a different seed than the paper's run: the smoke run must not depend on it
lolimot:                # tiny LoLiMoT models for the smoke run
  k_sigma: 0.4          # dimensionless
  min_samples_leaf: null  # count; null = inputs + 1
  ridge: 1.0e-10        # dimensionless
  validation_fraction: 0.2  # dimensionless
  max_neurons: 6        # count
  stop_window: 2        # count
  stop_min_rel_gain: 0.01  # fraction
  query_neuron_budget: 30  # count
  paper_neurons: {x: 3, y: 3, z: 3, alpha: 3, beta: 3, gamma: 2}  # count
  improved_features: trilateration+lengths  # lengths | trilateration | trilateration+lengths
  improved_max_neurons: 6  # count
  improved_k_sigma: [0.4]  # dimensionless (one value, as in config.yaml)
baselines:              # tiny baselines for the smoke run
  mlp_hidden: [[8]]     # neurons per layer
  mlp_alpha: [1.0e-4]   # dimensionless
  mlp_max_iter: 30      # count
  rbf_subset: 100       # count
  rbf_gamma: [3.0]      # 1/(unit variance)
  rbf_alpha: [1.0e-6]   # dimensionless
  eq5_samples: 2        # count
learning_curves:        # tiny learning curves for the smoke run
  sizes: [50, 100]      # count
  outputs: [x]          # names
offmanifold:            # tiny off-manifold test for the smoke run
  test_samples: 10      # count
  length_noise_m: 0.002 # m
  train_augment: true   # bool: the smoke run exercises the augmented controller model
  train_samples: 10     # count
statics:                # tiny eq. 5 multi-start for the smoke run
  starts: 4             # count
uniqueness:             # tiny uniqueness study for the smoke run
  n_length_sets: 4      # count
  starts: 6             # count
  releases: 2           # count
workspace:              # coarse grids for the smoke run
  grid_points: 24       # count
  slice_points: 80      # count
benchmarks:             # tiny timing table for the smoke run
  fk_methods_samples: 5 # count
  batch_repeats: 2      # count
  settle_samples: 20    # count
  timing_repeats: 50    # count
  control_ticks: 300    # count
  certify_samples: 20   # count
  certify_eq5_samples: 3  # count
  certify_top_heavy_samples: 3  # count
sweeps:                 # 5 x 17 x 3 = 255 commanded samples in the interior (all kept)
  x: [-0.04, 0.04]      # m
  y: [-0.08, 0.08]      # m
  z: [0.05, 0.11]       # m
  spacing: [0.02, 0.01, 0.03]  # m
dataset:                # two shard jobs, small split
  shards: 2             # count
  n_train: 150          # count
  n_test: 60            # count
figures:                # a short settling figure for the smoke run
  settling:
    position: [0.02, -0.03, 0.08]  # m
    releases: 3         # count
    release_offset: 0.03  # m
    release_angle_deg: 20 # deg
    duration: 3.0       # s
control:                # a short helix inside the smoke sweeps (a few seconds simulated)
  helix:
    t_end: 0.8          # rad: radius 0.04 m, inside the smoke sweeps' x, y range
    offset: [0.0, 0.0, 0.06]  # m: z from 0.06 to 0.10, inside the smoke layers (0.05 .. 0.11)
    duration: 2.0       # s
  hold: 0.5             # s
  settle_time: 0.3      # s
ee_size:                # five diameters, short runs
  diameters: [0.0, 0.02, 0.04, 0.07, 0.10]  # m
emulated:               # coarse chains, a 2 x 2 grid
  imperfections:
    cable_segments: 3   # count
  points_box: [[-0.03, -0.06, 0.07], [0.03, 0.06, 0.09]]  # m
  points_per_axis: [2, 2, 1]  # count
  points_settle_time: 0.5     # s
exact_fk:               # a few exact-FK cases per domain for the smoke run
  cases_per_domain: 4   # count
