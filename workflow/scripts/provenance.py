"""reports/provenance.json: commit, config hash, package versions, machine, rule wall times."""

from cablefk import io, provenance


def main(sm) -> None:
    record = provenance.collect(sm.params.config, sm.input.benchmarks, sm.params.repo)
    io.write_json(record, sm.output[0])


with io.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
