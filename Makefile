# Two commands do all the set-up on a fresh machine: `make reproduce` and `make test`.
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
CORES  ?= all
# bash for `set -o pipefail` (the venv step filters pip's output and must keep its exit status;
# the filter itself may match nothing, when every pin is installed already).
SHELL  := /bin/bash
# Let Python cache compiled modules (and pytest its rewritten test modules) even where the
# environment sets PYTHONDONTWRITEBYTECODE: without the cache every pytest process compiles and
# rewrites the 70 test modules again (~4 s of each test run's collection, measured here).
unexport PYTHONDONTWRITEBYTECODE

.PHONY: reproduce verify smoke-reference test test-fast test-sweep test-slurm mutation mutation-c lint report clean-results venv

venv: $(STAMP)

# Exact pins come from requirements.lock; the package itself is installed without
# resolving dependencies again, so nothing outside the lock can sneak in. The install
# compiles the FK query kernel (src/cablefk/learn/_fastfk.c, see setup.py), so a change to it
# reinstalls too.
$(STAMP): pyproject.toml setup.py requirements.lock src/cablefk/learn/_fastfk.c src/cablefk/physics/_exactfk.c
	@echo "venv [1/4] creating $(VENV) with $(PYTHON)"
	$(PYTHON) -m venv $(VENV)
	@echo "venv [2/4] pip 26.3"
	$(BIN)/python -m pip install --quiet --progress-bar off --upgrade "pip==26.3"
	@echo "venv [3/4] $$(grep -c '==' requirements.lock) pinned packages from requirements.lock (about 1.5 min; pip names each one)"
	set -o pipefail; $(BIN)/python -m pip install --progress-bar off -r requirements.lock | { grep --line-buffered -E '^(Collecting|Successfully installed)' || true; } | cut -c1-100
	@echo "venv [4/4] cablefk itself, compiling the FK kernels"
	$(BIN)/python -m pip install --quiet --progress-bar off --no-deps --no-build-isolation -e .
	touch $(STAMP)

# A run that starts without results/ is a full rebuild: its wall time goes into
# reports/full_rebuild.json (a file of its own, so partial reruns, by make or by snakemake
# directly, never lose it). The README's headline table is then refreshed from
# reports/headline.md, and the HTML report built (reports/report.html, git-ignored: it
# bundles the committed figures, ~8 MB).
#
# An interrupted or failed run leaves every committed output in place: Snakemake deletes a job's
# outputs before it reruns it (--forceall: every job) and those of a failed or interrupted job.
# The tracked figures/ and reports/ are saved first (tar keeps their times) and any missing when
# the recipe ends, however it ends (an error, Ctrl-C, SIGTERM, SIGHUP), is put back as it was;
# `git status` then shows only what finished jobs rewrote. A put-back file keeps its old time, so
# the next run rebuilds it. SIGKILL cannot be caught: `git checkout -- figures reports` then.
reproduce: $(STAMP)
	@backup=$$(mktemp "$${TMPDIR:-/tmp}/cablefk-reproduce.XXXXXX") || exit 1; \
	git ls-files -z -- figures reports | tar --null -T - -cf "$$backup" || { rm -f "$$backup"; exit 1; }; \
	restore() { \
	  missing=$$(git ls-files --deleted -- figures reports | wc -l); \
	  if [ "$$missing" -gt 0 ]; then \
	    git ls-files -z --deleted -- figures reports | tar -xf "$$backup" --null -T - && \
	    echo "make reproduce: put back $$missing committed output(s) the run had removed; git status shows what finished jobs rewrote" >&2; \
	  fi; rm -f "$$backup"; }; \
	trap 'status=$$?; trap - EXIT; restore; exit $$status' EXIT; \
	trap 'exit 130' INT; trap 'exit 143' TERM; trap 'exit 129' HUP; \
	full=1; force=--forceall; [ -d results ] && full=0 && force=; started=$$($(BIN)/python -c 'import time; print(time.time())'); \
	$(BIN)/snakemake --workflow-profile workflow/profiles/default --cores $(CORES) --configfile config.yaml $$force && \
	{ [ $$full = 0 ] || $(BIN)/python -m cablefk.report.provenance full-rebuild reports/full_rebuild.json --started $$started; } && \
	$(BIN)/python -m cablefk.report.readme README.md headline=reports/headline.md && \
	$(BIN)/snakemake --cores 1 --configfile config.yaml --report reports/report.html

# Two tiers: `make test-fast` runs the unit and property tests (not the smoke pipeline runs,
# marked slow, nor the further cases and costlier checks marked extended: tests/conftest.py's
# fast_tier_runs); `make test` runs lint, then everything, and requires the compiled FK kernel
# (CABLEFK_REQUIRE_EXTENSION=1: here a C compiler is part of the set-up), as .ci/run does.
# Did the rebuild reproduce the committed results? Compares reports/ and figures/ with git
# HEAD (REV=<revision>, or AGAINST=<folder> holding reports/ and figures/) within the
# tolerances of workflow/data/tolerances.yaml; timings are listed, not compared. Recomputes
# nothing. ONLY="figures/fig05_workspace_intersection.png" checks just a partial rebuild.
REV     ?= HEAD
TOLERANCES := workflow/data/tolerances.yaml
verify: $(STAMP)
	$(BIN)/python -m cablefk.report.verify --spec $(TOLERANCES) --rev $(REV)$(if $(AGAINST), --against $(AGAINST))$(if $(ONLY), --only $(ONLY))

# Refresh the smoke references that `make test` compares the smoke run's tables with
# (tests/data/smoke_reference/reports/): run after a change that is meant to move a number,
# then commit them with that change.
SMOKE_DIR := $(shell mktemp -u /tmp/cablefk_smoke_reference.XXXXXX)
smoke-reference: $(STAMP)
	$(BIN)/snakemake -s $(CURDIR)/Snakefile --directory $(SMOKE_DIR) \
		--configfile $(CURDIR)/tests/smoke_config.yaml --cores 2 --quiet rules
	$(BIN)/python -m cablefk.report.verify --spec $(TOLERANCES) --ours $(SMOKE_DIR) \
		--refresh tests/data/smoke_reference reports
	rm -rf $(SMOKE_DIR)

test: lint
	CABLEFK_REQUIRE_EXTENSION=1 $(BIN)/python -m pytest -q -m "not sweep"

# The sweeps too long for make test (marker `sweep`: the compiled-vs-numpy exact FK on 12,600
# queries, ~45 s); .ci/run and make mutation-c run them.
test-sweep: $(STAMP)
	CABLEFK_REQUIRE_EXTENSION=1 $(BIN)/python -m pytest -q -m sweep

# test-fast spreads the unit tests over 2 workers (pytest-xdist, pinned in the lock; TEST_JOBS=1
# runs them in one process). `make test` stays one process: there the smoke runs, started in
# threads at collection (tests/conftest.py), keep the second core busy.
TEST_JOBS ?= 2
test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow and not extended" $(if $(filter-out 1,$(TEST_JOBS)),-n $(TEST_JOBS))

# The smoke pipeline through workflow/profiles/slurm on a real single-node SLURM that
# tests/slurm/single_node.sh brings up (as root; it installs Debian's SLURM if missing) and
# tears down; prints "SKIPPED" and succeeds where it cannot (not root, no apt-get).
# Not part of `make test`.
test-slurm: $(STAMP)
	tests/slurm/single_node.sh $(BIN)/python -m pytest -q -p no:cacheprovider -s -m slurm --basetemp=/tmp/cablefk-test-slurm tests/test_slurm.py

lint: $(STAMP)
	$(BIN)/ruff check src tests workflow
	$(BIN)/snakemake --lint --configfile config.yaml

clean-results:
	rm -rf results .snakemake

# Mutation testing (docs/mutation.md): slow, so never part of `make test`. mutmut comes from
# its own lock; [tool.mutmut] in pyproject.toml names the modules and the fast tests it runs.
# MUTANTS narrows the run to mutant-name globs (e.g. MUTANTS='cablefk.report.comparison*');
# MUTATION_JOBS workers, each niced, one by default: the machine is shared.
MUTANTS       ?=
MUTATION_JOBS ?= 1
mutation: $(STAMP) requirements-mutation.lock
	$(BIN)/python -m pip install --quiet --progress-bar off -r requirements-mutation.lock
	OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 nice -n 15 $(BIN)/mutmut run --max-children $(MUTATION_JOBS) $(MUTANTS)
	$(BIN)/python tests/mutation_score.py mutants
	$(MAKE) mutation-c

# The C exact FK (physics/_exactfk.c) through the differential test: hand-written mutants,
# each built into a temporary copy of src/ (tests/mutation_c.py; the fast tier and the full
# sweep: ~10 s a killed mutant, ~45 s a survivor, ~8 min in all).
mutation-c: $(STAMP) test-sweep
	OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 nice -n 15 $(BIN)/python tests/mutation_c.py
