# The simulated robot and the dataset (cablefk.physics.sim, cablefk.data.sweeps, cablefk.data.shards):
# the MJCF model, IK layer sweeps settled in MuJoCo in shards, the merged and split dataset,
# its summary, Figs. 2 and 6, and the settling benchmark.

# The sim keys the settler reads; the figure and benchmark sub-sections are left out so that
# changing them does not rerun the dataset.
SIM_SETTLE = {k: v for k, v in config.get("sim", {}).items()
              if k not in ("settling_figure", "benchmark")}
DATASET_SHARDS = [f"results/dataset/shard_{k:03d}.parquet"
                  for k in range(config["dataset"]["shards"])]
EXTRA_BENCHMARKS += [f"results/benchmarks/dataset_shard_{k:03d}.tsv"
                     for k in range(config["dataset"]["shards"])]


wildcard_constraints:
    shard=r"\d{3}",


rule model_xml:
    output:
        "results/model.xml",
    params:
        robot=config["robot"],
        sim=SIM_SETTLE,
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        bench("model_xml")
    log:
        "results/logs/model_xml.log",
    script:
        "../scripts/model_xml.py"


rule dataset_shard:
    output:
        "results/dataset/shard_{shard}.parquet",
    params:
        robot=config["robot"],
        sweeps=config["sweeps"],
        sim=SIM_SETTLE,
        shards=config["dataset"]["shards"],
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    benchmark:
        bench("dataset_shard_{shard}")
    log:
        "results/logs/dataset_shard_{shard}.log",
    script:
        "../scripts/dataset_shard.py"


rule dataset_merge:
    input:
        shards=DATASET_SHARDS,
    output:
        "results/dataset.parquet",
    params:
        dataset=config["dataset"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    threads: 1
    resources:
        mem_mb=3000,
        runtime=5,
    benchmark:
        bench("dataset_merge")
    log:
        "results/logs/dataset_merge.log",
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
    threads: 1
    resources:
        mem_mb=2000,
        runtime=5,
    benchmark:
        bench("dataset_summary")
    log:
        "results/logs/dataset_summary.log",
    script:
        "../scripts/dataset_summary.py"


rule fig02_simulation_model:
    input:
        model="results/model.xml",
    output:
        report("figures/fig02_simulation_model.png", caption="../report/fig02_simulation_model.rst", category="Simulation"),
    params:
        robot=config["robot"],
        sim=SIM_SETTLE,
        figure=config["sim"]["settling_figure"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    benchmark:
        bench("fig02_simulation_model")
    log:
        "results/logs/fig02_simulation_model.log",
    script:
        "../scripts/fig02_simulation_model.py"


rule fig06_settling:
    output:
        report("figures/fig06_settling.png", caption="../report/fig06_settling.rst", category="Simulation"),
    params:
        robot=config["robot"],
        sim=SIM_SETTLE,
        figure=config["sim"]["settling_figure"],
        seed=config["seed"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    benchmark:
        bench("fig06_settling")
    log:
        "results/logs/fig06_settling.log",
    script:
        "../scripts/fig06_settling.py"


# Timed alone on the 2-core machine (Snakemake caps threads at --cores) so that other jobs of
# the run do not disturb the ratios; the timing itself uses one core.
rule performance_settle:
    output:
        csv=report("reports/performance_settle.csv", caption="../report/performance_settle.rst", category="Performance"),
        md="reports/performance_settle.md",
    params:
        robot=config["robot"],
        sweeps=config["sweeps"],
        sim=SIM_SETTLE,
        benchmark=config["sim"]["benchmark"],
        statics=config.get("statics", {}),
    threads: 2
    resources:
        mem_mb=1500,
        runtime=15,
    benchmark:
        bench("performance_settle")
    log:
        "results/logs/performance_settle.log",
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
