# Two commands do all the set-up on a fresh machine: `make reproduce` and `make test`.
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CORES  ?= all

.PHONY: reproduce test lint report clean-results venv

venv: $(STAMP)

# Exact pins come from requirements.lock; the package itself is installed without
# resolving dependencies again, so nothing outside the lock can sneak in.
$(STAMP): pyproject.toml requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --progress-bar off --upgrade "pip==26.3"
	$(BIN)/python -m pip install --quiet --progress-bar off -r requirements.lock
	$(BIN)/python -m pip install --quiet --progress-bar off --no-deps --no-build-isolation -e .
	touch $(STAMP)

reproduce: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --configfile config.yaml --rerun-triggers mtime params input code
	$(BIN)/snakemake --cores 1 --configfile config.yaml --report reports/report.html

test: $(STAMP)
	$(BIN)/ruff check src tests workflow
	$(BIN)/python -m pytest -q

lint: $(STAMP)
	$(BIN)/ruff check src tests workflow
	$(BIN)/snakemake --lint --configfile config.yaml

clean-results:
	rm -rf results .snakemake
