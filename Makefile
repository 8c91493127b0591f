# drs_ros: `make run` (the main job on the shipped data) and `make test` (the whole suite).
# Both create .venv with the pinned dependencies first.

PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
OUT    ?= out

.PHONY: help venv run test lint bench bags check-shared clean keystore

help:
	@echo "make run    - set up .venv, play the SUMO highway bag into risk_node over loopback, record /drs/risk"
	@echo "make test   - set up .venv, run the whole test suite"
	@echo "make lint   - ruff"
	@echo "make bench  - the benchmark scripts that need no DDS (JSON on stdout)"
	@echo "make keystore - SROS2 keystore for the enclaves of risk_node and v2x_bridge in ./keystore (SECURITY.md)"
	@echo "make venv   - only the set-up: .venv, and the interface packages built into it"

INTERFACES := $(wildcard msg_adapters/interfaces/*.cmake msg_adapters/interfaces/*/package.xml \
                          msg_adapters/interfaces/*/CMakeLists.txt msg_adapters/interfaces/*/msg/*.msg)

# The venv, then the interface packages (Autoware, derived_object_msgs, drs_msgs) built into it (cmake + a C
# compiler; skipped where a ROS installation already has them, or the venv holds a build of the same sources).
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

# Three workers on this 2-core machine: a third of the suite waits on real-time playback and process starts, so
# a third worker fills the cores (7:44 against 9:41 with two, docs/development.md).
test: $(STAMP)
	$(BIN)/python -m pytest -q -n 3 --dist worksteal --durations=25 test

lint: $(STAMP)
	$(BIN)/ruff check .

# The benchmarks that need no DDS (node_latency.py and soak.py start risk_node: run them by hand).
BENCHES := core_tick replay conflicts fusion dense calibration vs_sumo conflicts_vs_sumo scale
bench: $(STAMP)
	@for b in $(BENCHES); do echo "# bench/$$b.py"; $(BIN)/python bench/$$b.py || exit 1; done

KEYSTORE ?= keystore
keystore: $(STAMP)
	$(BIN)/python -m drs_ros.cli.security keystore --out $(KEYSTORE)

clean:
	rm -rf $(VENV) build install log $(OUT) *.egg-info

# The datasets the shipped bags are made from (README, "Data and licences"); elsewhere: make bags SHARED=DIR.
SHARED ?= ../shared/data
SUMO_TRACKS := sumo_highway/01_tracks.csv
PLATOON := openacc_cc0_platoon/platoon.csv
BAG_SOURCES := $(SUMO_TRACKS) $(PLATOON)
bags: check-shared $(STAMP)
	$(BIN)/python -m drs_ros.cli.bag convert --format highd $(SHARED)/$(SUMO_TRACKS) --out bags/sumo_highway
	$(BIN)/python -m drs_ros.cli.bag convert --format openacc $(SHARED)/$(PLATOON) --out bags/openacc_platoon

# Before the venv: a missing data folder is one clear line, not a traceback after minutes of set-up.
check-shared:
	@for f in $(BAG_SOURCES); do test -f "$(SHARED)/$$f" || { \
	  echo "make bags: $(SHARED)/$$f not found; give the folder of the shipped data with make bags SHARED=DIR" >&2; \
	  exit 2; }; done
