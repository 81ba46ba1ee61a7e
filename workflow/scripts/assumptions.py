"""reports/assumptions.md: the decision log rendered with the values this run used."""

import yaml

from cablefk import files
from cablefk.report import assumptions


def main(sm) -> None:
    with open(sm.input.decisions) as fh:
        doc = yaml.safe_load(fh)
    text = assumptions.render(doc["entries"], sm.params.config, intro=doc.get("intro", ""))
    files.write_text(text, sm.output[0])


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
