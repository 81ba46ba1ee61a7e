# Exact FK (issue 11, cablefk.physics.exact): the controller's FK model refined to the lowest
# equilibrium of eq. 5, checked against the eq. 5 multi-start optimiser per domain and timed
# side by side (reports/fk_exact.csv, reports/performance_exact_fk.csv), and our figure of it.


rule fk_exact:
    input:
        model="results/fk_model.json",
        dataset="results/dataset.parquet",
    output:
        csv=report("reports/fk_exact.csv", caption="../report/fk_exact.rst", category="Exact FK"),
        md="reports/fk_exact.md",
        perf=report("reports/performance_exact_fk.csv", caption="../report/fk_exact.rst",
                    category="Performance"),
        perf_md="reports/performance_exact_fk.md",
        cases="results/fk_exact_cases.parquet",
    params:
        exact_fk=config["exact_fk"],
        statics=config["statics"],
        seed=config["seed"],
    # benchmarks.threads (timing_threads; uncontended at --cores equal to it): the eq. 5
    # references run on them in parallel, then the timings.
    threads: timing_threads()
    resources:
        runtime=15,
    log:
        log_path("fk_exact"),
    benchmark:
        bench("fk_exact")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fk_exact.py"


rule ext_fk_exact:
    input:
        cases="results/fk_exact_cases.parquet",
    output:
        report("figures/ext_fk_exact.png", caption="../report/ext_fk_exact.rst", category="Exact FK"),
    log:
        log_path("ext_fk_exact"),
    benchmark:
        bench("ext_fk_exact")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/ext_fk_exact.py"


localrules: ext_fk_exact

ALL_TARGETS += [
    "reports/fk_exact.csv",
    "reports/fk_exact.md",
    "reports/performance_exact_fk.csv",
    "reports/performance_exact_fk.md",
    "figures/ext_fk_exact.png",
]
