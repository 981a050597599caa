# The two commands for a fresh machine: `make repro` and `make test`.
VENV ?= .venv
PY := $(VENV)/bin/python
DVC := $(abspath $(VENV))/bin/dvc
# train@ stages side by side: one per core, as many as memory holds (one paper-scale configuration
# peaks at ≈ 3.6 GB: 4 GB a job). `make repro JOBS=1` trains one at a time.
JOBS ?= $(shell python3 -c "import os; print(max(1, min(os.cpu_count() or 1, os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') // (4 * 2**30))))")
SMOKE_DIR ?= .smoke
# The stages run `python stages/...`: the venv's python, whether or not the shell activated it.
export PATH := $(abspath $(VENV))/bin:$(PATH)

.PHONY: install test test-slow lint repro keep smoke worker assemble clean

$(VENV)/.installed: pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install -q -e '.[dev]'
	touch $@

install: $(VENV)/.installed

test: install
	$(PY) -m pytest -q

# Learning checks that take minutes; left out of `make test`.
test-slow: install
	$(PY) -m pytest -q -m slow -s -n 0

lint: install
	$(VENV)/bin/ruff check src stages tests benchmarks

# Both grids (src/maddpgx/grids.py) and the extra blocks (params.extra.yaml): first params.maddpg.yaml from
# params.yaml (grid_params) and the blocks' params files (extra_params). DVC has no `repro --jobs`:
# scripts/repro_train.sh restores the train stages (train@, train_maddpg@, train_extra@) kept in
# data/store, skips those whose only change is missing data (git has their summary), and trains the
# rest JOBS at a time. Then the summary stages the same way, and last the
# stages after them, each on its own (-s) and without --allow-missing (which would skip a missing
# report), on what git keeps.
repro: install
	$(DVC) repro -s grid_params extra_params
	scripts/repro_train.sh $(JOBS)
	$(DVC) repro --allow-missing --glob -s 'summary@*' 'summary_maddpg@*' 'summary_extra@*'
	$(DVC) stage list --name-only | grep -v -E '^(train|summary)(_[a-z]+)?@|^(grid|extra)_params$$' | xargs $(DVC) repro -s

# Finished train stages into the local DVC remote data/store (git-ignored); dvc.lock staged for a commit.
# CONFIGS of both grids, or of one with GRID=port or GRID=maddpg.
keep: install
	scripts/keep.sh $(CONFIGS)

# The small profile: the same stages on params.smoke.yaml, in a scratch copy; reports in $(SMOKE_DIR)/reports.
smoke: install
	scripts/pipeline_copy.sh $(SMOKE_DIR) params.smoke.yaml params.extra.smoke.yaml
	cd $(SMOKE_DIR) && $(MAKE) -f $(CURDIR)/Makefile repro VENV=$(abspath $(VENV)) JOBS=$(JOBS)

# Several machines (docs/several-machines.md): a worker trains CONFIGS and pushes them
# with the run cache; the assembler restores every trained stage from the remote and runs the rest.
worker: install
	scripts/worker.sh $(CONFIGS)

assemble: install
	$(DVC) repro --pull

clean:
	rm -rf $(SMOKE_DIR)
