# Statics: convex validation of the dataset, the uniqueness study, the workspace figures (4, 5)
# and the timing of the FK methods (cablefk.physics.statics, cablefk.workspace).


rule validation_equilibrium:
    input:
        dataset="results/dataset.parquet",
    output:
        csv=report("reports/validation_equilibrium.csv", caption="../report/validation_equilibrium.rst", category="Statics"),
        md="reports/validation_equilibrium.md",
        samples="results/validation_equilibrium.parquet",
    params:
        robot=config["robot"],
        # Only the SOCP settings: the eq. 5 keys do not change this table.
        statics={k: config["statics"][k] for k in ("taut_tol_m", "socp_batch_size", "clarabel")},
        validation=config["validation"],
        angle_limit_deg=config["angle_limit_deg"],
    resources:
        mem_mb=2000,
        runtime=30,
    log:
        log_path("validation_equilibrium"),
    benchmark:
        bench("validation_equilibrium")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/validation_equilibrium.py"


rule uniqueness:
    input:
        dataset="results/dataset.parquet",
    output:
        csv=report("reports/uniqueness.csv", caption="../report/uniqueness.rst", category="Statics"),
        md="reports/uniqueness.md",
        sets="results/uniqueness_sets.parquet",
    params:
        robot=config["robot"],
        statics=config["statics"],
        uniqueness=config["uniqueness"],
        sim=config["sim"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    threads: 2
    resources:
        mem_mb=2000,
        runtime=60,
    log:
        log_path("uniqueness"),
    benchmark:
        bench("uniqueness")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/uniqueness.py"


rule fig04_cable_shell:
    input:
        dataset="results/dataset.parquet",
    output:
        report("figures/fig04_cable_shell.png", caption="../report/fig04_cable_shell.rst", category="Statics"),
    params:
        robot=config["robot"],
        workspace=config["workspace"],
        angle_limit_deg=config["angle_limit_deg"],
    log:
        log_path("fig04_cable_shell"),
    benchmark:
        bench("fig04_cable_shell")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig04_cable_shell.py"


rule fig05_workspace_intersection:
    input:
        dataset="results/dataset.parquet",
    output:
        report("figures/fig05_workspace_intersection.png", caption="../report/fig05_workspace_intersection.rst", category="Statics"),
    params:
        robot=config["robot"],
        statics=config["statics"],
        workspace=config["workspace"],
        angle_limit_deg=config["angle_limit_deg"],
    log:
        log_path("fig05_workspace_intersection"),
    benchmark:
        bench("fig05_workspace_intersection")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig05_workspace_intersection.py"


rule performance_fk_methods:
    input:
        dataset="results/dataset.parquet",
        fk_model="results/fk_model.json",
    output:
        csv=report("reports/performance_fk_methods.csv", caption="../report/performance_fk_methods.rst", category="Performance"),
        md="reports/performance_fk_methods.md",
    params:
        robot=config["robot"],
        statics=config["statics"],
        sim=config["sim"],
        benchmarks=config["benchmarks"],
        control_rate=config["control"]["rate"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    # benchmarks.threads (timing_threads; uncontended at --cores equal to it); the timing
    # itself uses one thread.
    threads: timing_threads()
    resources:
        mem_mb=2000,
        runtime=20,
    log:
        log_path("performance_fk_methods"),
    benchmark:
        bench("performance_fk_methods")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/performance_fk_methods.py"


localrules: fig04_cable_shell, fig05_workspace_intersection

ALL_TARGETS += [
    "reports/validation_equilibrium.csv",
    "reports/uniqueness.csv",
    "figures/fig04_cable_shell.png",
    "figures/fig05_workspace_intersection.png",
    "reports/performance_fk_methods.csv",
]
