# The simulated robot and the dataset (cablefk.physics.sim, cablefk.data.sweeps, cablefk.data.shards):
# the MJCF model, IK layer sweeps settled in MuJoCo in shards, the merged and split dataset,
# its summary, Figs. 2 and 6, and the settling benchmark.

# Shard files are numbered with at least three digits (shard_007, shard_1234): any count works.
DATASET_SHARDS = [f"results/dataset/shard_{k:03d}.parquet"
                  for k in range(config["dataset"]["shards"])]
EXTRA_BENCHMARKS += [f"results/benchmarks/dataset_shard_{k:03d}.tsv"
                     for k in range(config["dataset"]["shards"])]


wildcard_constraints:
    shard=r"\d+",


rule model_xml:
    output:
        "results/model.xml",
    params:
        robot=config["robot"],
        sim=config["sim"],
    benchmark:
        bench("model_xml")
    log:
        log_path("model_xml"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/model_xml.py"


rule dataset_shard:
    output:
        "results/dataset/shard_{shard}.parquet",
    params:
        robot=config["robot"],
        sweeps=config["sweeps"],
        sim=config["sim"],
        shards=config["dataset"]["shards"],
    resources:
        mem_mb=1500,
        runtime=30,
    benchmark:
        bench("dataset_shard_{shard}")
    log:
        log_path("dataset_shard_{shard}"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/dataset_shard.py"


rule dataset_merge:
    input:
        shards=DATASET_SHARDS,
    output:
        "results/dataset.parquet",
    params:
        robot=config["robot"],
        sweeps=config["sweeps"],
        sim=config["sim"],
        dataset=config["dataset"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    resources:
        mem_mb=3000,
    benchmark:
        bench("dataset_merge")
    log:
        log_path("dataset_merge"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/dataset_merge.py"


rule dataset_summary:
    input:
        dataset="results/dataset.parquet",
    output:
        csv=report("reports/dataset_summary.csv", caption="../report/dataset_summary.rst", category="Simulation"),
        md="reports/dataset_summary.md",
    params:
        robot=config["robot"],
        dataset=config["dataset"],
        angle_limit_deg=config["angle_limit_deg"],
    resources:
        mem_mb=2000,
    benchmark:
        bench("dataset_summary")
    log:
        log_path("dataset_summary"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/dataset_summary.py"


rule fig02_simulation_model:
    input:
        model="results/model.xml",
    output:
        report("figures/fig02_simulation_model.png", caption="../report/fig02_simulation_model.rst", category="Simulation"),
    params:
        robot=config["robot"],
        sim=config["sim"],
        figure=config["figures"]["settling"],
    benchmark:
        bench("fig02_simulation_model")
    log:
        log_path("fig02_simulation_model"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig02_simulation_model.py"


rule fig06_settling:
    output:
        report("figures/fig06_settling.png", caption="../report/fig06_settling.rst", category="Simulation"),
    params:
        robot=config["robot"],
        sim=config["sim"],
        figure=config["figures"]["settling"],
        seed=config["seed"],
    resources:
        runtime=10,
    benchmark:
        bench("fig06_settling")
    log:
        log_path("fig06_settling"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig06_settling.py"


# Timing rule: benchmarks.threads (timing_threads), uncontended at --cores equal to it;
# the timing itself uses one core.
rule performance_settle:
    output:
        csv=report("reports/performance_settle.csv", caption="../report/performance_settle.rst", category="Performance"),
        md="reports/performance_settle.md",
    params:
        robot=config["robot"],
        sweeps=config["sweeps"],
        sim=config["sim"],
        samples=config["benchmarks"]["settle_samples"],
        statics=config.get("statics", {}),
    threads: timing_threads()
    resources:
        mem_mb=1500,
        runtime=15,
    benchmark:
        bench("performance_settle")
    log:
        log_path("performance_settle"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/performance_settle.py"


ALL_TARGETS += [
    "results/model.xml",
    "results/dataset.parquet",
    "reports/dataset_summary.csv",
    "figures/fig02_simulation_model.png",
    "figures/fig06_settling.png",
    "reports/performance_settle.csv",
]
