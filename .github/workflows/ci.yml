# The same `make test` a user runs (.ci/run): ruff, the unit tests and the smoke pipeline,
# whose tables are compared with the committed smoke references (tests/data/smoke_reference).
name: ci

on:
  push:
  pull_request:

permissions:
  contents: read

concurrency:
  group: ci-${{ github.ref }}
  cancel-in-progress: true

jobs:
  test:
    runs-on: ubuntu-latest
    timeout-minutes: 45
    env:
      PYTHON: python3.11        # the Makefile builds .venv with it
      MPLBACKEND: Agg           # no display on the runner
      PIP_DISABLE_PIP_VERSION_CHECK: "1"
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
          cache: pip
          cache-dependency-path: |
            requirements.lock
            pyproject.toml
      - name: make test
        run: .ci/run
