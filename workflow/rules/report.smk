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
    script:
        "../scripts/assumptions.py"


localrules: assumptions

ALL_TARGETS += ["reports/assumptions.md"]
