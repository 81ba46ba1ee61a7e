# LoLiMoT FK models (cablefk.learn.lolimot, cablefk.learn.fk): training with neuron selection, the error
# figures (7, 9, 10, 11) and tables, the baselines the paper dismissed, the off-manifold test
# and the timing of the regressor.

FK_MODELS = {
    "paper": "results/fk_model_paper.json",
    "validation": "results/fk_models/validation.json",
    "improved": "results/fk_models/improved.json",
}

# Perturbed, settled training samples, only when offmanifold.train_augment is on.
AUGMENT = ({"augment": "results/offmanifold_train.parquet"}
           if config["offmanifold"]["train_augment"] else {})


rule train_fk:
    input:
        **AUGMENT,
        dataset="results/dataset.parquet",
    output:
        controller="results/fk_model.json",
        paper="results/fk_model_paper.json",
        validation="results/fk_models/validation.json",
        improved="results/fk_models/improved.json",
        validation_full="results/fk_models/validation_full.json",
        improved_full="results/fk_models/improved_full.json",
        summary="results/fk_training.json",
        timing="results/performance_train_fk.json",
    params:
        robot=config["robot"],
        lolimot=config["lolimot"],
        train_augment=config["offmanifold"]["train_augment"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    resources:
        mem_mb=3000,
        runtime=20,
    benchmark:
        bench("train_fk")
    log:
        log_path("train_fk"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/train_fk.py"


rule nn_errors:
    input:
        dataset="results/dataset.parquet",
        published=repo_path("reports/published.csv"),
        summary="results/fk_training.json",
        **FK_MODELS,
    output:
        csv=report("reports/nn_errors.csv", caption="../report/nn_errors.rst", category="LoLiMoT"),
        md="reports/nn_errors.md",
    params:
        angle_limit_deg=config["angle_limit_deg"],
        lolimot=config["lolimot"],
    resources:
        mem_mb=2000,
    benchmark:
        bench("nn_errors")
    log:
        log_path("nn_errors"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/nn_errors.py"


rule fig07_lolimot_structure:
    input:
        dataset="results/dataset.parquet",
        model="results/fk_model_paper.json",
    output:
        report("figures/fig07_lolimot_structure.png", caption="../report/fig07_lolimot_structure.rst", category="LoLiMoT"),
    params:
        angle_limit_deg=config["angle_limit_deg"],
    benchmark:
        bench("fig07_lolimot_structure")
    log:
        log_path("fig07_lolimot_structure"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig07_lolimot_structure.py"


rule fig09_train_errors:
    input:
        dataset="results/dataset.parquet",
        paper="results/fk_model_paper.json",
        improved="results/fk_models/improved.json",
    output:
        report("figures/fig09_train_errors.png", caption="../report/fig09_train_errors.rst", category="LoLiMoT"),
    params:
        split="train",
        angle_limit_deg=config["angle_limit_deg"],
    benchmark:
        bench("fig09_train_errors")
    log:
        log_path("fig09_train_errors"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig09_10_output_errors.py"


use rule fig09_train_errors as fig10_test_errors with:
    output:
        report("figures/fig10_test_errors.png", caption="../report/fig10_test_errors.rst", category="LoLiMoT"),
    params:
        split="test",
        angle_limit_deg=config["angle_limit_deg"],
    benchmark:
        bench("fig10_test_errors")
    log:
        log_path("fig10_test_errors"),


rule fig11_rmse_vs_neurons:
    input:
        dataset="results/dataset.parquet",
        validation_full="results/fk_models/validation_full.json",
        improved_full="results/fk_models/improved_full.json",
        summary="results/fk_training.json",
    output:
        report("figures/fig11_rmse_vs_neurons.png", caption="../report/fig11_rmse_vs_neurons.rst", category="LoLiMoT"),
    params:
        lolimot=config["lolimot"],
        angle_limit_deg=config["angle_limit_deg"],
    resources:
        mem_mb=1500,
    benchmark:
        bench("fig11_rmse_vs_neurons")
    log:
        log_path("fig11_rmse_vs_neurons"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig11_rmse_vs_neurons.py"


rule baselines:
    input:
        dataset="results/dataset.parquet",
        timing="results/performance_train_fk.json",
        summary="results/fk_training.json",
        improved_full="results/fk_models/improved_full.json",
        **FK_MODELS,
    output:
        csv=report("reports/baselines.csv", caption="../report/baselines.rst", category="LoLiMoT"),
        md="reports/baselines.md",
        timing_csv=report("reports/performance_baselines.csv", caption="../report/performance_baselines.rst", category="Performance"),
        timing_md="reports/performance_baselines.md",
    params:
        robot=config["robot"],
        baselines=config["baselines"],
        timing_repeats=config["benchmarks"]["timing_repeats"],
        statics=config["statics"],
        lolimot=config["lolimot"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    resources:
        mem_mb=4000,
        runtime=30,
    benchmark:
        bench("baselines")
    log:
        log_path("baselines"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/baselines.py"


rule learning_curves:
    input:
        dataset="results/dataset.parquet",
    output:
        csv=report("reports/learning_curves.csv", caption="../report/learning_curves.rst", category="LoLiMoT"),
        md="reports/learning_curves.md",
        timing_csv="reports/performance_learning_curves.csv",
        timing_md="reports/performance_learning_curves.md",
        figure=report("figures/ext_learning_curves.png", caption="../report/learning_curves.rst", category="LoLiMoT"),
        timing_figure=report("figures/performance_learning_curves.png", caption="../report/learning_curves.rst", category="Performance"),
    params:
        robot=config["robot"],
        lolimot=config["lolimot"],
        learning_curves=config["learning_curves"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    resources:
        mem_mb=2000,
        runtime=20,
    benchmark:
        bench("learning_curves")
    log:
        log_path("learning_curves"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/learning_curves.py"


rule offmanifold_samples:
    wildcard_constraints:
        part="test|train",
    input:
        dataset="results/dataset.parquet",
    output:
        "results/offmanifold_{part}.parquet",
    params:
        robot=config["robot"],
        sim=config["sim"],
        n_samples=lambda wc: config["offmanifold"][f"{wc.part}_samples"],
        # Only the keys of the part: the test noise does not retrain the controller's model.
        perturbation=lambda wc: ({"length_noise_m": config["offmanifold"]["length_noise_m"]}
                                 if wc.part == "test" else
                                 {k: config["offmanifold"][k]
                                  for k in ("train_noise_max_m", "train_tilt_deg")}),
        seed=config["seed"],
    resources:
        mem_mb=2000,
        runtime=30,
    benchmark:
        bench("offmanifold_samples_{part}")
    log:
        log_path("offmanifold_samples_{part}"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/offmanifold_samples.py"


rule offmanifold:
    input:
        samples="results/offmanifold_test.parquet",
        dataset="results/dataset.parquet",
        **FK_MODELS,
    output:
        csv=report("reports/offmanifold.csv", caption="../report/offmanifold.rst", category="LoLiMoT"),
        md="reports/offmanifold.md",
    params:
        offmanifold=config["offmanifold"],
        angle_limit_deg=config["angle_limit_deg"],
    resources:
        mem_mb=1500,
    benchmark:
        bench("offmanifold")
    log:
        log_path("offmanifold"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/offmanifold.py"


rule performance_lolimot:
    input:
        dataset="results/dataset.parquet",
        timing="results/performance_train_fk.json",
        controller="results/fk_model.json",
        **FK_MODELS,
    output:
        report("reports/performance_lolimot.csv", caption="../report/performance_lolimot.rst", category="Performance"),
        "reports/performance_lolimot.md",
    params:
        robot=config["robot"],
        statics=config["statics"],
        timing_repeats=config["benchmarks"]["timing_repeats"],
    # benchmarks.threads (timing_threads; uncontended at --cores equal to it). The batch is
    # timed on one thread and on min(2, threads), the goal's two threads.
    threads: timing_threads()
    resources:
        mem_mb=1500,
        runtime=10,
    benchmark:
        bench("performance_lolimot")
    log:
        log_path("performance_lolimot"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/performance_lolimot.py"


EXTRA_BENCHMARKS += [
    "results/benchmarks/offmanifold_samples_test.tsv",
] + (["results/benchmarks/offmanifold_samples_train.tsv"]
     if config["offmanifold"]["train_augment"] else [])

localrules: nn_errors, fig07_lolimot_structure, fig09_train_errors, fig10_test_errors, fig11_rmse_vs_neurons, offmanifold

ALL_TARGETS += [
    "results/fk_model.json",
    "results/fk_model_paper.json",
    "reports/nn_errors.csv",
    "reports/nn_errors.md",
    "figures/fig07_lolimot_structure.png",
    "figures/fig09_train_errors.png",
    "figures/fig10_test_errors.png",
    "figures/fig11_rmse_vs_neurons.png",
    "reports/baselines.csv",
    "reports/baselines.md",
    "reports/performance_baselines.csv",
    "reports/performance_baselines.md",
    "reports/learning_curves.csv",
    "reports/learning_curves.md",
    "reports/performance_learning_curves.csv",
    "reports/performance_learning_curves.md",
    "figures/ext_learning_curves.png",
    "figures/performance_learning_curves.png",
    "reports/offmanifold.csv",
    "reports/offmanifold.md",
    "reports/performance_lolimot.csv",
    "reports/performance_lolimot.md",
]
