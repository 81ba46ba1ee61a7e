"""reports/provenance.json: commit, config hash, package versions, machine, rule wall times."""

from cablefk import files
from cablefk.report import provenance


def main(sm) -> None:
    record = provenance.collect(sm.params.config, sm.input.benchmarks, sm.params.repo)
    files.write_json(record, sm.output[0])


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
