# How close a rebuilt output must be to the committed one for `make verify` (and for the smoke
# references of `make test`) to call it reproduced. Read by cablefk.report.verify.
#
# A cell is within tolerance when |ours - committed| <= atol + rtol * |committed|, or, for an
# `exact` quantity, when both are equal (as numbers, or as text for text cells). NaN equals NaN
# only. The tolerance of a cell is the first that applies of:
#   1. files.<glob>.columns, then files.<glob>.rows (a column name, then a row whose key
#      matches a regex);
#   2. exact_columns (counts, flags, labels);
#   3. units.<unit>: the unit read off the column's name (its last word that is a unit:
#      `max_error_mm` -> mm, `tension_max_pct_of_weight` -> pct) or, in long tables, the
#      row's `unit` column;
#   4. default.
# Tables are written (cablefk.files.SIGNIFICANT_DIGITS, UNIT_RESOLUTION) at least 100 times
# finer than these tolerances (tests/test_verify.py checks it), so rounding at writing never
# uses a tolerance up; the tolerances in turn are far below anything the reports claim (the
# finest physical tolerance of the study is the dataset validation's 0.05 mm).
# Exception: a quantity whose solver is noisier than its unit's step is written at a coarser
# resolution of its own (cablefk.files.TABLE_RESOLUTION, per table; the reasons there and in
# reports/assumptions.md, written_resolution), above the solver's noise so that noise rarely
# flips a written digit; its tolerance below (files.<table>.units / columns / rows) is at least
# two of those steps (tests/test_verify.py checks it): a flip at a rounding boundary moves the
# written value by one step.

# Any number without a more specific tolerance: relative 1e-5 (floating-point order on another
# CPU moves the last of 16 digits, iterative solvers stopping one iteration apart the 10th).
default: {rtol: 1.0e-5, atol: 1.0e-12}

# Per unit. atol covers quantities that are zero up to solver noise (a tie's height gap, a
# median SOCP residual): rounded at writing to UNIT_RESOLUTION, they sit at that resolution.
units:
  mm: {rtol: 1.0e-5, atol: 1.0e-4}    # 0.1 um: 500 x below the 0.05 mm validation tolerance
  m: {rtol: 1.0e-5, atol: 1.0e-7}     # the same 0.1 um
  um: {rtol: 1.0e-5, atol: 1.0e-1}    # the same 0.1 um
  deg: {rtol: 1.0e-5, atol: 1.0e-4}   # 1e-4 deg: 0.2 um of attachment motion at 0.1 m
  rad: {rtol: 1.0e-5, atol: 1.0e-6}   # the same, in rad
  pct: {rtol: 1.0e-5, atol: 1.0e-4}   # percentage points: 1e-4 %
  "%": {rtol: 1.0e-5, atol: 1.0e-4}
  n: {rtol: 1.0e-5, atol: 1.0e-3}     # N: 1 mN, 50 x below the validation's 1 % of the EE weight
  rel: {rtol: 1.0e-5, atol: 1.0e-5}   # ratio to a reference (mae_rel_paper): 1e-4 mm of 20 mm
  "-": {rtol: 1.0e-5, atol: 1.0e-7}   # a dimensionless residual; its goal is 1e-6 or coarser
  # The settling loop's mean iteration count: each sample stops on a convergence threshold,
  # and a 1e-12 change of an input moves single samples by a step or two (measured: mean
  # 48.25 -> 48.44 steps on the smoke run). Written in whole steps.
  steps: {rtol: 2.0e-2, atol: 1.0}
  samples: exact                      # counts of samples
  sweeps: exact

# Counts and flags (text cells are always compared exactly): a rebuild that changes one changed a classification (the margins
# that keep them stable are in reports/assumptions.md).
exact_columns: '^(n|n_\w+|count|samples|converged|failed|queries|neurons\w*|socp_optimal|failing|completed|meets_goal)$'

# Timings, and every number computed from one, live only in files whose name says so. They
# are listed, never compared: a rebuild on another machine (or the same one, busy) moves them.
timing:
  files:
    - "reports/performance*"
    - "results/performance*"
    - "reports/provenance.json"
    - "reports/full_rebuild.json"
    - "reports/report.html"
    - "figures/performance*"       # figures of timings (the learning curves' fit times)
    - "results/performance*"      # intermediate timing records (the smoke tests' comparisons)
    - "results/benchmarks/*"
  # Timing columns that still sit in a non-timing table (the baselines' train_s / query_us
  # until they move to a performance table), recognised by their unit suffix.
  columns: '(_s|_ms|_us|_per_s|seconds|speedup|ratio|wall\w*)$'
  # Rows (a regex on the table's key) that come from a timing: the comparison's timing claim
  # (claim_optimisation_slow) carries only its verdict, its number lives in
  # reports/performance.csv (eq5_query_control_periods); the verdict itself is read off a
  # time, so it can flip between runs where the time is near its threshold (the smoke
  # config's 4-start eq. 5 is about one control period) and is not compared.
  rows: '^claim_optimisation_slow'

# Never compared: not a pipeline output, or an output that is only a view of another
# (each table's Markdown twin shows its CSV at 4 digits; the CSV is compared).
ignore:
  - "reports/*.md"
  - "figures/.*"
  - "reports/.*"

# Figures drawn from a simulated trajectory (MuJoCo over tens of seconds): the simulation
# amplifies noise (measured: a 1e-12 m change of one anchor moves the open-loop path by 2e-7 m
# after 20 s; on another CPU fig. 3 differed in 24 antialiased pixels), and no rounding of the
# drawn data to a resolution that does not show can absorb that over 20 000 vertices. Their
# pixels are compared, and a difference is listed as `sensitive` (a known limit, not a
# failure); the table named here, compared within tolerance, is their check.
sensitive:
  figures/fig03_ee_size.png: reports/ee_size.csv
  figures/fig13_tracking_errors.png: reports/tracking.csv
  figures/fig14_path_3d.png: reports/tracking.csv
  figures/fig16_emulated_tracking_errors.png: reports/emulated_experiment.csv

# Files whose text is a verdict rather than a view: compared line by line, exactly, although
# they match `ignore` above.
compare_text:
  - "reports/headline.md"
  - "reports/assumptions.md"

# Per file (glob): `key` columns match rows between the two tables (default: the first column
# when its values are unique, else the row position); `rows` (regex on the key), `columns`
# and `units` (a unit read as for units: above) give tolerances for this file only.
files:
  reports/nn_errors.csv:
    key: [selection, output, split]
  reports/offmanifold.csv:
    key: [selection, inputs, output]
    # Written at 1e-4 mm and 1e-3 deg (settled MuJoCo poses: noise 1e-6 deg between CPUs).
    units:
      mm: {rtol: 1.0e-5, atol: 2.0e-4}
      deg: {rtol: 1.0e-5, atol: 2.0e-3}
  reports/baselines.csv:
    # Written at 1e-5 mm, 1e-4 deg, 1e-4 of the reference (the eq. 5 row is SLSQP noise).
    units:
      mm: {rtol: 1.0e-5, atol: 2.0e-5}
      deg: {rtol: 1.0e-5, atol: 2.0e-4}
      rel: {rtol: 1.0e-5, atol: 2.0e-4}
  reports/fk_exact.csv:
    key: [domain]
    # Written at 1 um / 0.01 deg (exact answer), 10 um / 0.1 deg (learned estimate): the eq. 5
    # SLSQP reference differs between CPUs by 1e-5 mm and up to 1e-3 deg.
    units:
      mm: {rtol: 1.0e-5, atol: 2.0e-3}
      deg: {rtol: 1.0e-5, atol: 2.0e-2}
    columns:
      learned_position_mm_median: {rtol: 1.0e-5, atol: 2.0e-2}
      learned_position_mm_p99: {rtol: 1.0e-5, atol: 2.0e-2}
      learned_position_mm_max: {rtol: 1.0e-5, atol: 2.0e-2}
      learned_angle_deg_median: {rtol: 1.0e-5, atol: 0.2}
      learned_angle_deg_p99: {rtol: 1.0e-5, atol: 0.2}
      learned_angle_deg_max: {rtol: 1.0e-5, atol: 0.2}
  reports/emulated_experiment.csv:
    key: [plant, case]
  reports/uniqueness.csv:
    key: [id]
    units:
      mm: {rtol: 1.0e-5, atol: 2.0e-3}     # written in 1 um steps (cablefk.files.TABLE_RESOLUTION)
    rows:
      '_mm$': {rtol: 1.0e-5, atol: 2.0e-3}   # distances and gaps, mm, written in 1 um steps
      '_pct$': {rtol: 1.0e-5, atol: 1.0e-4}  # shares, %
      '.': exact                             # every other row is a count
    columns:
      share_pct: {rtol: 1.0e-9, atol: 1.0e-9}  # a count over a count
  reports/dataset_summary.csv:
    key: [quantity]
  reports/comparison.csv:
    key: [id]
  reports/table01_geometry.csv:
    key: [parameter]
  reports/validation_equilibrium.csv:
    key: [samples]
    # Measured across CPUs (this pipeline's outputs rebuilt on an AMD EPYC and on an Intel
    # Xeon machine, same lock): the SOCP-vs-simulator distances are set by the interior-point
    # accuracy (Clarabel's horizontal accuracy ~ sqrt(gap), about 1e-6 m) and moved by 2.4 um
    # at the maximum, tensions by 1e-5 N. Written in 10 um and 1 mN steps
    # (cablefk.files.TABLE_RESOLUTION); tolerances two steps, still below the goals (0.05 mm,
    # 1 % of the weight). The taut-set agreement is a count: a cable is disputed only where the
    # method that calls it slack meets a tension above cablefk.report.validation.DISPUTE_N
    # (1 mN) from the other, far above the SOCP's noise, so it no longer flips.
    units:
      mm: {rtol: 0.0, atol: 2.0e-2}     # 20 um (goal 50 um)
      n: {rtol: 0.0, atol: 2.0e-3}      # 2 mN (goal 1 % of 5.9 N)
    columns:
      'tension_max_pct_of_weight': {rtol: 0.0, atol: 2.0e-2}  # 0.02 % of the weight (goal 1 %)
