# drs_ros: `make run` (the main job on the shipped data) and `make test` (the whole suite).
# Both create .venv with the pinned dependencies first.

PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
OUT    ?= out

.PHONY: help venv run test lint bench bags clean keystore

help:
	@echo "make run    - set up .venv, play the SUMO highway bag into risk_node over loopback, record /drs/risk"
	@echo "make test   - set up .venv, run the whole test suite"
	@echo "make lint   - ruff"
	@echo "make bench  - the benchmark scripts that need no DDS (JSON on stdout)"
	@echo "make keystore - SROS2 keystore for risk_node's enclave in ./keystore (SECURITY.md)"
	@echo "make venv   - only the set-up: .venv, and the interface packages built into it"

INTERFACES := $(wildcard msg_adapters/interfaces/*.cmake msg_adapters/interfaces/*/package.xml \
                          msg_adapters/interfaces/*/CMakeLists.txt msg_adapters/interfaces/*/msg/*.msg)

# The venv, then the Autoware / derived_object_msgs interface packages built into it (cmake + a C compiler;
# skipped where a ROS installation already has them, or the venv holds a build of the same sources).
$(STAMP): requirements.txt setup.py setup.cfg $(INTERFACES)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	$(BIN)/python -m msg_adapters.interfaces.build
	touch $@

venv: $(STAMP)

run: $(STAMP)
	$(BIN)/python -m drs_ros.cli.demo --bag bags/sumo_highway --out $(OUT)/risk_live --rate 5 --force

test: $(STAMP)
	$(BIN)/python -m pytest -q test

lint: $(STAMP)
	$(BIN)/ruff check .

# The benchmarks that need no DDS (node_latency.py and soak.py start risk_node: run them by hand).
BENCHES := core_tick replay dense calibration vs_sumo scale
bench: $(STAMP)
	@for b in $(BENCHES); do echo "# bench/$$b.py"; $(BIN)/python bench/$$b.py || exit 1; done

KEYSTORE ?= keystore
keystore: $(STAMP)
	$(BIN)/python -m drs_ros.security keystore --out $(KEYSTORE)

clean:
	rm -rf $(VENV) build install log $(OUT) *.egg-info

SHARED ?= ../shared/data
bags: $(STAMP)
	$(BIN)/python -m drs_ros.cli.bag convert --format highd $(SHARED)/sumo_highway/01_tracks.csv --out bags/sumo_highway
	$(BIN)/python -m drs_ros.cli.bag convert --format openacc $(SHARED)/openacc_cc0_platoon/platoon.csv --out bags/openacc_platoon
