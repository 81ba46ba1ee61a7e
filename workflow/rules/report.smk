# The replication report: assumptions, comparison with the paper, performance, provenance.


rule assumptions:
    input:
        decisions=repo_path("workflow/data/assumptions.yaml"),
    output:
        report("reports/assumptions.md", caption="../report/assumptions.rst", category="Report"),
    params:
        config=config,
    benchmark:
        bench("assumptions")
    log:
        log_path("assumptions"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/assumptions.py"


localrules: assumptions

ALL_TARGETS += ["reports/assumptions.md"]


rule comparison:
    input:
        spec=repo_path("workflow/data/comparison.yaml"),
        published=repo_path("reports/published.csv"),
        tables=comparison_sources(),
    output:
        csv=report("reports/comparison.csv", caption="../report/comparison.rst", category="Report"),
        md="reports/comparison.md",
        headline="reports/headline.md",
    params:
        config=config,
    log:
        log_path("comparison"),
    benchmark:
        bench("comparison")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/comparison.py"


localrules: comparison

ALL_TARGETS += ["reports/comparison.csv", "reports/headline.md"]


rule performance:
    input:
        goals=repo_path("workflow/data/performance_goals.yaml"),
        tables=goal_sources(),
    output:
        csv=report("reports/performance.csv", caption="../report/performance.rst", category="Report"),
        md="reports/performance.md",
    params:
        config=config,
    log:
        log_path("performance"),
    benchmark:
        bench("performance")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/performance.py"


localrules: performance

ALL_TARGETS += ["reports/performance.csv"]


rule provenance:
    input:
        targets=lambda wc: [t for t in ALL_TARGETS if t != "reports/provenance.json"],
        benchmarks=lambda wc: all_benchmarks(exclude=["provenance"]),
    output:
        "reports/provenance.json",
    params:
        config=config,
        repo=REPO,
    benchmark:
        bench("provenance")
    log:
        log_path("provenance"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/provenance.py"


localrules: provenance

ALL_TARGETS += ["reports/provenance.json"]
