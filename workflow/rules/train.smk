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
    threads: 1
    resources:
        mem_mb=3000,
        runtime=20,
    benchmark:
        bench("train_fk")
    log:
        "results/logs/train_fk.log",
    script:
        "../scripts/train_fk.py"


rule nn_errors:
    input:
        dataset="results/dataset.parquet",
        published=repo_path("reports/published.csv"),
        **FK_MODELS,
    output:
        csv=report("reports/nn_errors.csv", caption="../report/nn_errors.rst", category="LoLiMoT"),
        md="reports/nn_errors.md",
    params:
        angle_limit_deg=config["angle_limit_deg"],
        validation_fraction=config["lolimot"]["validation_fraction"],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    benchmark:
        bench("nn_errors")
    log:
        "results/logs/nn_errors.log",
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
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    benchmark:
        bench("fig07_lolimot_structure")
    log:
        "results/logs/fig07_lolimot_structure.log",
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
        angle_limit_deg=config["angle_limit_deg"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    benchmark:
        bench("fig09_train_errors")
    log:
        "results/logs/fig09_train_errors.log",
    script:
        "../scripts/fig09_train_errors.py"


rule fig10_test_errors:
    input:
        dataset="results/dataset.parquet",
        paper="results/fk_model_paper.json",
        improved="results/fk_models/improved.json",
    output:
        report("figures/fig10_test_errors.png", caption="../report/fig10_test_errors.rst", category="LoLiMoT"),
    params:
        angle_limit_deg=config["angle_limit_deg"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    benchmark:
        bench("fig10_test_errors")
    log:
        "results/logs/fig10_test_errors.log",
    script:
        "../scripts/fig10_test_errors.py"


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
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    benchmark:
        bench("fig11_rmse_vs_neurons")
    log:
        "results/logs/fig11_rmse_vs_neurons.log",
    script:
        "../scripts/fig11_rmse_vs_neurons.py"


rule baselines:
    input:
        dataset="results/dataset.parquet",
        timing="results/performance_train_fk.json",
        **FK_MODELS,
    output:
        csv=report("reports/baselines.csv", caption="../report/baselines.rst", category="LoLiMoT"),
        md="reports/baselines.md",
    params:
        robot=config["robot"],
        baselines=config["baselines"],
        statics=config["statics"],
        lolimot=config["lolimot"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    threads: 1
    resources:
        mem_mb=4000,
        runtime=30,
    benchmark:
        bench("baselines")
    log:
        "results/logs/baselines.log",
    script:
        "../scripts/baselines.py"


rule offmanifold_samples:
    wildcard_constraints:
        part="test|train",
    input:
        dataset="results/dataset.parquet",
    output:
        "results/offmanifold_{part}.parquet",
    params:
        robot=config["robot"],
        sim={k: v for k, v in config.get("sim", {}).items()
             if k not in ("settling_figure", "benchmark")},
        n_samples=lambda wc: config["offmanifold"][f"{wc.part}_samples"],
        length_noise_m=config["offmanifold"]["length_noise_m"],
        seed=config["seed"],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    benchmark:
        bench("offmanifold_samples_{part}")
    log:
        "results/logs/offmanifold_samples_{part}.log",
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
    threads: 1
    resources:
        mem_mb=1500,
        runtime=5,
    benchmark:
        bench("offmanifold")
    log:
        "results/logs/offmanifold.log",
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
        baselines=config["baselines"],
    # Two threads: the batch is split across them; the rule also runs alone, so the timings
    # do not compete with other jobs.
    threads: 2
    resources:
        mem_mb=1500,
        runtime=10,
    benchmark:
        bench("performance_lolimot")
    log:
        "results/logs/performance_lolimot.log",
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
    "reports/offmanifold.csv",
    "reports/offmanifold.md",
    "reports/performance_lolimot.csv",
    "reports/performance_lolimot.md",
]
