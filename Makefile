# Set-up is part of every target: a fresh clone needs only `make demo` or `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
BACKENDS := $(wildcard plugins/*_backend)

.PHONY: setup demo test test-fast bench lint

$(BIN)/python:
	@$(PY) -m venv $(VENV)
	@$(BIN)/python -m pip install -q --upgrade pip > $(VENV)/setup.log 2>&1 || (cat $(VENV)/setup.log; exit 1)

# pip's own output goes to .venv/setup.log (printed only if the install fails).
setup: $(BIN)/python
	@echo "setup: locoframe, its engine plugins ($(notdir $(BACKENDS))) and the test tools into $(VENV)/"
	@$(BIN)/pip install -e ".[test,ray,gym,video]" $(foreach b,$(BACKENDS),-e $(b)) \
		> $(VENV)/setup.log 2>&1 || (cat $(VENV)/setup.log; exit 1)
	@# compile the numba kernels once (cached beside their modules), not in the first walk:
	@# 2 s reach past the default gait's start-up ramp, where the CPG and the sensors run
	@for b in mujoco pybullet dart; do $(BIN)/locoframe walk --backend $$b --controller cpg \
		--feedback-gains 0.01,0.01 --duration 2 --json > $(VENV)/warm.log 2>&1 \
		|| { cat $(VENV)/warm.log; exit 1; }; done
	@$(BIN)/locoframe walk --duration 0.1 --json > $(VENV)/warm.log 2>&1 \
		|| { cat $(VENV)/warm.log; exit 1; }

# The main job on the defaults: stand, physics check and a 20 s HOAP-2 walk on every installed
# engine, side by side.
demo: setup
	@$(BIN)/locoframe compare

# The whole test suite: core, every backend's conformance suite, examples; one worker per core
# (pytest-xdist; a test class and its class-scoped engine stay on one worker).
test: setup
	$(BIN)/python -m pytest -n auto --dist loadscope --durations=15

# The core of the suite while working: every test not marked slow, engines on MuJoCo only
# (tests parametrized over engines run on MuJoCo; the MuJoCo plugin's conformance suite on the
# HOAP-2). `make test` stays the whole suite.
test-fast: setup
	LOCOFRAME_TEST_BACKENDS=mujoco $(BIN)/python -m pytest -n auto --dist loadscope -m "not slow" \
		--durations=10 tests plugins/mujoco_backend

bench: setup
	$(BIN)/python benchmarks/bench_step_rate.py
	$(BIN)/python benchmarks/bench_cpg.py
	$(BIN)/python benchmarks/bench_feedback.py
	$(BIN)/python benchmarks/bench_gym.py

lint: setup
	$(BIN)/ruff check .
