# arcrl_sumo: every target bootstraps the local virtual environment when it is missing.
PYTHON ?= python3
VENV ?= .venv
TORCH_SPEC ?= torch==2.13.0
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# Passed through to the CLI by `make train` / `make eval-shift`.
TOWN ?= all
SHIFT ?= combined
METHOD ?= arcrl
PROFILE ?= small
SEED ?= 0
WORKERS ?=
BACKEND ?= local
DEVICE ?= cpu
PYTEST_ARGS ?=

.PHONY: venv test test-slow lint format networks bench train eval-shift clean

venv: $(STAMP)

# torch goes in first, by its pinned spec, so that the package's own `torch>=` range is
# already satisfied and pip never pulls a multi-GB CUDA build.
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet "$(TORCH_SPEC)"
	$(BIN)/python -m pip install --quiet -e ".[dev,ray]"
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest -q $(PYTEST_ARGS)

test-slow: $(STAMP)
	$(BIN)/python -m pytest -q -m slow $(PYTEST_ARGS)

lint: $(STAMP)
	$(BIN)/ruff check arcrl_sumo tests benchmarks
	$(BIN)/ruff format --check arcrl_sumo tests benchmarks

format: $(STAMP)
	$(BIN)/ruff check --fix arcrl_sumo tests benchmarks
	$(BIN)/ruff format arcrl_sumo tests benchmarks

# Rebuild every library network (plain-XML sources and .net.xml) from its recipe.
networks: $(STAMP)
	$(BIN)/arcrl networks build

bench: $(STAMP)
	$(BIN)/python -m benchmarks.run

# Train one method on the towns (TOWN=all: every network of the profile's families).
train: $(STAMP)
	$(BIN)/arcrl train --method $(METHOD) --town $(TOWN) --profile $(PROFILE) --seed $(SEED) \
		--backend $(BACKEND) --device $(DEVICE) $(if $(WORKERS),--workers $(WORKERS))

# Evaluate every trained checkpoint under runs/ plus the expert under a named shift.
eval-shift: $(STAMP)
	$(BIN)/arcrl eval-shift --shift $(SHIFT) --profile $(PROFILE) --backend $(BACKEND) \
		$(if $(WORKERS),--workers $(WORKERS))

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache benchmarks/results
