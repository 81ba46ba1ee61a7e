# Decisions where the paper (docs/PAPER.md) is ambiguous. Rendered into reports/assumptions.md with
# the current value of each config key. `measured` says where the decision's effect shows.
intro: >
  Every open question of docs/PAPER.md section 8 and every erratum, with what we decided, the config
  key that holds the decision (and the value this run used), and where its effect is measured.
  Change a key in config.yaml and `make reproduce` reruns only the rules that depend on it.
entries:
  - id: table1_anchors
    paper: "Sec. 4 (Table 1), erratum"
    question: "Printed a3 = a4 (a corner is missing) and a2 has the sign pattern of b3."
    decision: "Each anchor takes the xy sign pattern of its attachment: a 260 x 480 mm rectangle at z = 260 mm. The printed set is refused by Robot with a message pointing here."
    reason: "It is the only reading in which the cables do not cross and the home pose is symmetric; the alternative (keep a2, set a3 = (130, 240, 260)) crosses cables 2 and 3."
    keys: [robot.anchors]
    measured: "reports/table01_geometry.md (printed vs used)"
  - id: scale_mm
    paper: "Sec. 8 item 2"
    question: "Table 1 in mm gives a 0.26 x 0.48 x 0.26 m frame, which fits neither 'large workspace' nor '2 cm is acceptable'."
    decision: "Table 1 is read in mm as printed (m x 1e-3); the end-effector half-width is 10 mm."
    reason: "The printed unit says mm, and the 4 cm and 10 cm end-effector diameters only fit attachments of the order of 10 mm; reading cm would make a 20 cm end-effector."
    keys: [robot.attachments]
    measured: "reports/comparison.md (percent errors are relative to this workspace)"
  - id: frame
    paper: "Sec. 8 item 3"
    question: "Where the origin G is and whether z is up."
    decision: "z up, gravity along -z, origin on the floor below the centre of the anchor rectangle; anchors at z = 0.26 m, the end-effector hangs below them."
    reason: "The anchors have z = +260 mm, which only makes sense with z up and the EE below."
    keys: [robot.gravity]
    measured: "figures/fig08_robot_structure.png"
  - id: euler_order
    paper: "eq. 2, Sec. 3"
    question: "The order of the rotations (the printed matrix is damaged)."
    decision: "R = Rz(gamma) Ry(beta) Rx(alpha), fixed-axis X-Y-Z."
    reason: "It matches every surviving product term of the printed matrix; Rx Ry Rz and the transpose do not match rows 1 and 3 (tests/test_robot.py checks eq. 2 written out)."
    measured: "tests/test_robot.py"
  - id: signs_eq1_eq4_eq5
    paper: "Sec. 8 item 4"
    question: "Sign disagreements between eqs. 1 and 5; the direction of s_i in eq. 4; 'two-dimensional' c; the phi_j denominator of eq. 10."
    decision: "l_i = a_i - c - R b_i points from B_i to A_i; our Jacobian is J = -J_paper^T with dL/dt = J [v; omega]; c is a 3-D position; eq. 10 is normalised by the sum of the mu_j."
    reason: "These are the readings under which the equations are consistent with each other and with the geometry; tests check the Jacobian against finite differences."
    measured: "tests/test_robot.py"
  - id: eq5_objective
    paper: "eq. 5, Sec. 8 item 4"
    question: "The garbled objective min(arg_z(PE)) and whether the constraint ||l_i|| <= L_i allows slack cables."
    decision: "Minimise the height of the centre of mass subject to every cable no longer than its length (slack allowed)."
    reason: "That is the static equilibrium of a body on inextensible cables that can go slack: the text's own argument (a released EE settles at the lowest point)."
    measured: "reports/validation_equilibrium.md, reports/uniqueness.md"
  - id: simulation_model
    paper: "Sec. 2-1, Sec. 8 item 5"
    question: "The SimMechanics model: cables as chains of massive cylindrical elements, count varying with length; stiffness, damping, winch model and settling time unknown."
    decision: "The data come from a MuJoCo rigid end-effector on massless, inextensible, slack-able cables (one limited spatial tendon per cable, range [0, L_i]). Massive, elastic cables appear only in the emulated plant (cablefk.control.emulated)."
    reason: "The paper's data are quasi-static rest poses, which depend only on geometry, mass and which cables are taut; a massless-cable model gives those exactly (every sample is checked against the convex program), and the cable-mass effect is measured separately."
    keys: [sim.timestep, sim.tendon_timeconst, sim.linear_damping, sim.angular_damping]
    measured: "reports/validation_equilibrium.md; reports/emulated_experiment.md (cable_density row)"
  - id: settling
    paper: "Sec. 2-1 (Fig. 6), procedure step 4"
    question: "How long the model was left to settle and with what dissipation."
    decision: "Dynamic relaxation with fictitious masses (mass and inertia / s, gravity x s, so weight and tensions stay physical), mass-proportional damping, a stopping test on displacement, rotation and speed every check_every steps, then Newton refinement of the KKT conditions of eq. 5 for the taut set MuJoCo found; a refinement is accepted only at a local minimum."
    reason: "Only the rest pose matters; this reaches it in tens of steps instead of the thousands light viscous damping needs (reports/performance_settle.md), and the refinement removes the soft tendon limit's stretch."
    keys: [sim.relaxation_speedup, sim.relaxation_damping_rate, sim.check_every, sim.stop_displacement, sim.stop_rotation_deg, sim.stop_speed, sim.refine]
    measured: "reports/performance_settle.md; figures/fig06_settling.png"
  - id: sweeps
    paper: "Sec. 3, Sec. 8 item 7"
    question: "The layer-by-layer sweeps: bounds, spacing, commanded orientation, and whether IK used the b_i."
    decision: "One sweep per z layer, lines back and forth along y stepping in x, commanded angles zero, IK with the b_i (eq. 1); bounds chosen so that well over 53,000 samples survive the 45 deg filter and the helix lies inside."
    reason: "'Layer-by-layer linear motions' with IK 'assumed correct'; zero commanded angles is the only orientation a 4-cable robot cannot be told otherwise."
    keys: [sweeps.x, sweeps.y, sweeps.z, sweeps.spacing, sweeps.line_axis]
    measured: "reports/dataset_summary.md (commanded-to-settled shift, kept and dropped counts)"
  - id: data_split
    paper: "Sec. 3, Sec. 8 item 10"
    question: "35k + 18k > 50k; the test set is 'about 18 thousand' and later 'about 20000'."
    decision: "A seeded draw of n_train train and n_test test samples from the kept samples (the values below); the surplus is marked spare, the rest dropped; all stay in the dataset, flagged."
    reason: "The project's brief fixes the two counts; keeping every sample and its flag makes the counts auditable."
    keys: [dataset.n_train, dataset.n_test, seed]
    measured: "reports/dataset_summary.md; reports/comparison.md (dataset_* rows)"
  - id: angle_filter
    paper: "Sec. 3, eq. 5"
    question: "Whether the 45 deg bound constrains eq. 5 or filters the data."
    decision: "eq. 5 is solved unbounded (the physical rest pose); the 45 deg limit filters the settled samples."
    reason: "An optimum that sits on an artificial angle bound is not an equilibrium of the robot; filtering keeps the data physical and still limits the workspace as the paper says."
    keys: [angle_limit_deg, statics.angle_bound_deg]
    measured: "reports/dataset_summary.md (dropped by the angle filter)"
  - id: neutral_equilibria
    paper: "Sec. 2-1 (claim C3)"
    question: "The paper claims a unique FK solution."
    decision: "Reported as found: the centre-of-mass position is unique, but when only a diagonal pair of cables is taut the EE can spin about the line through them at no height cost, so the angles are not set by the lengths. Such samples keep the angle reached by continuation and are flagged neutral where detected."
    reason: "The paper's robot has its attachments in the COM plane, symmetric about the COM; the spin is a real family of equilibria, not a numerical artefact."
    measured: "reports/uniqueness.md; reports/comparison.md (claim_unique_fk rows)"
  - id: tensions
    paper: "eq. 5 (multipliers)"
    question: "With 4 taut cables the fixed-orientation duals are not unique."
    decision: "Tensions from the static force and moment balance at the rest pose (minimum norm when statically indeterminate); the raw duals are kept beside them."
    reason: "The moment balance picks the physical tensions; the duals of the fixed-orientation program only balance forces."
    keys: [validation.tension_tol_fraction]
    measured: "reports/validation_equilibrium.md"
  - id: uniqueness_setup
    paper: "Sec. 2-1, Fig. 5"
    question: "How to test 'the FK solution is unique'."
    decision: "Random kept length sets, many eq. 5 starts each over a range wider than the workspace, minima compared by COM and attachment points; several MuJoCo releases per set from random poses inside the workspace (counts and ranges below)."
    reason: "Starts wider than the workspace look hard for other minima; comparing attachment points counts statically identical poses once."
    keys: [uniqueness.n_length_sets, uniqueness.starts, uniqueness.start_angle_deg, uniqueness.releases, uniqueness.match_tol_m]
    measured: "reports/uniqueness.md"
  - id: uniqueness_margins
    paper: "Sec. 2-1 ('comes to rest at the minimum of potential energy')"
    question: "When is a release 'at the lowest pose', if two minima tie in height, or a rest lies near the match tolerance?"
    decision: "A release is at the lowest when it rests at any minimum tied in height with the lowest (within statics.minima_height_tol_m); such sets and their releases are counted apart as near-ties (sets_tied_lowest, releases_at_tied_lowest). A rest whose distance to a minimum lies within a factor uniqueness.match_margin of uniqueness.match_tol_m is counted as usual and reported as a near-tie (releases_near_match_tol)."
    reason: "Tied minima differ in height by solver noise (1e-14 m), so which one is 'the lowest' flips under a 1e-12 change of an input; both are at the minimum of potential energy, which is what the claim says. Margins far from the measured distances (rests at 1e-9 m, other minima mm away) keep the counts byte-stable; the near-tie rows show any case that is not."
    keys: [statics.minima_height_tol_m, uniqueness.match_tol_m, uniqueness.match_margin]
    measured: "reports/uniqueness.md (near-tie rows); `make verify` (counts exact)"
  - id: certified_statics
    paper: "eq. 5, claim C3, 'optimisation is too slow' (Abstract, Sec. 1)"
    question: "Every equilibrium the pipeline reports (MuJoCo settling, eq. 5 multi-start, the exact FK) is the lowest one found, not one proved lowest: what does a certificate guarantee?"
    decision: "cablefk.physics.certify relaxes R in SO(3) of eq. 5 to its convex hull (a 4x4 LMI, Saunderson, Parrilo & Willsky 2015) and solves the SOCP + SDP with Clarabel; the pose read off its optimum is polished by the exact FK. The lower bound comes from the dual side, with the dual point projected onto its cone and the primal residual bounded over a box that holds every feasible pose, so it is a bound whatever the solver's tolerances (up to one dot product's rounding, ~1e-15 m). Certified: the pose fits its lengths within certify.fit_tol_m and its height lies within certify.tol_m of that bound. Where the root gap is larger (attachments above or below the COM), best-first branch and bound over boxes of the quaternion hemisphere w >= 0 (lifted [1 q'; q Q] >= 0 with McCormick cuts) closes it within the node and time budgets, else the answer is 'uncertified' with its gap. 'tied': the height is proved but the relaxation's optimum is not one rotation (second eigenvalue above certify.rank_tol of the first) or the polished minimum is neutral. The COM position is certified unique when every relaxed pose no higher than the certified one lies within certify.position_tol_m of it (four more programs)."
    reason: "A convex relaxation that is tight on a hanging robot gives a proof in about a millisecond, cheaper than the multi-start search it replaces; 0.1 um is ten times the exact FK's own accuracy goal and a hundred times the interior-point noise of the bound (1e-9 m). Rank one is judged at 1e-3 because the solver stops within 1e-9 of the optimal face: a unique optimum gives ratios of 1e-8, a two-rotation face 1e-2 or more."
    keys: [certify.tol_m, certify.rank_tol, certify.fit_tol_m, certify.max_nodes, certify.max_seconds, certify.position_tol_m]
    measured: "reports/certificates.md, reports/uniqueness_certificates.md, reports/fk_exact.md (certified_pct_of_answered), reports/performance_certify.md, figures/performance_certificates.png; reports/comparison.md (claim_optimisation_slow)"
  - id: shell_centre
    paper: "eq. 6, Fig. 4"
    question: "The centre (x_i0, y_i0, z_i0) and b of eq. 6."
    decision: "The centre is the anchor a_i and b is |b_i|: the COM of a body hanging on one taut cable lies between L - |b| and L + |b| from the anchor."
    reason: "The only reading in which eq. 6 describes the workspace of one cable."
    keys: [workspace.shell_cable]
    measured: "figures/fig04_cable_shell.png; reports/uniqueness.md (outer-shell lower bound)"
  - id: helix
    paper: "Sec. 2-1 eq. H, Sec. 8 item 1"
    question: "t range, units, start point, speed and timing of the spiral."
    decision: "Metres and radians; t from t_start to t_end; the spiral is shifted up by the offset so the EE stays within the 45 deg workspace; a quintic rest-to-rest time law over the duration, then a hold."
    reason: "With Table 1 in mm the radius 0.05 t fits inside the anchors only for t < 2.6 rad; z = 0.05 t from the floor would tilt the EE past 45 deg near the start."
    keys: [control.helix.coefficient, control.helix.t_start, control.helix.t_end, control.helix.offset, control.helix.duration, control.helix.time_law]
    measured: "reports/tracking.md; figures/fig14_path_3d.png"
  - id: pd_loop
    paper: "Sec. 4, Sec. 8 items 11-12"
    question: "The wiring of the PD loop, gain units, derivative, sample time, feedforward, and J vs J^T."
    decision: "v = v_ff + kp e + kd de/dt (kp in 1/s, kd dimensionless, de/dt a backward difference), Ldot = J_pm(c_hat) v with the point-mass Jacobian at the estimated position (n x 3, rows e_i), integrated by Euler and commanded to the 6-DOF plant every control period."
    reason: "The text feeds back the NN position and maps a Cartesian command through the point-mass Jacobian; 3.4 and 0.1 are the Persian decimals 3/4 and 0/1 (kd = 0 would not be PD)."
    keys: [control.kp, control.kd, control.feedforward, control.rate, control.max_speed, control.max_length_rate]
    measured: "reports/tracking.md (closed_loop_perfect is the controller's own limit)"
  - id: ee_size
    paper: "Sec. 2-1 (Fig. 3), Sec. 8 item 6"
    question: "How the EE diameter (4 cm, 10 cm) enters the model, and which EE made the data."
    decision: "The config robot (attachments on the +-10 mm square, a 28 mm circle) is the paper's small 4 cm EE, whose body is taken as larger than its attachment circle; an EE of diameter d has attachments b_i d / reference_diameter on the same square, with the same mass and inertia; the dataset uses the config robot."
    reason: "All b_i have z = 0, so the diameter can only change the attachment radius; mass and inertia are not given per EE."
    keys: [ee_size.reference_diameter, ee_size.small, ee_size.large, ee_size.diameters]
    measured: "reports/ee_size.md; figures/fig03_ee_size.png"
  - id: percent_errors
    paper: "Sec. 6, Sec. 8 item 9"
    question: "What 0.4 % and 4 % are percentages of; MAE vs RMSE."
    decision: "Network errors: MAE as % of each output's extent in the kept dataset; tracking error: % of the diagonal of the kept dataset's position box. MAE is the headline (the text), RMSE is in Fig. 11 (the caption)."
    reason: "The paper does not say; the workspace the model was trained on is the natural reference."
    measured: "reports/nn_errors.md; reports/tracking.md"
  - id: emulated_experiment
    paper: "Sec. 5, Sec. 8 item 13"
    question: "The hardware experiment (encoder resolution, reference lengths, results): no number is given and the hardware is not here."
    decision: "Not reproducible here. Stand-in, labelled emulated everywhere: a plant with elastic cables, massive cables (chains of capsules on ball joints), anchor position errors, encoder quantisation and actuator lag, each set in config; each imperfection's cost measured alone and together."
    reason: "It is the closest honest test of how the FK model copes with a robot it was not trained on."
    keys: [emulated.imperfections.cable_axial_stiffness, emulated.imperfections.cable_density, emulated.imperfections.anchor_error, emulated.imperfections.encoder_resolution, emulated.imperfections.actuator_lag]
    measured: "reports/emulated_experiment.md; figures/fig15_sim_vs_emulated.png, fig16_emulated_tracking_errors.png"
  - id: external_forces
    paper: "English abstract, Sec. 8 item 14"
    question: "The abstract claims external forces are taken into account; none but gravity is specified."
    decision: "Gravity is the only external force."
    reason: "No other force is given anywhere in the paper."
    keys: [robot.gravity]
    measured: "-"
  - id: lolimot_paper_neurons
    paper: "Sec. 3, Fig. 11, Sec. 8 item 8"
    question: "Neuron counts for alpha and beta are not stated (x, y, z 10; gamma 6)."
    decision: "alpha and beta get 10 neurons, like the positions."
    reason: "Both are tilts driven by the position offset, the same kind of map as x and y; gamma (the spin) is the one the paper singles out with 6."
    keys: [lolimot.paper_neurons]
    measured: "reports/nn_errors.md (selection paper)"
  - id: lolimot_algorithm
    paper: "Sec. 3 eqs. 7-11, Sec. 8 item 8"
    question: "The sigma factor, the error that picks the worst local model, input normalisation, stopping rule."
    decision: "Nelles's algorithm: the first model covers the data's bounding box; sigma = k_sigma x the rectangle's extent per input; the worst model is the one with the largest validity-weighted squared error; each trial halves it along one input and the split that lowers the global error most is kept; only the two new local models are re-estimated; inputs are scaled to the unit box internally."
    reason: "k_sigma = 0.4 is the default of Nelles's own toolbox (extent / 2.5); the unit-box scaling makes the model independent of input units (tested)."
    keys: [lolimot.k_sigma, lolimot.min_samples_leaf, lolimot.ridge]
    measured: "reports/nn_errors.md; figures/fig11_rmse_vs_neurons.png"
  - id: neuron_selection
    paper: "Sec. 3 ('trial and error until train and test errors were lowest and closest')"
    question: "How many neurons per output; choosing the count on the test set would leak it, and the paper states no rule beyond that sentence."
    decision: "Three counts, all reported: the paper's counts (the paper-faithful model); a stopping rule on a seeded held-out share of the training split (never the test split): grow each output until the last stop_window neurons lowered the best held-out RMSE by at most stop_min_rel_gain, keep the fewest neurons within that fraction of the held-out minimum, with a search cap (max_neurons) that reports/nn_errors.md flags if it ever binds; and, for comparison, the paper's rule as we read it on the same held-out curves (the count minimising held-out RMSE plus its gap to the training RMSE, column paper_rule_neurons)."
    reason: "LoLiMoT grows one neuron per split, so one growth gives the held-out error of every count and the rule costs no refits; a relative gain over a window ignores single noisy steps. The paper's sentence has no threshold, and with the test set replaced by held-out data its 'closest' term favours small counts."
    keys: [lolimot.validation_fraction, lolimot.max_neurons, lolimot.stop_window, lolimot.stop_min_rel_gain]
    measured: "reports/nn_errors.md (rule_neurons, paper_rule_neurons, grown, cap_binds); figures/fig11_rmse_vs_neurons.png"
  - id: query_neuron_budget
    paper: "(extension; the FK query goal <= 5 us)"
    question: "The rule's counts can exceed what one control-loop FK query may cost."
    decision: "The selected models keep the rule's counts trimmed to query_neuron_budget neurons over the six outputs: while over budget, drop one neuron from the output whose held-out RMSE rises least relative to its value at the rule's count. The budget is a count, set from the query time measured on this machine (with the improved inputs 2.6 us at 600 neurons and 3.6 us at 900 on the shared 2-core machine, 4.8 us at 900 under heavy load, 3.7-5.1 us at 900 on an idle machine; at 800 and 850 the greedy trim takes beta's neurons and its MAE on hidden zero-angle cases solved by eq. 5 is 0.44 and 0.37 deg, at 900 0.31 deg), so the models do not depend on timing noise."
    reason: "Query time grows linearly with the total neuron count; a count keeps the training deterministic, and reports/performance.md checks the measured time against the goal in every run."
    keys: [lolimot.query_neuron_budget]
    measured: "reports/performance.md (fk_single_us); reports/performance_lolimot.md; reports/baselines.md (improved, rule counts)"
  - id: improved_inputs
    paper: "(extension)"
    question: "The paper's recipe (raw lengths) gives errors of millimetres to centimetres."
    decision: "An improved model, beside the paper's and never replacing it: inputs are the lengths plus the position trilaterated at zero angles (closed form, any number of cables), k_sigma chosen per output on held-out data from improved_k_sigma (one value, 1/3 as in Nelles's book, by default: every value tried costs a full growth), counts by the stopping rule within the query budget. It is the controller's model (results/fk_model.json) because it has the lower held-out error."
    reason: "The trilateration carries most of the position; the network then learns the static shift, which is small and smooth."
    keys: [lolimot.improved_features, lolimot.improved_max_neurons, lolimot.improved_k_sigma, lolimot.query_neuron_budget]
    measured: "reports/nn_errors.md (selection improved); reports/tracking.md"
  - id: off_manifold
    paper: "(extension)"
    question: "The training lengths lie on the 3-D set that zero-angle IK produces; a controller commands lengths off it."
    decision: "A seeded test set of lengths perturbed by Gaussian noise and settled in MuJoCo; training the controller's model (an 'augmented' copy of the improved recipe; results/fk_models/improved.json keeps the dataset only) on settled perturbed and tilted commands as well is on (offmanifold.train_augment); the paper-faithful and validation models never get them."
    reason: "The exact FK (FKModel.solve) starts from the controller model's estimate, which must land in the right basin of eq. 5 off the manifold; the paper recipe stays the paper's."
    keys: [offmanifold.length_noise_m, offmanifold.train_augment, offmanifold.train_samples]
    measured: "reports/offmanifold.md"
  - id: baselines
    paper: "Sec. 3 (claim C4)"
    question: "How the MLP and RBF networks the paper dismissed were set up, and against which LoLiMoT they are judged."
    decision: "One standardised multi-output MLP (Adam, early stopping) and RBF kernel ridge on a random training subset, each tuned over a small, bounded grid on the same held-out data as LoLiMoT (grid sizes, epochs and subset in the config; their wall time in reports/performance_baselines.md, of the order of LoLiMoT's training). The claim is judged three times: against the paper-count LoLiMoT (the replica's verdict) and against the rule-selected raw-length and improved-input models."
    reason: "A fair test of 'weak training power' needs each model tuned with a comparable budget, and LoLiMoT selected as carefully as the baselines."
    keys: [baselines.mlp_hidden, baselines.mlp_alpha, baselines.mlp_max_iter, baselines.rbf_subset, baselines.rbf_gamma, baselines.rbf_alpha]
    measured: "reports/baselines.md; reports/performance_baselines.md; reports/comparison.md (claim_mlp_rbf_weak rows)"
  - id: learning_curves
    paper: "(extension)"
    question: "How much data the method needs and how its training cost grows."
    decision: "Nested training sets (the first n of one seeded permutation of the train split and the spare samples), the paper recipe and the improved inputs with the stopping rule, a few outputs (by default x and alpha, the hardest position and angle for the improved inputs) to keep it cheap; test error on the fixed test split, fit time per output and growth time per neuron."
    reason: "Nested sets and a fixed test split isolate the effect of the training-set size."
    keys: [learning_curves.sizes, learning_curves.outputs]
    measured: "reports/learning_curves.md; reports/performance_learning_curves.md; figures/ext_learning_curves.png; figures/performance_learning_curves.png"
  - id: exact_fk_domains
    paper: "Sec. 3 (the NN replaces optimisation), issue 11"
    question: "The paper's FK is learned on zero-angle IK lengths only; which lengths must the FK answer, and how exactly?"
    decision: "FKModel.solve refines the learned estimate to the lowest equilibrium of eq. 5 (damped Newton on the KKT conditions from the estimate and the settler's level start, and from four tilted starts where those two do not reach the same minimum within a trust radius of the estimate; statuses exact / neutral / infeasible / failed; infeasible is proved, by the outer balls of eq. 6 or, where they meet, by a covering of the rotations). The controller's model (the improved recipe, grown and stopped on the same on-manifold held-out part, so the harder off-manifold samples do not end its growth early) is trained with settled samples of perturbed (noise std uniform up to offmanifold.train_noise_max_m per cable) and tilted (angles up to offmanifold.train_tilt_deg) commands added; the paper-recipe models keep the paper's data. Test domains: on the manifold, 2 / 5 / 10 mm Gaussian noise per cable, commands tilted up to 15 deg, lengths scaled by 0.1-0.3 (infeasible)."
    reason: "Encoders, anchor errors and a controller's commands give lengths off the 3-D manifold the paper trained on; a warm-started local solve is exact there and still fast, and a guard of several starts keeps it in the lowest basin (two minima 60 deg apart exist for robots with attachments off the centre-of-mass plane)."
    keys: [offmanifold.train_augment, offmanifold.train_noise_max_m, offmanifold.train_tilt_deg, exact_fk.cases_per_domain]
    measured: "reports/fk_exact.md, figures/ext_fk_exact.png, reports/tracking.md (closed_loop_exact_fk)"
  - id: written_resolution
    paper: "(reproduction, issue 13)"
    question: "At what resolution are numbers written, and how are near-ties classified, so that a rebuild on another CPU (the same lock) writes the same bytes although solvers stop on tolerances and floating-point order differs?"
    decision: "Every float is written at 7 significant digits and at its unit's step (cablefk.files.UNIT_RESOLUTION, 100 times finer than the verify tolerance). Quantities whose solver is noisier than that step are written at a resolution of their own, above the solver's noise and below the goal they are judged against, all in one table (cablefk.files.TABLE_RESOLUTION): the exact FK's errors against the eq. 5 SLSQP reference in 1 um / 0.01 deg steps and the learned estimate's in 10 um / 0.1 deg (reports/fk_exact.csv); the SOCP validation's distances in 10 um, tensions in 1 mN (goals 50 um and 59 mN); the baselines in 1e-5 mm / 1e-4 deg / 1e-4 of the reference; the off-manifold errors in 1e-4 mm / 1e-3 deg; the uniqueness distances and gaps in 1 um. Their verify tolerances are two steps. Classifications get a margin: angle errors are compared only where the orientation is unique (not where the exact FK answers neutral; the reference's own tie flag flips with summation order in nearly flat valleys and is only recorded); a start ends at the lowest minimum when it ends at any minimum tied in height with it, and a gap below the height tolerance is a tie, written 0; where the tied minima share the lowest COM they are samples of one continuous family (their number depends on noise: 6 or 5 in one set with one or two BLAS threads), so a release is at the lowest when its COM is, and its near-tie test uses the COM distance; a cable's taut state is disputed only where the method that calls it slack meets more than 1 mN (cablefk.report.validation.DISPUTE_N) from the other. Figures place solver output at a resolution of its own as well (fig. 5: markers at 10 um, the slice at 0.1 mm; the exact-FK figure at the table's steps), and timings are drawn only in figures named performance_* (the learning curves' fit times), which are never compared. Figures of simulated trajectories (figs. 3, 13, 14, 16) are a known limit: the simulation amplifies noise (a 1e-12 m anchor change moves the open-loop path by 2e-7 m), so their pixels may differ on another CPU; make verify lists them as sensitive and their tables, compared within tolerance, are the check."
    reason: "Measured on an AMD EPYC against an Intel Xeon with the same lock: the SLSQP reference moved by 1e-5 mm and 1e-3 deg, the SOCP by 2.4 um and 1e-5 N, settled MuJoCo poses by 1e-6 deg; tied minima swapped order, and cables carrying under 1e-4 N crossed the 1 um taut threshold. A value written finer than its noise, or a count read off a threshold inside it, then differs in bytes though nothing physical changed. Rounding cannot make a byte flip impossible (a value near a rounding boundary still flips, in about noise / step of the values), so the step is chosen at least 10 to 100 times above the noise; polishing the eq. 5 reference with the exact FK's Newton steps would remove its noise but make the reference depend on the code it checks."
    keys: [statics.slsqp_ftol, statics.taut_tol_m, statics.minima_height_tol_m, validation.position_tol_m, validation.tension_tol_fraction]
    measured: "reports/fk_exact.md, reports/uniqueness.md, reports/validation_equilibrium.md, reports/baselines.md, reports/offmanifold.md, workflow/data/tolerances.yaml; tests/test_pipeline.py (a 1e-12 perturbation of an anchor changes no byte of these tables)"
  - id: learned_fk_domain
    paper: "(extension, issue 23)"
    question: "When is an answer of the learned FK (FKModel.predict) one the model cannot vouch for, so that the CLI, the controller's log and a user see a flag instead of a confident number?"
    decision: "FKModel.predict_checked / FKModel.domain flag three things on every query (cablefk.learn.domain.Domain): (1) outside_box, some input outside the range it took over the training data (the lengths, or the trilaterated position for the trilateration-only features); (2) infeasible, the outer balls of eq. 6 (radius L_i + |b_i| about anchor a_i) do not meet (cablefk.physics.balls.lowest_point_in_balls), so no pose has the lengths; (3) far, the distance to the training set measured as the IK residual of the answer, max_i |L_i - IK_i(predicted pose)|, above a threshold calibrated per model when it is trained: 1.5 times the largest residual over its own training lengths (with the off-manifold samples for the augmented model), at least 0.1 mm (cablefk.learn.domain.RESIDUAL_MARGIN, RESIDUAL_FLOOR). The default `cablefk fk` prints the flags and exits 3 (extrapolated) or 4 (infeasible); the control loop's logs carry a per-tick `extrapolated` column for estimate feedback. predict still returns raw numbers; its one-sample fast path refuses non-positive lengths (in the compiled query, one compare per length)."
    reason: "The box alone misses lengths inside the box but off the 3-D manifold the model was fitted on (one cable 20 mm short of its neighbours); a distance in the features' space would need the training set in the model file. The IK residual needs only the robot the file already holds: a settled pose keeps its taut cables at their lengths, so on training data the residual is the model error, and off the data it grows with the distance from it; the threshold comes from the model's own training residuals, so it adapts to the model's accuracy, and the floor keeps a near-exact model from flagging 0.1 mm of encoder resolution. The ball test is necessary for any pose, exact and closed form. Lengths in mm (300 310 290 300) are outside the box and far; 0.1 0.3 0.1 0.3 are infeasible."
    measured: "tests/test_domain.py; reports/performance_lolimot.md (length_check_us, predict_checked_us)"
  - id: sweep_reach
    paper: "(extension, issue 23)"
    question: "The sweeps command zero-angle IK points; how far from them may the EE come to rest before the dataset no longer describes the workspace that was asked for?"
    decision: "reports/dataset_summary.md reports the distance of every converged sample's rest position from its commanded point (median, 95th percentile, max, and the count and share beyond dataset.reach_far_m). The merge (rule dataset_merge, cablefk.data.dataset.check_reach) stops the run, naming robot and sweeps, when more than dataset.reach_max_share of the converged samples rest farther than dataset.reach_far_m; at parse time a sweep box whose top is not below the anchors (plus the attachments' reach) is refused (cablefk.checks.sweeps_below_the_anchors)."
    reason: "On the paper's robot the rest poses lie 8.5 mm from their commands on average and 29 mm at most (the static shift the model learns), so 50 mm is well above any honest shift; a robot whose anchors sit below the sweep box settles every sample converged and taut, but as the mirror image of its command 100-220 mm away, and every later check (the helix inside the commanded box) passes. A share of 10 % leaves room for the edge of a workspace where a few commands cannot be held, and both are keys so a study of such edges can raise them."
    keys: [dataset.reach_far_m, dataset.reach_max_share]
    measured: "reports/dataset_summary.md; tests/test_refusals.py"
