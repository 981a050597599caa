# The two commands for a fresh machine: `make repro` and `make test`.
VENV ?= .venv
PY := $(VENV)/bin/python
JOBS ?= 1

.PHONY: install test test-slow lint repro smoke clean

$(VENV)/.installed: pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install -q -e '.[dev]'
	touch $@

install: $(VENV)/.installed

test: install
	$(PY) -m pytest -q

test-slow: install
	$(PY) -m pytest -q -m slow -s

lint: install
	$(VENV)/bin/ruff check src stages tests benchmarks
