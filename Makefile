# LinguaFluid: `make run` runs the main job end to end, `make test` the test suite; both set up .venv first.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
MODELS ?= all-mpnet-base-v2 all-MiniLM-L6-v2
TORCH_VERSION := 2.13.0

TASK ?= pendulum
CONFIG ?=
TIMESTEPS ?= 160000
EVAL_EPISODES ?= 20

.PHONY: setup link models tools test test-all test-busy lint typecheck lock run bench validate clean

setup: $(STAMP) link models tools

# Debian's docker-compose validates docker-compose.yml in the tests (no Docker engine is needed for that);
# Debian's chromium runs the dashboard's browser tests (playwright drives it; no browser is downloaded);
# HAProxy is the Zenoh router's guard (`linguafluid router --guard`, as `make run` and docker-compose.yml run it).
DEBIAN_TOOLS := docker-compose chromium haproxy
tools:
	@missing=""; for tool in $(DEBIAN_TOOLS); do command -v $$tool >/dev/null || missing="$$missing $$tool"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	  else echo "install the Debian packages$$missing (docker-compose validates docker-compose.yml," \
	    "chromium runs the dashboard's browser tests, haproxy guards the Zenoh router)" >&2; exit 1; fi; fi

# torch first and pinned: any unpinned torch request pulls a multi-GB CUDA build on these machines.
# Then every other dependency at the version and hash locks/dev.txt records, and the two packages installed without
# their dependencies (locks/without-deps.txt: controlgym's stale pins, rl_zoo3's hyperparameter files); `link`
# installs the project itself.
$(STAMP): pyproject.toml locks/dev.txt locks/without-deps.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet torch==$(TORCH_VERSION)
	$(PY) -m pip install --quiet --require-hashes -r locks/dev.txt
	$(PY) -m pip install --quiet --no-deps --require-hashes -r locks/without-deps.txt  # why: see the file
	rm -f $(PACKAGE_FILES)  # (pyproject.toml may name other packages: link again)
	touch $(STAMP)

# The project as a strict editable install: build/__editable__.linguafluid-*/linguafluid/ holds a link to each file
# of services/ and proto/, a folder that mypy, pyright and editors follow (setuptools' default editable install maps
# the package through an import hook, which no static tool runs). A link per file: a module added or removed needs
# the tree laid out again, which this does when the list of files has changed (an edit to a file needs nothing).
PACKAGE_FILES := $(VENV)/.package-files
link: $(STAMP)
	@find services proto -type f ! -path '*/__pycache__/*' | LC_ALL=C sort > $(PACKAGE_FILES).now
	@cmp -s $(PACKAGE_FILES).now $(PACKAGE_FILES) || { \
	  echo "linking the package's files (a strict editable install)"; \
	  out=$$($(PY) -m pip install --quiet --no-deps -e . --config-settings editable_mode=strict 2>&1) \
	    || { echo "$$out"; exit 1; }; }  # (setuptools' warnings about the dashboard's static files: only on failure)
	@mv $(PACKAGE_FILES).now $(PACKAGE_FILES)

# The locks: one per image (locks/<service>.txt) and one for development, every package pinned with its hashes
# by uv; torch stays out of them (pinned above, its CPU build). Run after changing pyproject.toml's dependencies.
LOCKS := dev embedder sim trainer dashboard
TORCH_SOURCE ?= $(if $(wildcard /opt/wheels/torch-*),--find-links /opt/wheels,--extra-index-url https://download.pytorch.org/whl/cpu)
lock:
	test -x .lockvenv/bin/uv || ($(PYTHON) -m venv .lockvenv && .lockvenv/bin/pip install --quiet uv)
	echo "torch==$(TORCH_VERSION)+cpu" > .lockvenv/torch-override.txt
	for extra in $(LOCKS); do \
	  .lockvenv/bin/uv pip compile pyproject.toml --extra $$extra --generate-hashes --python-version 3.11 \
	    --python-platform x86_64-manylinux_2_28 $(TORCH_SOURCE) --override .lockvenv/torch-override.txt \
	    --no-emit-package torch --no-emit-package linguafluid --no-header --quiet -o locks/$$extra.txt || exit 1; \
	done

models: $(STAMP)
	$(PY) -m linguafluid.embedder.models fetch $(MODELS)

# The suite on both cores: its slowest files mostly wait on the processes they start (routers, workers, the
# embedder, a browser). --dist loadgroup with tests/conftest.py's groups keeps each file on one worker, so a
# module's fixtures start once, and the mpnet embedder's files on one, so it loads once.
TEST_WORKERS ?= 2
test: setup
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .
	$(MAKE) --no-print-directory typecheck
	$(PY) -m pytest -q -n $(TEST_WORKERS) --dist loadgroup

# mypy over services/ and proto/ as the package they install (pyproject.toml's [tool.mypy]); it reports the files
# under their own paths, not the links'.
typecheck: link
	@set -o pipefail; $(VENV)/bin/mypy -p linguafluid 2>&1 \
	  | sed -e 's|^build/__editable__[^/]*/linguafluid/proto/|proto/|' -e 's|^build/__editable__[^/]*/linguafluid/|services/|'

# `make test` while two busy loops hold both cores: the suite must not depend on an idle machine.
test-busy: setup
	@python3 -c 'while True: pass' & first=$$!; python3 -c 'while True: pass' & second=$$!; \
	trap "kill $$first $$second" EXIT; echo "two busy loops: pids $$first $$second"; $(MAKE) test

# The long validations and big-model checks, behind the `slow` marker.
test-all: setup
	$(PY) -m pytest -q -m "slow or not slow"

lint: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .

# The main job: the docker-compose.yml topology as local processes (router, embedder, workers, trainer);
# semantic-reward PPO on $(TASK) for $(TIMESTEPS) steps, then evaluation and the table row. CONFIG=FILE trains
# any config instead (a Gymnasium id's on the generic worker), e.g. the one `linguafluid prompts propose` wrote.
run: setup
	@echo "linguafluid: the live dashboard is on http://localhost:$${LF_DASHBOARD_PORT:-8200}/?key=<dashboard.key> while the run lasts"
	LF_TIMESTEPS=$(TIMESTEPS) LF_EVAL_EPISODES=$(EVAL_EPISODES) \
	  $(VENV)/bin/linguafluid up --exit-code-from trainer $(if $(CONFIG),--config $(CONFIG),--task $(TASK))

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
	rm -rf $(VENV) build .pytest_cache .ruff_cache .mypy_cache
