"""reports/comparison.{csv,md} and reports/headline.md: every published number against ours."""

import pandas as pd
import yaml

from cablefk import files
from cablefk.report import comparison


def headline(table: pd.DataFrame, ids: list[str]) -> str:
    rows = comparison.display_table(table.set_index("id").loc[ids].reset_index())
    view = pd.DataFrame({
        "quantity": rows["id"], "paper": rows["published"], "ours": rows["ours"],
        "unit": rows["unit"], "verdict": rows["verdict"], "what": rows["note"]})
    return ("Computed by the pipeline from this run's tables "
            "(all rows: `reports/comparison.md`):\n\n" + files.markdown_table(view))


def main(sm) -> None:
    with open(sm.input.spec) as fh:
        doc = yaml.safe_load(fh)
    published = pd.read_csv(sm.input.published)
    table = comparison.compare(published, doc["specs"], sm.params.config, run_dir=".")
    files.write_csv(table, sm.output.csv)
    table = files.stable_frame(table, "comparison.csv")  # print what the CSV holds
    show = comparison.display_table
    why = comparison.same_quantity(table, doc.get("same_quantity", []))
    counts = comparison.summary(table)
    gaps = comparison.biggest_differences(table, k=6)
    claims = table[table["id"].str.startswith("claim_")]
    text = "\n".join([
        "# Comparison with the paper", "",
        "Every number of `reports/published.csv` beside the value this pipeline computed. "
        "Rows `<id>@<variant>` stand beside the paper's id (for instance our improved model). "
        "Verdicts: `reproduced` within the stated tolerance, `better`/`worse` where one "
        "direction is an improvement, `differs` otherwise (claims: the evidence does not "
        "support the claim as stated), `not reproducible here`.", "",
        "## Summary", "", files.markdown_table(counts),
        *(["## One error, two verdicts", "", *[f"- {s}" for s in why], ""] if why else []),
        "## Claims", "", files.markdown_table(show(claims)),
        "## Biggest differences (ours / paper)", "", files.markdown_table(show(gaps)),
        "## Every row", "", files.markdown_table(show(table)),
        "Decisions behind these numbers: `reports/assumptions.md`.", ""])
    files.write_text(text, sm.output.md)
    files.write_text(headline(table, doc["headline"]), sm.output.headline)


with files.rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
