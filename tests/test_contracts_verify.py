"""Contracts of cablefk.report.verify's ``report`` not pinned elsewhere.

- at most ``max_lines`` differences are listed per file: exactly ``max_lines`` with no
  "... and k more" line, one more with "... and 1 more";
- a ``sensitive`` figure (pixels differ, checked by its table) counts as compared and not
  as failed; ``timing``, ``missing`` and ``new`` files are noted; the last line names every
  failed file, or counts the compared ones.
"""

from __future__ import annotations

import pytest

from cablefk.report import verify


def _diffs(k: int) -> tuple[verify.Difference, ...]:
    return tuple(verify.Difference(str(i), "x_mm", "1", "2", "exact") for i in range(k))


@pytest.mark.parametrize("max_lines", [1, 3])
def test_report_lists_at_most_max_lines_differences_per_file(max_lines):
    exact = verify.FileResult("reports/a.csv", verify.DIFFERS, _diffs(max_lines))
    over = verify.FileResult("reports/b.csv", verify.DIFFERS, _diffs(max_lines + 1))
    lines = verify.report([exact, over], max_lines=max_lines).splitlines()
    indented = [line for line in lines if line.startswith("    ")]
    assert len(indented) == 2 * max_lines + 1
    assert indented[-1] == "    ... and 1 more"
    assert sum("more" in line for line in lines) == 1
    assert lines[-1] == "verify: 2 file(s) differ: reports/a.csv, reports/b.csv"


def test_report_counts_a_sensitive_figure_as_compared_not_failed():
    results = [verify.FileResult("figures/f.png", verify.SENSITIVE, _diffs(1)),
               verify.FileResult("reports/t.csv", verify.REPRODUCED),
               verify.FileResult("reports/timing.csv", verify.TIMING)]
    text = verify.report(results)
    assert text.splitlines()[-1] == "verify: all 2 compared files reproduced"
    assert "known limit" in text and "(timing file: not compared)" in text
    failing = results + [verify.FileResult("reports/gone.csv", verify.MISSING),
                         verify.FileResult("reports/extra.csv", verify.NEW)]
    last = verify.report(failing).splitlines()[-1]
    assert last == "verify: 2 file(s) differ: reports/gone.csv, reports/extra.csv"


def test_the_unit_in_a_column_name_wins_over_the_rows_unit_column(tmp_path):
    """A column named with its unit (``error_mm``) is in that unit whatever the row's
    ``unit`` column says (it may describe another column): its tolerance is the unit's."""
    (tmp_path / "spec.yaml").write_text(
        "default: {rtol: 0.0}\nunits:\n  mm: {atol: 0.001}\n  N: {atol: 10.0}\n")
    spec = verify.load_spec(tmp_path / "spec.yaml")
    ours = b"quantity,unit,error_mm\nforce,N,5.0\n"
    committed = b"quantity,unit,error_mm\nforce,N,5.5\n"
    result = verify.compare_file("reports/t.csv", ours, committed, spec)
    assert result.status == verify.DIFFERS
    assert [d.column for d in result.differences] == ["error_mm"]
