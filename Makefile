# Two commands on a fresh machine with python3 (3.11+): `make demo` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.xt28-installed
RUNS   := bags/demo
BRIDGE := xt28_sim/physics/xt28-bullet-bridge.so

.PHONY: demo test test-fast kernels lint format bench constraints clean

$(STAMP): setup.py setup.cfg constraints.txt
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "xt28 needs Python 3.11 or newer, found " + sys.version.split()[0])'
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c constraints.txt pip setuptools wheel
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --use-pep517 -c constraints.txt -e '.[ros,dev]'
	touch $@

# The compiled stepping loop's way into pybullet (its C API, through a plugin of its own):
# built against the installed pybullet and its source distribution's headers.
$(BRIDGE): xt28_sim/physics/bullet_bridge.cpp tools/build_bullet_bridge.py $(STAMP)
	$(BIN)/python tools/build_bullet_bridge.py

# The kernels the first runs and the quick study need, compiled once per machine into numba's
# cache (about a minute on 2 cores; a second call returns at once): see `xt28 compile --help`.
kernels: $(STAMP) $(BRIDGE)
	$(BIN)/xt28 compile --workers 2

demo: kernels
	rm -rf $(RUNS)/study_quick
	$(BIN)/xt28 study --quick --workers 2 --out $(RUNS)/study_quick
	@echo "report: $(RUNS)/study_quick/report/report.html"

# Two passes: what computes runs on every logical CPU (pytest-xdist, a test file per worker, so a
# module's fixtures are built once), then the tests of live ROS traffic on the wall clock run
# alone, where no other load skews their timing.
test: kernels lint
	$(BIN)/python -m pytest -n logical --dist loadfile -m "not live"
	$(BIN)/python -m pytest -m live

# The suite without the tests marked slow (about a minute): for the edit-test loop, not a gate.
test-fast: kernels lint
	$(BIN)/python -m pytest -m "not slow"

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports --no-cache

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

# `make bench RECORD=--record` also writes each benchmark's figures to docs/measured/, which the
# docs quote (test/unit/test_docs.py then says which sentences to bring up to date).
RECORD ?=
bench: kernels
	$(BIN)/python bench/metrics_throughput.py $(RECORD)
	$(BIN)/python bench/sim_realtime.py $(RECORD)
	$(BIN)/python bench/startup.py $(RECORD)
	$(BIN)/python bench/recording.py $(RECORD)
	$(BIN)/python bench/graph.py $(RECORD)
	$(BIN)/python bench/study_workers.py $(RECORD)
	$(BIN)/python bench/calibration.py $(RECORD)

# Re-pin every dependency from a fresh resolve of setup.py (run after changing dependencies).
constraints:
	rm -rf build/pin-venv
	$(PYTHON) -m venv build/pin-venv
	build/pin-venv/bin/python -m pip install --quiet --disable-pip-version-check -U pip setuptools wheel
	build/pin-venv/bin/python -m pip install --quiet --disable-pip-version-check --use-pep517 '.[ros,dev]'
	{ echo '# Pinned versions of every dependency (pip constraints), Python 3.11, x86_64.'; \
	  echo '# Regenerate with `make constraints` after changing setup.py.'; \
	  build/pin-venv/bin/python -m pip freeze --all | grep -v '^xt28'; } > constraints.txt
	rm -rf build/pin-venv

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .ruff_cache $(BRIDGE)
