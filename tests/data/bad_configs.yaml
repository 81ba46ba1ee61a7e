# Bad configs tried by tests/test_bad_inputs.py: each `yaml` is merged over config.yaml the way
# `snakemake --configfile` merges it (mappings key by key, anything else replaced); `delete`
# removes a key path. cablefk.checks.check_config must refuse each one with a message naming
# `key`. docs/bad_inputs.md lists them with the message they get (python -m tests.bad_inputs).
- case: NaN tolerance (a report "within nan mm", exit 0, before)
  yaml: "validation: {position_tol_m: .nan}"
  key: validation.position_tol_m
- case: NaN mass
  yaml: "robot: {mass: .nan}"
  key: robot.mass
- case: infinite gain
  yaml: "control: {kp: .inf}"
  key: control.kp
- case: NaN angle limit
  yaml: "angle_limit_deg: .nan"
  key: angle_limit_deg
- case: NaN inside a list
  yaml: "sweeps: {x: [-0.1, .nan]}"
  key: sweeps.x[1]
- case: misspelled top-level section
  yaml: "robt: {mass: 0.6}"
  key: "'robot' for 'robt'"
- case: misspelled key in a section
  yaml: "robot: {masss: 0.6}"
  key: "'mass' for 'masss'"
- case: misspelled key two levels down
  yaml: "figures: {settling: {relases: 3}}"
  key: figures.settling
- case: missing section
  delete: sweeps
  key: "'sweeps' is a required property"
- case: missing key
  delete: robot.inertia
  key: "'inertia' is a required property"
- case: Table 1 as printed (a3 = a4)
  yaml: |
    robot:
      anchors: [[-0.13, 0.24, 0.26], [0.13, -0.24, 0.26], [-0.13, -0.24, 0.26], [-0.13, -0.24, 0.26]]
  key: robot.anchors
- case: 3 attachments for 4 anchors
  yaml: "robot: {attachments: [[-0.01, 0.01, 0.0], [0.01, 0.01, 0.0], [0.01, -0.01, 0.0]]}"
  key: "4 anchors but 3 attachments"
- case: inertia violating the triangle inequality
  yaml: "robot: {inertia: [0.001, 0.001, 0.005]}"
  key: robot.inertia
- case: two inertia moments
  yaml: "robot: {inertia: [0.008, 0.008]}"
  key: robot.inertia
- case: zero mass
  yaml: "robot: {mass: 0}"
  key: robot.mass
- case: mass written 1e-10 (PyYAML reads a string)
  yaml: "robot: {mass: 1e-10}"
  key: "write the number with a decimal point"
- case: negative helix end
  yaml: "control: {helix: {t_end: -1.0}}"
  key: control.helix.t_end
- case: helix leaving the sweeps
  yaml: "control: {helix: {t_end: 3.5}}"
  key: control.helix
- case: helix start equal to its end
  yaml: "control: {helix: {t_start: 2.4}}"
  key: helix.t_end
- case: reversed sweep bounds
  yaml: "sweeps: {x: [0.10, -0.10]}"
  key: sweeps.x
- case: wrong sweep axis
  yaml: "sweeps: {line_axis: z}"
  key: sweeps.line_axis
- case: absurd sweep spacing (2e16 samples)
  yaml: "sweeps: {spacing: [1.0e-6, 1.0e-6, 1.0e-6]}"
  key: dataset.max_samples
- case: sweeps just above the sample cap
  yaml: "dataset: {max_samples: 50000}"
  key: dataset.max_samples
- case: split larger than the sweeps make
  yaml: "dataset: {n_train: 100000}"
  key: dataset.n_train + dataset.n_test
- case: shard count written 2.0
  yaml: "dataset: {shards: 2.0}"
  key: dataset.shards
- case: zero shards
  yaml: "dataset: {shards: 0}"
  key: dataset.shards
- case: more shards than layers
  yaml: "dataset: {shards: 28}"
  key: dataset.shards
- case: count written as a string
  yaml: "uniqueness: {n_length_sets: '500'}"
  key: uniqueness.n_length_sets
- case: fractional neuron count
  yaml: "lolimot: {paper_neurons: {x: 10.5}}"
  key: lolimot.paper_neurons.x
- case: tendon time constant below 2 x time step
  yaml: "sim: {tendon_timeconst: 0.004}"
  key: sim.tendon_timeconst
- case: misspelled Clarabel setting
  yaml: "statics: {clarabel: {tol_gapabs: 1.0e-12}}"
  key: statics.clarabel.tol_gapabs
- case: zero control rate
  yaml: "control: {rate: 0}"
  key: control.rate
- case: negative seed
  yaml: "seed: -1"
  key: seed
- case: zero cable segments
  yaml: "emulated: {imperfections: {cable_segments: 0}}"
  key: emulated.imperfections.cable_segments
- case: unknown validation backend
  yaml: "validation: {backend: mosek}"
  key: validation.backend
- case: Clarabel iteration limit written 200.0
  yaml: "statics: {clarabel: {max_iter: 200.0}}"
  key: statics.clarabel.max_iter
- case: sweep spacing of 1e-12 m (1e11 points along x)
  yaml: "sweeps: {spacing: [1.0e-12, 0.005, 0.01]}"
  key: along x alone
- case: a count written true (a boolean)
  yaml: "dataset: {n_train: true}"
  key: dataset.n_train
- case: control rate not a whole number of time steps (333 Hz at 4 ms)
  yaml: "control: {rate: 333.0}"
  key: control.rate
- case: control rate faster than the time step (1 kHz at 4 ms)
  yaml: "control: {rate: 1000.0}"
  key: control.rate
- case: a time step of a second
  yaml: "sim: {timestep: 1.0, tendon_timeconst: 2.0}"
  key: sim.timestep
- case: gravity of 100000 m/s^2 (mm/s^2 for m/s^2?) at a 4 ms step
  yaml: "robot: {gravity: 100000.0}"
  key: robot.gravity
- case: 1e23 benchmark ticks
  yaml: "benchmarks: {control_ticks: 100000000000000000000000}"
  key: benchmarks.control_ticks
- case: shell of cable 5 of 4
  yaml: "workspace: {shell_cable: 5}"
  key: workspace.shell_cable
- case: learning-curve size larger than the sweeps beyond the test split
  yaml: "learning_curves: {sizes: [2000, 80000]}"
  key: learning_curves.sizes
- case: a split too small for the paper's neurons (20 samples for 10 neurons)
  yaml: "dataset: {n_train: 20}"
  key: lolimot.paper_neurons.x
- case: minimum cable length above every helix length (5 m, an empty ee_size.csv before)
  yaml: "control: {min_length: 5.0}"
  key: control.min_length
- case: anchors on the floor, below the sweep box (every rest pose mirrors its command)
  yaml: |
    robot:
      anchors: [[-0.13, 0.24, 0.0], [0.13, 0.24, 0.0], [0.13, -0.24, 0.0], [-0.13, -0.24, 0.0]]
  key: sweeps.z
- case: reach share above 1
  yaml: "dataset: {reach_max_share: 1.5}"
  key: dataset.reach_max_share
- case: a mass of 1e-9 kg (a unit slip; the settler blamed the cables)
  yaml: "robot: {mass: 1.0e-9}"
  key: robot.mass, robot.inertia
- case: a time step of 1e-200 s (every settle ran out of its budget)
  yaml: "sim: {timestep: 1.0e-200, tendon_timeconst: 0.008}"
  key: sim.timestep, sim.max_steps
