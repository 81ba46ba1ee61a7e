# Control: PD helix tracking with the FK model in the loop (Figs. 12-14), the end-effector
# size study (Fig. 3) and the emulated experiment (Figs. 15-16) (cablefk.control, .helix,
# .emulated). Every run steps the MuJoCo model of cablefk.physics.sim in time.

TRACKING_CASES = ["closed_loop_fk", "closed_loop_fk_paper", "closed_loop_perfect", "open_loop",
                  "closed_loop_exact_fk"]
# Every emulated case with the learned FK as feedback, and two with the exact FK (FKModel.solve
# on the nominal robot): what model mismatch costs apart from what FK error costs.
EMULATED_CASES = ["nominal", "cable_axial_stiffness", "cable_density", "anchor_error",
                  "encoder_resolution", "actuator_lag", "all", "nominal_exact_fk", "all_exact_fk"]


rule simulate_tracking:
    input:
        model="results/fk_model.json",
        paper="results/fk_model_paper.json",
        dataset="results/dataset.parquet",
    output:
        logs=expand("results/tracking_{case}.parquet", case=TRACKING_CASES),
    params:
        cases=TRACKING_CASES,
        robot=config["robot"],
        sim=config["sim"],
        control=config["control"],
        angle_limit_deg=config["angle_limit_deg"],
    log:
        log_path("simulate_tracking"),
    resources:
        runtime=20,
    benchmark:
        bench("simulate_tracking")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/simulate_tracking.py"


rule tracking:
    input:
        logs=expand("results/tracking_{case}.parquet", case=TRACKING_CASES),
        dataset="results/dataset.parquet",
        published=repo_path("reports/published.csv"),
    output:
        csv=report("reports/tracking.csv", caption="../report/tracking.rst", category="Control"),
        md="reports/tracking.md",
    params:
        cases=TRACKING_CASES,
        angle_limit_deg=config["angle_limit_deg"],
        control=config["control"],
        robot=config["robot"],
    log:
        log_path("tracking"),
    benchmark:
        bench("tracking")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/tracking.py"


rule fig12_control_diagram:
    output:
        report("figures/fig12_control_diagram.png", caption="../report/fig12.rst",
               category="Control"),
    params:
        control=config["control"],
    log:
        log_path("fig12_control_diagram"),
    benchmark:
        bench("fig12_control_diagram")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig12_control_diagram.py"


rule fig13_tracking_errors:
    input:
        fk="results/tracking_closed_loop_fk.parquet",
        paper="results/tracking_closed_loop_fk_paper.parquet",
        perfect="results/tracking_closed_loop_perfect.parquet",
        open_loop="results/tracking_open_loop.parquet",
        exact="results/tracking_closed_loop_exact_fk.parquet",
    output:
        report("figures/fig13_tracking_errors.png", caption="../report/fig13.rst",
               category="Control"),
    log:
        log_path("fig13_tracking_errors"),
    benchmark:
        bench("fig13_tracking_errors")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig13_tracking_errors.py"


rule fig14_path_3d:
    input:
        fk="results/tracking_closed_loop_fk.parquet",
        paper="results/tracking_closed_loop_fk_paper.parquet",
        open_loop="results/tracking_open_loop.parquet",
        exact="results/tracking_closed_loop_exact_fk.parquet",
    output:
        report("figures/fig14_path_3d.png", caption="../report/fig14.rst", category="Control"),
    params:
        robot=config["robot"],
    log:
        log_path("fig14_path_3d"),
    benchmark:
        bench("fig14_path_3d")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig14_path_3d.py"


rule ee_size_paths:
    output:
        "results/ee_size_paths.parquet",
    params:
        robot=config["robot"],
        sim=config["sim"],
        control=config["control"],
        ee_size=config["ee_size"],
    log:
        log_path("ee_size_paths"),
    resources:
        runtime=15,
    benchmark:
        bench("ee_size_paths")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/ee_size_paths.py"


rule ee_size:
    input:
        paths="results/ee_size_paths.parquet",
    output:
        csv=report("reports/ee_size.csv", caption="../report/ee_size.rst", category="Control"),
        md="reports/ee_size.md",
    params:
        ee_size=config["ee_size"],
    log:
        log_path("ee_size"),
    benchmark:
        bench("ee_size")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/ee_size.py"


rule fig03_ee_size:
    input:
        paths="results/ee_size_paths.parquet",
    output:
        report("figures/fig03_ee_size.png", caption="../report/fig03.rst", category="Control"),
    params:
        ee_size=config["ee_size"],
    log:
        log_path("fig03_ee_size"),
    benchmark:
        bench("fig03_ee_size")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig03_ee_size.py"


rule emulated_tracking:
    input:
        model="results/fk_model.json",
        dataset="results/dataset.parquet",
    output:
        logs=expand("results/emulated/tracking_{case}.parquet", case=EMULATED_CASES),
    params:
        cases=EMULATED_CASES,
        robot=config["robot"],
        sim=config["sim"],
        control=config["control"],
        emulated=config["emulated"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    log:
        log_path("emulated_tracking"),
    resources:
        mem_mb=1500,
        runtime=30,
    benchmark:
        bench("emulated_tracking")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/emulated_tracking.py"


rule emulated_experiment:
    input:
        logs=expand("results/emulated/tracking_{case}.parquet", case=EMULATED_CASES),
    output:
        csv=report("reports/emulated_experiment.csv", caption="../report/emulated.rst",
                   category="Emulated experiment"),
        md="reports/emulated_experiment.md",
    params:
        cases=EMULATED_CASES,
        emulated=config["emulated"],
        seed=config["seed"],
    log:
        log_path("emulated_experiment"),
    benchmark:
        bench("emulated_experiment")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/emulated_experiment.py"


rule emulated_points:
    input:
        model="results/fk_model.json",
    output:
        "results/emulated/points.parquet",
    params:
        robot=config["robot"],
        sim=config["sim"],
        control=config["control"],
        emulated=config["emulated"],
        seed=config["seed"],
    log:
        log_path("emulated_points"),
    resources:
        runtime=15,
    benchmark:
        bench("emulated_points")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/emulated_points.py"


rule fig15_sim_vs_emulated:
    input:
        points="results/emulated/points.parquet",
    output:
        report("figures/fig15_sim_vs_emulated.png", caption="../report/fig15.rst",
               category="Emulated experiment"),
    log:
        log_path("fig15_sim_vs_emulated"),
    benchmark:
        bench("fig15_sim_vs_emulated")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig15_sim_vs_emulated.py"


rule fig16_emulated_tracking_errors:
    input:
        all="results/emulated/tracking_all.parquet",
        nominal="results/emulated/tracking_nominal.parquet",
        all_exact="results/emulated/tracking_all_exact_fk.parquet",
    output:
        report("figures/fig16_emulated_tracking_errors.png", caption="../report/fig16.rst",
               category="Emulated experiment"),
    log:
        log_path("fig16_emulated_tracking_errors"),
    benchmark:
        bench("fig16_emulated_tracking_errors")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig16_emulated_tracking_errors.py"


rule performance_control:
    input:
        model="results/fk_model.json",
        log="results/tracking_closed_loop_fk.parquet",
        dataset="results/dataset.parquet",
    output:
        csv=report("reports/performance_control.csv", caption="../report/performance_control.rst", category="Performance"),
        md="reports/performance_control.md",
    params:
        robot=config["robot"],
        sim=config["sim"],
        control=config["control"],
        ticks=config["benchmarks"]["control_ticks"],
    log:
        log_path("performance_control"),
    # benchmarks.threads (timing_threads): uncontended at --cores equal to it.
    threads: timing_threads()
    resources:
        runtime=10,
    benchmark:
        bench("performance_control")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/performance_control.py"


localrules: tracking, fig12_control_diagram, fig13_tracking_errors, fig14_path_3d, ee_size, fig03_ee_size, emulated_experiment, fig15_sim_vs_emulated, fig16_emulated_tracking_errors

ALL_TARGETS += [
    "reports/tracking.csv",
    "reports/tracking.md",
    "figures/fig12_control_diagram.png",
    "figures/fig13_tracking_errors.png",
    "figures/fig14_path_3d.png",
    "reports/ee_size.csv",
    "reports/ee_size.md",
    "figures/fig03_ee_size.png",
    "reports/emulated_experiment.csv",
    "reports/emulated_experiment.md",
    "figures/fig15_sim_vs_emulated.png",
    "figures/fig16_emulated_tracking_errors.png",
    "reports/performance_control.csv",
    "reports/performance_control.md",
]
