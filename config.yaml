# cablefk: the paper's setup. SI units throughout (m, kg, s, rad unless a key says _deg).
# Every decision where the paper is ambiguous is explained in reports/assumptions.md.

figures:                # settings used only by the drawings (no table depends on them)
  example_position: [0.03, -0.04, 0.10]   # m, Fig. 1
  example_angles_deg: [10, -8, 15]        # alpha, beta, gamma in deg, Fig. 1
  home_position: [0.0, 0.0, 0.10]         # m, Fig. 8 (zero angles)
  settling:             # Figs. 2 and 6: releases of the physical model (speedup 1) at fixed cable lengths
    position: [0.02, -0.03, 0.08]  # m, zero-angle pose whose IK lengths are held
    releases: 5         # count, release poses (random, inside every cable length)
    release_offset: 0.04  # m, release COMs uniform in a cube of this half-width around the rest point
    release_angle_deg: 30 # deg, release angles uniform in +-this
    duration: 8.0       # s, simulated (physical) time per release

seed: 20261213          # root of every random draw (numpy Generator, spawned per use)
angle_limit_deg: 45     # reachable workspace: |alpha|, |beta|, |gamma| <= 45 deg (Sec. 3, eq. 5)

robot:
  # Table 1 in mm, converted to m. As printed:
  #   a1 = [-130, 240, 260]   a2 = [130, -240, 260]
  #   a3 = [-130, -240, 260]  a4 = [-130, -240, 260]   (a3 = a4: a corner is missing)
  # Erratum (docs/PAPER.md section 4): each anchor takes the xy sign pattern of its attachment,
  # so the cables do not cross: a 260 x 480 mm rectangle at z = 260 mm.
  anchors:
    - [-0.130,  0.240, 0.260]
    - [ 0.130,  0.240, 0.260]
    - [ 0.130, -0.240, 0.260]
    - [-0.130, -0.240, 0.260]
  attachments:          # b_i in the EE frame, relative to the centre of mass (printed values)
    - [-0.010,  0.010, 0.0]
    - [ 0.010,  0.010, 0.0]
    - [ 0.010, -0.010, 0.0]
    - [-0.010, -0.010, 0.0]
  mass: 0.6             # kg
  inertia: [0.008, 0.008, 0.005]   # Ixx, Iyy, Izz about the centre of mass, kg m^2
  gravity: 9.81         # m/s^2, along -z

sweeps:                 # IK layer sweeps (cablefk.data.sweeps): commanded COM at zero angles, IK lengths
  x: [-0.10, 0.10]      # m, commanded x range of every layer (anchors at x = +-0.13)
  y: [-0.20, 0.20]      # m, commanded y range (anchors at y = +-0.24)
  z: [-0.04, 0.22]      # m, lowest and highest layer (anchors at z = 0.26, the EE hangs below)
  spacing: [0.005, 0.005, 0.010]  # m, largest spacing between lines (x), along a line (y), between layers (z)
  line_axis: y          # lines run back and forth along y (the long side), stepping in x

sim:                    # MuJoCo model and settling (cablefk.physics.sim; its docstring explains each part)
  timestep: 0.004       # s, MuJoCo time step (also of the fictitious-mass settling model)
  integrator: implicitfast  # MuJoCo integrator; damping is integrated implicitly
  tendon_timeconst: 0.008   # s, tendon-limit solref time constant (MuJoCo needs >= 2 x timestep)
  tendon_dampratio: 1.0     # dimensionless, tendon-limit solref damping ratio
  tendon_solimp: [0.9999, 0.99999, 0.001]  # [d0, dwidth (dimensionless), width (m)]: stiff limit, stretch ~ (1 - d) g tc^2
  linear_damping: 3.6   # N s/m, free-joint translation damping of the physical model (Fig. 6, control plant)
  angular_damping: 0.042  # N m s/rad, free-joint rotation damping of the physical model
  relaxation_speedup: 400     # dimensionless, largest fictitious-mass factor s of the settling model
  relaxation_mode_limit: 0.6  # dimensionless, bound on sqrt(s) x fastest swing frequency x tendon_timeconst
  relaxation_damping_rate: 2.6  # 1/s, decay rate of the settling model's mass-proportional damping
  check_every: 8        # count, MuJoCo steps between two stopping tests
  max_steps: 4000       # count, step budget of one settle
  stop_displacement: 2.0e-4   # m, stopping test: COM moved less than this over a check window
  stop_rotation_deg: 0.05     # deg, stopping test: EE turned less than this over a check window
  stop_speed: 5.0e-4          # m/s (physical time), stopping test: COM speed below this
  stop_angular_speed_deg: 0.2 # deg/s (physical time), stopping test: angular speed below this
  refine: true          # Newton refinement of the rest pose to the exact KKT point of eq. 5 (true/false)
  refine_max_shift: 1.0e-3    # m, largest accepted COM move by the refinement
  refine_max_shift_deg: 1.0   # deg, largest accepted rotation by the refinement (strict minima only)
  max_start_overstretch: 0.005  # m, along a sweep, restart from rest if the previous pose overstretches a cable more

dataset:                # the settled dataset (cablefk.data.shards), results/dataset.parquet
  shards: 8             # count, Snakemake jobs the sweeps are split into (whole layers each)
  n_train: 35000        # count, kept samples in the train split (paper: "fewer than 35 thousand")
  n_test: 18000         # count, kept samples in the test split (paper: "about 18 thousand")
  max_samples: 1000000  # count, refuse sweeps that command more samples than this (the paper's sweeps: ~90,000)
  reach_far_m: 0.05     # m, a converged sample resting farther than this from its commanded point rests 'far' (the paper's robot: mean 8.5 mm, max 29 mm)
  reach_max_share: 0.1  # fraction, the merge stops the run when more converged samples rest far: the robot cannot hold the EE where the sweeps command it

statics:                # equilibrium solvers (cablefk.physics.statics): eq. 5 multi-start SLSQP, SOCPs
  starts: 16            # SLSQP starts per eq. 5 query (first level, the rest random), count
  start_angle_deg: 45   # random start angles uniform in +-this, deg (the paper's workspace)
  angle_bound_deg: null # eq. 5 bound on |alpha|,|beta|,|gamma|, deg; null = unbounded (physical rest pose)
  slsqp_ftol: 1.0e-12   # SLSQP tolerance on the objective (COM height), m
  slsqp_maxiter: 300    # SLSQP iterations per start, count
  feasibility_tol_m: 1.0e-9     # a local solution may exceed a cable length by this, m
  taut_tol_m: 1.0e-6            # a cable within this of its length counts as taut, m
  minima_tol_m: 1.0e-4          # two minima whose COMs and attachment points all lie within this are one, m
  minima_height_tol_m: 1.0e-7   # a second minimum within this height of the lowest ties with it, m
  socp_batch_size: 256          # samples stacked into one cvxpy problem when validating, count
  clarabel:             # Clarabel settings for every SOCP (interior point; horizontal accuracy ~ sqrt(gap))
    tol_gap_abs: 1.0e-12  # absolute duality gap, m (objective is a height)
    tol_gap_rel: 1.0e-12  # relative duality gap, dimensionless
    tol_feas: 1.0e-12     # primal/dual feasibility, m
    max_iter: 200         # interior-point iterations, count

lolimot:                # LoLiMoT FK models (cablefk.learn.lolimot, cablefk.learn.fk), docs/PAPER.md sec. 3
  k_sigma: 0.4          # validity width: sigma = k_sigma * rectangle extent per input, dimensionless (Nelles's toolbox default)
  min_samples_leaf: null  # fewest training samples in a new rectangle, count; null = inputs + 1
  ridge: 1.0e-10        # Tikhonov factor on local slopes, relative to the LLM's validity weight, dimensionless
  validation_fraction: 0.2  # share of the training split held out for neuron selection, dimensionless
  max_neurons: 400      # search cap per output, count: the stopping rule ends growth first (reports/nn_errors.md says if the cap binds)
  stop_window: 10       # stopping rule: look-back window, neurons (count)
  stop_min_rel_gain: 0.02  # stopping rule: stop once the last stop_window neurons lowered the best held-out RMSE by at most this, fraction
  query_neuron_budget: 900  # most neurons of the six outputs of a selected model, count: one FK query 3.7 us at 900 (3.6-5.1 us over runs on 2 cores, goal <= 5 us); 850 left beta at 0.37 deg MAE on hidden eq. 5 cases, 900 at 0.31 deg
  paper_neurons:        # neurons per output of the paper-faithful model, count (Sec. 3: x, y, z 10, gamma 6)
    x: 10
    y: 10
    z: 10
    alpha: 10           # not stated in the paper: assumed like the positions
    beta: 10            # not stated in the paper: assumed like the positions
    gamma: 6
  improved_features: trilateration+lengths  # inputs of the improved model: lengths | trilateration | trilateration+lengths
  improved_max_neurons: 400  # search cap per output of the improved model, count
  improved_k_sigma: [0.333]  # k_sigma values tried per output of the improved model (held-out choice; each value costs a full growth), dimensionless

baselines:              # models the paper dismissed, on the same split (reports/baselines.csv); budgets bounded so the tuning costs about what LoLiMoT's training does
  mlp_hidden: [[64, 64], [128, 128]]  # MLPRegressor hidden layer sizes tried, neurons per layer
  mlp_alpha: [1.0e-6]   # L2 penalties tried, dimensionless (standardised inputs and outputs)
  mlp_max_iter: 150     # Adam epochs at most per setting (early stopping on a 10 % split), count
  rbf_subset: 4000      # training samples used by the RBF kernel ridge model, count
  rbf_gamma: [1.0, 3.0, 10.0]  # RBF kernel widths tried, 1/(unit variance of standardised inputs)
  rbf_alpha: [1.0e-6, 1.0e-4]  # kernel ridge penalties tried, dimensionless
  eq5_samples: 40       # test samples solved by eq. 5 multi-start (the exact reference), count

learning_curves:        # ours: FK test error and training cost against training-set size (reports/learning_curves.md)
  sizes: [2000, 5000, 10000, 20000, 35000, 48000]  # training-set sizes, count (at most train + spare kept samples)
  outputs: [x, alpha]   # outputs fitted per size (a horizontal position and a tilt, the hardest of each kind for the improved inputs: keeps it cheap), names

offmanifold:            # FK model on lengths off the zero-angle IK manifold (what a controller commands)
  test_samples: 2000    # perturbed test samples settled with MuJoCo, count
  length_noise_m: 0.002 # std of the Gaussian perturbation of each cable length, m
  train_augment: true   # true: an 'augmented' model (the improved recipe plus perturbed, tilted, settled samples; stopped on the on-manifold held-out part) is the controller's (true/false)
  train_samples: 3000   # perturbed training samples settled when train_augment is true, count
  train_noise_max_m: 0.01  # training samples: noise std per cable drawn per sample uniform in [0, this], m
  train_tilt_deg: 15.0  # training samples: commanded angles uniform in +-this before IK, deg

exact_fk:               # exact FK report (rule fk_exact, cablefk.physics.exact): FKModel.solve against eq. 5 multi-start
  cases_per_domain: 100 # commanded test positions per domain (on manifold; 2, 5, 10 mm off; tilted; infeasible), each also solved by eq. 5 multi-start (~0.1 s), count

certify:                # certified lowest equilibria (cablefk.physics.certify; rules certificates, uniqueness_certificates, performance_certify)
  tol_m: 1.0e-7                 # a sample is certified when its pose's COM height lies within this of the proved lower bound, m (0.1 um)
  rank_tol: 1.0e-3              # the relaxed optimum is one rotation when its 2nd eigenvalue is below this fraction of the 1st, ratio (-)
  fit_tol_m: 1.0e-7             # a certified pose exceeds no cable length by more than this, m
  max_nodes: 2000               # branch-and-bound node budget per query (1 = the root relaxation only), count
  max_seconds: 10.0             # time budget per query, s
  position_tol_m: 1.0e-4        # the lowest COM position is unique when every pose as low lies within this of it, m (statics.minima_tol_m)

validation:             # convex check of every dataset sample (rule validation_equilibrium)
  position_tol_m: 5.0e-5        # goal: SOCP and simulator rest positions within this, m (0.05 mm)
  tension_tol_fraction: 0.01    # goal: every tension within this fraction of the weight m g, -
  backend: cvxpy                # SOCP path: cvxpy (documented, batched) or clarabel (direct)

uniqueness:             # the uniqueness study of the paper's claim C3 (rule uniqueness)
  n_length_sets: 500            # random kept dataset samples whose lengths are studied, count
  starts: 50                    # eq. 5 SLSQP starts per length set, count
  start_angle_deg: 180          # start angles uniform in +-this, deg (wider than the workspace, to look hard)
  releases: 10                  # simulated releases from random poses inside the workspace per set, count
  release_angle_deg: 45         # release angles uniform in +-this, deg (the workspace, angle_limit_deg)
  match_tol_m: 1.0e-4           # a rest pose within this of a minimum (COM, attachment points) is at it, m
  match_margin: 2.0             # a rest within this factor of match_tol_m (either side) is reported as a near-tie, ratio (-)

workspace:              # Figs. 4-5: shells of eq. 6 for one dataset sample
  example_row: null             # dataset row drawn; null = the all-taut kept sample nearest example_fraction
  example_fraction: [0.3, 0.3, 0.5]  # that point, per axis, as a fraction of the kept rest positions' box, -
  shell_cable: 1                # cable whose shell Fig. 4 draws (1-based, as in the paper)
  grid_points: 56               # grid points per axis of the 3-D intersection, count
  slice_points: 400             # grid points per axis of the vertical slice, count

benchmarks:             # sizes of every timing benchmark (the performance_* rules); no accuracy table reads them
  threads: 2                    # threads of every timing rule: at --cores 2 no other job runs beside one (the goals are for 2 cores), count
  settle_samples: 200           # consecutive sweep samples from the middle of the middle layer (performance_settle), count
  fk_methods_samples: 200       # kept dataset samples timed by every method (performance_fk_methods), count
  batch_repeats: 20             # repeats of the batched calls, their time is tiny (performance_fk_methods), count
  timing_repeats: 2000          # single-sample queries timed per model (performance_lolimot, baselines), count
  control_ticks: 20000          # control ticks timed without the plant (performance_control), count
  certify_samples: 300          # kept dataset samples certified one at a time and as a batch (performance_certify), count
  certify_eq5_samples: 100      # of those, solved by eq. 5 multi-start too, the ratio's reference (~0.1 s each), count
  certify_top_heavy_drop_m: 0.04  # the top-heavy variant timed by performance_certify: the robot with every attachment moved this far below the COM, m
  certify_top_heavy_samples: 20   # length sets of the top-heavy variant certified (branch and bound), count

control:                # PD helix tracking, the loop of Fig. 12 (cablefk.control), docs/PAPER.md sec. 4
  helix:                # desired path, eq. H: x = c t sin t + x0, y = c t cos t + y0, z = c t + z0
    coefficient: 0.05   # c, m/rad (the paper's 0.05)
    t_start: 0.0        # first helix parameter, rad (the apex of the cone)
    t_end: 2.4          # last helix parameter, rad: radius c t = 0.12 m, 1 cm inside the anchors' 0.13 m half-width (docs/PAPER.md sec. 8 item 1); the end stays 1 cm below the sweeps' top layer
    offset: [0.0, 0.0, 0.09]  # [x0, y0, z0] added to eq. H, m: z0 = 0.09 keeps every closed-loop angle < 41 deg (45 deg filter); the path's top z = 0.21 lies inside the sweeps (settled top layer ~0.219 there)
    duration: 20.0      # time from t_start to t_end, s (peak speed ~ 2 cm/s: quasi-static for the 1 Hz swing)
    time_law: quintic   # linear | quintic: rest to rest, zero velocity and acceleration at both ends
  rate: 125             # control rate, Hz (a whole number of sim.timestep per period: 8 ms = 2 x 4 ms)
  kp: 3.4               # proportional gain, 1/s (paper: 3.4; velocity command per metre of error)
  kd: 0.1               # derivative gain, dimensionless (paper: 0.1; velocity per m/s of error rate)
  feedforward: true     # add the desired velocity (secant to the next point) to the PD output, bool
  max_speed: 0.2        # bound on |Cartesian velocity command|, m/s; 0 = unbounded
  max_length_rate: 0.2  # bound on each cable's |length rate| (winch speed), m/s; 0 = unbounded
  min_length: 0.05      # shortest cable length the winches may command, m
  abort_error: 0.05     # stop a run when |desired - feedback position| exceeds this, m; 0 = never
  hold: 2.0             # time the loop keeps running at the path's end point, s
  settle_time: 1.0      # time the plant rests at the start lengths before the run, s
  plant_speed_limit: 5.0  # EE speed above which the simulation counts as blown up, m/s
  tension_limit: 200.0  # cable tension above which the cables fight each other (no pose fits the lengths), N (the weight is 5.9 N)
  overstretch_limit: 0.001  # cable stretched past its commanded length by more than this: no pose fits the lengths, m
  fight_time: 0.1       # stretch or tension must stay above its limit this long to stop the run, s (a cable snapping taut overshoots briefly)
  training_box_margin: 0.0  # commanded lengths may leave the FK training range by this much, m

ee_size:                # Fig. 3 and reports/ee_size.csv: open-loop helix error against EE diameter
  reference_diameter: 0.04  # diameter of the EE in the robot section (the paper's small EE), m
  diameters: [0.0, 0.02, 0.04, 0.06, 0.08, 0.10, 0.12]  # m; attachments b_i scale by diameter / reference_diameter, mass and inertia unchanged
  small: 0.04           # Fig. 3 bottom panel (the paper's small EE), m
  large: 0.10           # Fig. 3 top panel (the paper's large EE), m

emulated:               # emulated experiment (Figs. 15-16, reports/emulated_experiment.csv): every output is labelled "emulated"
  imperfections:        # magnitude of each imperfection; 0 = off (all 0: the nominal plant)
    cable_axial_stiffness: 2000.0  # cable EA, N (a 1 mm nylon line, E ~ 2.5 GPa: 0.5 mm stretch at 3 N over 0.3 m)
    cable_density: 0.01            # cable mass per length, kg/m (a chain of capsules joined by ball joints)
    cable_segments: 6              # capsules per cable, count
    cable_radius: 0.001            # capsule radius (for its inertia), m
    cable_joint_damping: 1.0e-3    # viscous damping of each chain ball joint, N m s/rad
    cable_joint_armature: 1.0e-5   # inertia added to each chain ball joint, kg m^2 (keeps the light links stable at sim.timestep)
    anchor_error: 0.002            # standard deviation of each anchor coordinate's error, m (seeded)
    encoder_resolution: 1.0e-4     # cable length per encoder count, m
    actuator_lag: 0.02             # first-order time constant of the winches, s
  points_box: [[-0.06, -0.10, 0.10], [0.09, 0.04, 0.20]]  # [lower, upper] corners of the Fig. 15 grid of commanded positions, m
  points_per_axis: [4, 4, 3]       # Fig. 15 grid points along x, y, z, count
  points_settle_time: 3.0          # time each Fig. 15 point rests before it is measured, s
