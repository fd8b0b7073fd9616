# LinguaFluid: `make run` runs the main job end to end, `make test` the test suite; both set up .venv first.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
MODELS ?= all-mpnet-base-v2 all-MiniLM-L6-v2
TORCH_VERSION := 2.13.0

TASK ?= pendulum
TIMESTEPS ?= 160000
EVAL_EPISODES ?= 20

.PHONY: setup models tools test test-all lint run bench validate clean

setup: $(STAMP) models tools

# Debian's docker-compose validates docker-compose.yml in the tests (no Docker engine is needed for that);
# Debian's chromium runs the dashboard's browser tests (playwright drives it; no browser is downloaded).
DEBIAN_TOOLS := docker-compose chromium
tools:
	@missing=""; for tool in $(DEBIAN_TOOLS); do command -v $$tool >/dev/null || missing="$$missing $$tool"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	  else echo "install the Debian packages$$missing (docker-compose validates docker-compose.yml," \
	    "chromium runs the dashboard's browser tests)" >&2; exit 1; fi; fi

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

# The main job: the docker-compose.yml topology as local processes (router, embedder, workers, trainer);
# semantic-reward PPO on $(TASK) for $(TIMESTEPS) steps, then evaluation and the table row.
run: setup
	@echo "linguafluid: the live dashboard is on http://localhost:$${LF_DASHBOARD_PORT:-8200}/ while the run lasts"
	LF_TASK=$(TASK) LF_TIMESTEPS=$(TIMESTEPS) LF_EVAL_EPISODES=$(EVAL_EPISODES) \
	  $(VENV)/bin/linguafluid up --exit-code-from trainer --task $(TASK)

bench: setup
	$(PY) bench/embedder.py
	$(PY) bench/burgers.py
	$(PY) bench/lbm.py
	$(PY) bench/sim.py
	$(PY) bench/train.py

# The LBM solver's full-size validation (Schaefer-Turek, Taylor-Couette, ...), stability map and xi sweep.
validate: setup
	$(PY) bench/lbm_validation.py

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
