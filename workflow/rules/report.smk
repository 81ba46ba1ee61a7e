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
    script:
        "../scripts/assumptions.py"


localrules: assumptions

ALL_TARGETS += ["reports/assumptions.md"]


def comparison_sources():
    """Every table the comparison spec reads (so the rule reruns when one changes)."""
    import yaml

    with open(repo_path("workflow/data/comparison.yaml")) as fh:
        specs = yaml.safe_load(fh)["specs"]
    sources = set()

    def visit(spec):
        for item in spec if isinstance(spec, list) else [spec]:
            if "source" in item and not item["source"].startswith("config:"):
                sources.add(item["source"])
            for key in ("times", "divide_by"):
                if key in item:
                    visit(item[key])

    for spec in specs.values():
        visit(spec)
    return sorted(sources)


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
    script:
        "../scripts/comparison.py"


localrules: comparison

ALL_TARGETS += ["reports/comparison.csv", "reports/headline.md"]


def goal_sources():
    import yaml

    with open(repo_path("workflow/data/performance_goals.yaml")) as fh:
        return sorted({g["source"] for g in yaml.safe_load(fh).values()})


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
    script:
        "../scripts/provenance.py"


localrules: provenance

ALL_TARGETS += ["reports/provenance.json"]
