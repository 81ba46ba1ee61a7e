# Certified statics (cablefk.physics.certify): every converged dataset sample proved globally
# lowest (or reported as a local minimum by id), the uniqueness study's sets certified beside
# their multi-start verdicts, and the certified query timed against eq. 5 multi-start and the
# control period.


rule certificates:
    input:
        dataset="results/dataset.parquet",
    output:
        csv=report("reports/certificates.csv", caption="../report/certificates.rst", category="Statics"),
        md="reports/certificates.md",
        perf="reports/performance_certificates.csv",
        perf_md="reports/performance_certificates.md",
        samples="results/certificates.parquet",
        times="results/performance_certificate_times.parquet",
    params:
        robot=config["robot"],
        certify=config["certify"],
    threads: 2
    resources:
        mem_mb=2000,
        runtime=20,
    log:
        log_path("certificates"),
    benchmark:
        bench("certificates")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/certificates.py"


rule uniqueness_certificates:
    input:
        dataset="results/dataset.parquet",
        sets="results/uniqueness_sets.parquet",
    output:
        csv=report("reports/uniqueness_certificates.csv", caption="../report/uniqueness_certificates.rst", category="Statics"),
        md="reports/uniqueness_certificates.md",
        sets="results/uniqueness_certificates.parquet",
    params:
        robot=config["robot"],
        certify=config["certify"],
    log:
        log_path("uniqueness_certificates"),
    benchmark:
        bench("uniqueness_certificates")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/uniqueness_certificates.py"


rule performance_certify:
    input:
        dataset="results/dataset.parquet",
    output:
        csv=report("reports/performance_certify.csv", caption="../report/performance_certify.rst", category="Performance"),
        md="reports/performance_certify.md",
    params:
        robot=config["robot"],
        certify=config["certify"],
        statics=config["statics"],
        benchmarks=config["benchmarks"],
        control_rate=config["control"]["rate"],
        seed=config["seed"],
        angle_limit_deg=config["angle_limit_deg"],
    threads: timing_threads()
    resources:
        runtime=20,
    log:
        log_path("performance_certify"),
    benchmark:
        bench("performance_certify")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/performance_certify.py"


rule performance_certificates_figure:
    input:
        samples="results/certificates.parquet",
        times="results/performance_certificate_times.parquet",
    output:
        report("figures/performance_certificates.png", caption="../report/performance_certificates.rst", category="Statics"),
    params:
        tol_m=config["certify"]["tol_m"],
    log:
        log_path("performance_certificates_figure"),
    benchmark:
        bench("performance_certificates_figure")
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/performance_certificates_figure.py"


localrules: uniqueness_certificates, performance_certificates_figure

ALL_TARGETS += [
    "reports/certificates.csv",
    "reports/performance_certificates.csv",
    "reports/uniqueness_certificates.csv",
    "reports/performance_certify.csv",
    "figures/performance_certificates.png",
]
