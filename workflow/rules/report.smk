# The replication report: assumptions, comparison with the paper, performance, provenance.


rule assumptions:
    input:
        decisions=repo_path("workflow/data/assumptions.yaml"),
    output:
        report("reports/assumptions.md", caption="../report/assumptions.rst", category="Report"),
    params:
        config=config,
    threads: 1
    resources:
        mem_mb=300,
        runtime=2,
    benchmark:
        bench("assumptions")
    log:
        "results/logs/assumptions.log",
    script:
        "../scripts/assumptions.py"


localrules: assumptions

ALL_TARGETS += ["reports/assumptions.md"]


rule provenance:
    input:
        targets=lambda wc: [t for t in ALL_TARGETS if t != "reports/provenance.json"],
        benchmarks=lambda wc: all_benchmarks(exclude=["provenance"]),
    output:
        "reports/provenance.json",
    params:
        config=config,
        repo=REPO,
    threads: 1
    resources:
        mem_mb=300,
        runtime=2,
    benchmark:
        bench("provenance")
    log:
        "results/logs/provenance.log",
    script:
        "../scripts/provenance.py"


localrules: provenance

ALL_TARGETS += ["reports/provenance.json"]
