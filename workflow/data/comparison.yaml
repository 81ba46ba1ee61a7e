# How each published number (reports/published.csv) is answered by a table the pipeline wrote.
# Keys: see cablefk.report.comparison. The first entry of a list answers the id; the others stand
# beside it as <id>@<variant>. Tolerances are in the published unit.
headline:   # rows shown in the README's headline table, in this order
  - nn_mae_position
  - nn_mae_position@improved
  - nn_mae_angle
  - nn_mae_angle@improved
  - tracking_max_error@paper_fk
  - tracking_max_error
  - tracking_max_error_pct
  - claim_unique_fk
  - claim_unique_fk@full_pose
  - claim_mlp_rbf_weak
  - claim_optimisation_slow
# Rows that state one error twice, in mm and in % of a reference length: where their verdicts
# differ, reports/comparison.md says why in one sentence (cablefk.report.comparison.same_quantity).
same_quantity:
  - [nn_mae_position, nn_error_position_pct]
  - [nn_mae_position@improved, nn_error_position_pct@improved]
  - [tracking_max_error, tracking_max_error_pct]
  - [tracking_max_error@paper_fk, tracking_max_error_pct@paper_fk]
specs:
  dataset_total:
    - variant: used
      source: reports/dataset_summary.csv
      where: {quantity: [split train, split test]}
      column: value
      agg: sum
      rel_tolerance: 0.1
      note: "samples used (train + test)"
    - variant: kept
      source: reports/dataset_summary.csv
      where: {quantity: "kept (converged, angles within limit)"}
      column: value
      rel_tolerance: 0.1
      note: "all samples kept in the reachable workspace (surplus marked spare)"
  dataset_train:
    source: reports/dataset_summary.csv
    where: {quantity: split train}
    column: value
    tolerance: 0
    note: "the brief's 35,000 (the paper: fewer than 35 thousand)"
  dataset_test:
    source: reports/dataset_summary.csv
    where: {quantity: split test}
    column: value
    rel_tolerance: 0.12
    note: "the paper says about 18 thousand and later about 20000"
  angle_limit:
    source: config:angle_limit_deg
    tolerance: 0
    note: "applied to the settled angles as a filter (eq. 5 itself is solved unbounded)"
  neurons_x:
    - variant: validation
      source: reports/nn_errors.csv
      where: {selection: validation, output: x, split: test}
      column: neurons
      tolerance: 0
      note: "raw lengths: the stopping rule's count on held-out training data, after the query budget"
    - variant: paper_rule
      source: reports/nn_errors.csv
      where: {selection: validation, output: x, split: test}
      column: paper_rule_neurons
      tolerance: 0
      note: "raw lengths: what the paper's 'lowest and closest' rule picks on the same held-out curves"
    - variant: improved
      source: reports/nn_errors.csv
      where: {selection: improved, output: x, split: test}
      column: neurons
      tolerance: 0
      note: "improved inputs: the stopping rule's count, after the query budget"
  neurons_y:
    - variant: validation
      source: reports/nn_errors.csv
      where: {selection: validation, output: y, split: test}
      column: neurons
      tolerance: 0
      note: "raw lengths: the stopping rule's count on held-out training data, after the query budget"
    - variant: paper_rule
      source: reports/nn_errors.csv
      where: {selection: validation, output: y, split: test}
      column: paper_rule_neurons
      tolerance: 0
      note: "raw lengths: what the paper's 'lowest and closest' rule picks on the same held-out curves"
    - variant: improved
      source: reports/nn_errors.csv
      where: {selection: improved, output: y, split: test}
      column: neurons
      tolerance: 0
      note: "improved inputs: the stopping rule's count, after the query budget"
  neurons_z:
    - variant: validation
      source: reports/nn_errors.csv
      where: {selection: validation, output: z, split: test}
      column: neurons
      tolerance: 0
      note: "raw lengths: the stopping rule's count on held-out training data, after the query budget"
    - variant: paper_rule
      source: reports/nn_errors.csv
      where: {selection: validation, output: z, split: test}
      column: paper_rule_neurons
      tolerance: 0
      note: "raw lengths: what the paper's 'lowest and closest' rule picks on the same held-out curves"
    - variant: improved
      source: reports/nn_errors.csv
      where: {selection: improved, output: z, split: test}
      column: neurons
      tolerance: 0
      note: "improved inputs: the stopping rule's count, after the query budget"
  neurons_gamma:
    - variant: validation
      source: reports/nn_errors.csv
      where: {selection: validation, output: gamma, split: test}
      column: neurons
      tolerance: 0
      note: "raw lengths: the stopping rule's count on held-out training data, after the query budget"
    - variant: paper_rule
      source: reports/nn_errors.csv
      where: {selection: validation, output: gamma, split: test}
      column: paper_rule_neurons
      tolerance: 0
      note: "raw lengths: what the paper's 'lowest and closest' rule picks on the same held-out curves"
    - variant: improved
      source: reports/nn_errors.csv
      where: {selection: improved, output: gamma, split: test}
      column: neurons
      tolerance: 0
      note: "improved inputs: the stopping rule's count, after the query budget"
  nn_mae_position:
    - variant: paper
      source: reports/nn_errors.csv
      where: {selection: paper, output: [x, y, z], split: test}
      column: mae
      agg: mean
      rel_tolerance: 0.5
      better: lower
      note: "paper recipe (raw lengths, paper neuron counts), mean of x, y, z test MAE"
    - variant: improved
      source: reports/nn_errors.csv
      where: {selection: improved, output: [x, y, z], split: test}
      column: mae
      agg: mean
      rel_tolerance: 0.5
      better: lower
      note: "our improved inputs (lengths + zero-angle trilateration), mean of x, y, z"
    - variant: exact
      source: reports/fk_exact.csv
      where: {domain: on manifold}
      column: exact_mae_xyz_mm
      rel_tolerance: 0.5
      better: lower
      exact_below: 0.001   # the table's step (1 um, cablefk.files.TABLE_RESOLUTION): exact by construction
      note: "the controller's model refined to the equilibrium (FKModel.solve), mean of x, y, z absolute error against eq. 5 multi-start, on-manifold cases of reports/fk_exact.csv"
  nn_mae_angle:
    - variant: paper
      source: reports/nn_errors.csv
      where: {selection: paper, output: [alpha, beta, gamma], split: test}
      column: mae
      agg: mean
      rel_tolerance: 0.5
      better: lower
      note: "paper recipe, mean of alpha, beta, gamma test MAE"
    - variant: improved
      source: reports/nn_errors.csv
      where: {selection: improved, output: [alpha, beta, gamma], split: test}
      column: mae
      agg: mean
      rel_tolerance: 0.5
      better: lower
      note: "our improved inputs, mean of alpha, beta, gamma"
  nn_error_position_pct:
    - variant: paper
      source: reports/nn_errors.csv
      where: {selection: paper, output: [x, y, z], split: test}
      column: mae_pct_extent
      agg: mean
      rel_tolerance: 0.5
      better: lower
      note: "MAE as % of each axis' extent of the kept dataset positions (the paper does not say)"
    - variant: improved
      source: reports/nn_errors.csv
      where: {selection: improved, output: [x, y, z], split: test}
      column: mae_pct_extent
      agg: mean
      rel_tolerance: 0.5
      better: lower
      note: "our improved inputs"
  nn_error_angle_pct:
    - variant: paper
      source: reports/nn_errors.csv
      where: {selection: paper, output: [alpha, beta, gamma], split: test}
      column: mae_pct_extent
      agg: mean
      rel_tolerance: 0.5
      better: lower
      note: "MAE as % of each angle's range in the kept dataset"
    - variant: improved
      source: reports/nn_errors.csv
      where: {selection: improved, output: [alpha, beta, gamma], split: test}
      column: mae_pct_extent
      agg: mean
      rel_tolerance: 0.5
      better: lower
      note: "our improved inputs"
  tracking_max_error:
    - variant: improved_fk
      source: reports/tracking.csv
      where: {case: closed_loop_fk}
      column: max_error_mm
      rel_tolerance: 0.5
      better: lower
      note: "true position vs helix, the controller's FK model (results/fk_model.json) as feedback, MuJoCo 6-DOF plant"
    - variant: paper_fk
      source: reports/tracking.csv
      where: {case: closed_loop_fk_paper}
      column: max_error_mm
      rel_tolerance: 0.5
      better: lower
      note: "the same loop with the paper-recipe FK model (see reports/tracking.md: completed, stop_reason)"
    - variant: perfect_feedback
      source: reports/tracking.csv
      where: {case: closed_loop_perfect}
      column: max_error_mm
      rel_tolerance: 0.5
      better: lower
      note: "the controller's own limit (true position as feedback)"
    - variant: exact_fk
      source: reports/tracking.csv
      where: {case: closed_loop_exact_fk}
      column: max_error_mm
      rel_tolerance: 0.5
      better: lower
      note_values:
        floor: {source: reports/tracking.csv, where: {case: closed_loop_exact_fk}, column: static_gap_max_mm}
      # Issue 11 asked for <= 0.4 mm; the static-gap floor measured since (how far the moving
      # EE gets from the rest pose of its own lengths) is above that, so no static FK can reach
      # it: the goal is the floor.
      goal: {source: reports/tracking.csv, where: {case: closed_loop_exact_fk}, column: static_gap_max_mm, op: "<=", text: "the static-gap floor"}
      note: "the exact FK (FKModel.solve) as feedback; static-gap floor {floor} mm (static_gap_max_mm, reports/tracking.csv: the moving EE's largest distance from the rest pose of its lengths, which no static FK sees)"
  tracking_max_error_pct:
    - variant: improved_fk
      source: reports/tracking.csv
      where: {case: closed_loop_fk}
      column: max_error_pct
      rel_tolerance: 0.5
      better: lower
      note: "% of the diagonal of the kept dataset's position box"
    - variant: paper_fk
      source: reports/tracking.csv
      where: {case: closed_loop_fk_paper}
      column: max_error_pct
      rel_tolerance: 0.5
      better: lower
      note: "the same loop with the paper-recipe FK model"
  pd_kp: {source: "config:control.kp", tolerance: 0, note: "read as 3.4 (Persian decimal 3/4)"}
  pd_kd: {source: "config:control.kd", tolerance: 0, note: "read as 0.1 (Persian decimal 0/1)"}
  ee_diameter_small: {source: "config:ee_size.small", scale: 1000, tolerance: 0}
  ee_diameter_large: {source: "config:ee_size.large", scale: 1000, tolerance: 0}
  ee_mass: {source: "config:robot.mass", tolerance: 0}
  ee_inertia_xx: {source: "config:robot.inertia.0", tolerance: 0}
  ee_inertia_yy: {source: "config:robot.inertia.1", tolerance: 0}
  ee_inertia_zz: {source: "config:robot.inertia.2", tolerance: 0}
  helix_coefficient: {source: "config:control.helix.coefficient", tolerance: 0}
  claim_unique_fk:
    - variant: position
      source: reports/uniqueness.csv
      where: {id: sets_unique_lowest_position}
      column: share_pct
      claim: {op: ">=", threshold: 99}
      note: "% of length sets whose lowest centre-of-mass position is unique"
    - variant: full_pose
      source: reports/uniqueness.csv
      where: {id: sets_unique_lowest}
      column: share_pct
      claim: {op: ">=", threshold: 99}
      note: "% of length sets whose lowest full pose is unique (neutral spins break it)"
  claim_settles_to_min_pe:
    - variant: position
      source: reports/uniqueness.csv
      where: {id: releases_at_lowest_position}
      column: share_pct
      claim: {op: ">=", threshold: 99}
      note: "% of MuJoCo releases that came to rest at the lowest COM position"
    - variant: full_pose
      source: reports/uniqueness.csv
      where: {id: releases_at_lowest}
      column: share_pct
      claim: {op: ">=", threshold: 99}
      note: "% of releases at rest at the lowest full pose"
  claim_small_ee_closer:
    source: reports/ee_size.csv
    column: max_error_mm
    agg: spearman
    against: diameter_mm
    claim: {op: ">=", threshold: 0.9}
    note: "rank correlation of open-loop path error with EE diameter"
  claim_mlp_rbf_weak:
    - variant: mlp
      source: reports/baselines.csv
      where: {method: "MLP (sklearn, tuned)"}
      column: [mae_x_mm, mae_y_mm, mae_z_mm]
      divide_by:
        source: reports/baselines.csv
        where: {method: LoLiMoT paper}
        column: [mae_x_mm, mae_y_mm, mae_z_mm]
      claim: {op: ">", threshold: 1}
      note: "MLP position MAE over the paper-count LoLiMoT's (> 1: the MLP is worse)"
    - variant: rbf
      source: reports/baselines.csv
      where: {method: "RBF kernel ridge (tuned)"}
      column: [mae_x_mm, mae_y_mm, mae_z_mm]
      divide_by:
        source: reports/baselines.csv
        where: {method: LoLiMoT paper}
        column: [mae_x_mm, mae_y_mm, mae_z_mm]
      claim: {op: ">", threshold: 1}
      note: "RBF position MAE over the paper-count LoLiMoT's (> 1: the RBF is worse)"
    - variant: mlp_vs_validation
      source: reports/baselines.csv
      where: {method: "MLP (sklearn, tuned)"}
      column: [mae_x_mm, mae_y_mm, mae_z_mm]
      divide_by:
        source: reports/baselines.csv
        where: {method: LoLiMoT validation}
        column: [mae_x_mm, mae_y_mm, mae_z_mm]
      claim: {op: ">", threshold: 1}
      note: "MLP position MAE over the rule-selected raw-length LoLiMoT's (> 1: the MLP is worse)"
    - variant: rbf_vs_validation
      source: reports/baselines.csv
      where: {method: "RBF kernel ridge (tuned)"}
      column: [mae_x_mm, mae_y_mm, mae_z_mm]
      divide_by:
        source: reports/baselines.csv
        where: {method: LoLiMoT validation}
        column: [mae_x_mm, mae_y_mm, mae_z_mm]
      claim: {op: ">", threshold: 1}
      note: "RBF position MAE over the rule-selected raw-length LoLiMoT's (> 1: the RBF is worse)"
    - variant: mlp_vs_improved
      source: reports/baselines.csv
      where: {method: "MLP (sklearn, tuned)"}
      column: [mae_x_mm, mae_y_mm, mae_z_mm]
      divide_by:
        source: reports/baselines.csv
        where: {method: LoLiMoT improved}
        column: [mae_x_mm, mae_y_mm, mae_z_mm]
      claim: {op: ">", threshold: 1}
      note: "MLP position MAE over the rule-selected improved-input LoLiMoT's (> 1: the MLP is worse)"
    - variant: rbf_vs_improved
      source: reports/baselines.csv
      where: {method: "RBF kernel ridge (tuned)"}
      column: [mae_x_mm, mae_y_mm, mae_z_mm]
      divide_by:
        source: reports/baselines.csv
        where: {method: LoLiMoT improved}
        column: [mae_x_mm, mae_y_mm, mae_z_mm]
      claim: {op: ">", threshold: 1}
      note: "RBF position MAE over the rule-selected improved-input LoLiMoT's (> 1: the RBF is worse)"
  claim_optimisation_slow:
    # The claim is about optimisation as such: the convex certificate is an optimisation of
    # eq. 5 (its relaxation, tight here, with a proof), so it answers the published id; the
    # paper's kind of optimisation (nonconvex multi-start) stands beside it.
    - variant: certified
      source: reports/performance_certify.csv
      where: {id: certify_single}
      column: median_ms
      times: {source: "config:control.rate", scale: 0.001}
      claim: {op: ">", threshold: 1}
      timing: "reports/performance.csv, certify_control_periods"
      note: "certified global eq. 5 query (convex relaxation + polish, cablefk.physics.certify) in control periods (> 1: too slow for the loop); it fits inside one period, so optimisation as such is not too slow, only the multi-start route the paper had in mind is (claim_optimisation_slow@eq5_multistart)"
    - variant: eq5_multistart
      source: reports/performance_fk_methods.csv
      where: {id: eq5_multistart}
      column: median_ms
      times: {source: "config:control.rate", scale: 0.001}
      claim: {op: ">", threshold: 1}
      timing: "reports/performance.csv, eq5_query_control_periods"
      note: "eq. 5 multi-start SLSQP query time in control periods (> 1: too slow for the loop)"
