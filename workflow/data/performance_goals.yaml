# The speed and accuracy goals of the issues, each read from a benchmark table written in the
# same run (ratios are measured side by side). Keys as in comparison.yaml, plus `goal`:
# {op, value} in `unit`. Rendered into reports/performance.csv by the performance rule.
settle_ms_per_sample:
  area: MuJoCo settling
  measure: "settle with continuation, per sample per core"
  source: reports/performance_settle.csv
  where: {method: "(a) MuJoCo settle, continuation along the sweep"}
  column: ms_per_sample
  unit: ms
  goal: {op: "<=", value: 1.0}
settle_speedup_vs_slsqp:
  area: MuJoCo settling
  measure: "single-start SLSQP time / settle-with-continuation time"
  source: reports/performance_settle.csv
  where: {method: "(a) MuJoCo settle, continuation along the sweep"}
  column: ratio_c_over_this
  unit: x
  goal: {op: ">=", value: 6}
settle_agreement:
  area: MuJoCo settling
  measure: "largest distance between settle (a) and SLSQP (c)"
  source: reports/performance_settle.csv
  where: {method: "(c) single-start SLSQP of eq. 5 (statics.lowest_equilibrium)"}
  column: max_position_diff_vs_a_mm
  unit: mm
  goal: {op: "<=", value: 0.05}
socp_resolve_ms:
  area: convex validation
  measure: "SOCP re-solve through cvxpy (batched Parameters), per sample"
  source: reports/performance_fk_methods.csv
  where: {id: socp_cvxpy_batched}
  column: median_ms
  unit: ms
  goal: {op: "<=", value: 0.3}
validation_within_tol:
  area: convex validation
  measure: "dataset samples within 0.05 mm of the SOCP"
  source: reports/validation_equilibrium.csv
  where: {samples: all converged}
  column: position_within_tol_pct
  unit: "%"
  goal: {op: ">=", value: 100}
fk_single_us:
  area: LoLiMoT FK
  measure: "one FK query, all 6 outputs, in-process (controller model: the stopping rule's counts within lolimot.query_neuron_budget)"
  source: reports/performance_lolimot.csv
  where: {model: [controller (augmented), controller (improved), controller (validation)]}
  column: single_query_us
  unit: us
  goal: {op: "<=", value: 5}
fk_speedup_vs_eq5:
  area: LoLiMoT FK
  measure: "eq. 5 multi-start time / FK query time (controller model)"
  source: reports/performance_lolimot.csv
  where: {model: [controller (augmented), controller (improved), controller (validation)]}
  column: speedup_ratio
  unit: x
  goal: {op: ">=", value: 10000}
fk_batch_per_s:
  area: LoLiMoT FK
  measure: "batched FK queries per second (controller model)"
  source: reports/performance_lolimot.csv
  where: {model: [controller (augmented), controller (improved), controller (validation)]}
  column: batch_per_s
  unit: samples/s
  goal: {op: ">=", value: 1000000}
fk_train_s:
  area: LoLiMoT FK
  measure: "training all FK models (paper, validation, improved; each output grown until the stopping rule), one core"
  source: reports/performance_lolimot.csv
  where: {model: "all models (paper + validation + improved)"}
  column: train_s
  unit: s
  goal: {op: "<=", value: 60}
control_tick_us:
  area: control
  measure: "one control tick: FK + PD + Jacobian + integration (median)"
  source: reports/performance_control.csv
  where: {measure: "control tick: FK + PD + Jacobian + integration (median)"}
  column: value
  unit: us
  goal: {op: "<=", value: 50}
control_realtime:
  area: control
  measure: "closed-loop simulation speed, simulated / wall time"
  source: reports/performance_control.csv
  where: {measure: "closed loop with FK feedback on the MuJoCo plant: simulated / wall time"}
  column: value
  unit: x real time
  goal: {op: ">=", value: 10}
eq5_query_control_periods:
  area: FK methods
  measure: "eq. 5 multi-start query time in control periods (the paper: too slow for online use)"
  source: reports/performance_fk_methods.csv
  where: {id: eq5_multistart}
  column: median_ms
  times: {source: "config:control.rate", scale: 0.001}
  unit: control periods
  goal: {op: ">", value: 1}
exact_fk_single_us:
  area: exact FK
  measure: "one exact FK query (FKModel.solve: estimate + refinement), median over every status"
  source: reports/performance_exact_fk.csv
  where: {method: "exact FK (FKModel.solve)"}
  column: single_query_us
  unit: us
  goal: {op: "<=", value: 20}
exact_fk_speedup_vs_eq5:
  area: exact FK
  measure: "eq. 5 multi-start time / exact FK query time, same cases"
  source: reports/performance_exact_fk.csv
  where: {method: "exact FK (FKModel.solve)"}
  column: speedup_vs_eq5
  unit: x
  goal: {op: ">=", value: 1000}
exact_fk_batch_per_s:
  area: exact FK
  measure: "batched exact FK queries per second"
  source: reports/performance_exact_fk.csv
  where: {method: "exact FK (FKModel.solve)"}
  column: batch_per_s
  unit: queries/s
  goal: {op: ">=", value: 100000}
certify_single_ms:
  area: certified statics
  measure: "one certified lowest-equilibrium query (root relaxation + polish), median, one core"
  source: reports/performance_certify.csv
  where: {id: certify_single}
  column: median_ms
  unit: ms
  goal: {op: "<=", value: 1.0}
certify_speedup_vs_eq5:
  area: certified statics
  measure: "eq. 5 multi-start time / certified query time, same lengths"
  source: reports/performance_certify.csv
  where: {id: certify_single}
  column: eq5_over_this
  unit: x
  goal: {op: ">=", value: 100}
certify_control_periods:
  area: certified statics
  measure: "certified query time in control periods (< 1: a global, proved answer fits inside one tick)"
  source: reports/performance_certify.csv
  where: {id: certify_single}
  column: median_ms
  times: {source: "config:control.rate", scale: 0.001}
  unit: control periods
  goal: {op: "<", value: 1}
certify_top_heavy_median_ms:
  area: certified statics
  measure: "top-heavy variant certified within certify.tol_m (branch and bound), median"
  source: reports/performance_certify.csv
  where: {id: certify_top_heavy}
  column: median_ms
  unit: ms
  goal: {op: "<=", value: 200}
certify_top_heavy_p95_ms:
  area: certified statics
  measure: "top-heavy variant certified (branch and bound), 95th percentile"
  source: reports/performance_certify.csv
  where: {id: certify_top_heavy}
  column: p95_ms
  unit: ms
  goal: {op: "<=", value: 2000}
certify_dataset_s:
  area: certified statics
  measure: "every converged dataset sample certified (rule certificates, its processes)"
  source: reports/performance_certificates.csv
  where: {quantity: wall time}
  column: value
  unit: s
  goal: {op: "<=", value: 180}
