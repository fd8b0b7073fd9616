# LinguaFluid: `make run` runs the main job end to end, `make test` the test suite; both set up .venv first.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
MODELS ?= all-mpnet-base-v2 all-MiniLM-L6-v2
TORCH_VERSION := 2.13.0

.PHONY: setup models test test-all lint run bench clean

setup: $(STAMP) models

# torch first and pinned: any unpinned torch request pulls a multi-GB CUDA build on these machines.
$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet torch==$(TORCH_VERSION)
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

models: $(STAMP)
	$(PY) -m linguafluid.embedder.models fetch $(MODELS)

test: setup
	$(PY) -m ruff check .
	$(PY) -m pytest -q

# The long validations and big-model checks, behind the `slow` marker.
test-all: setup
	$(PY) -m pytest -q -m "slow or not slow"

lint: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .

run: setup
	$(PY) -m linguafluid.demo

bench: setup
	$(PY) bench/embedder.py

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
