"""The report: comparison with the paper, the assumptions log, provenance, the README headline,
plots."""
