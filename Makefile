# make test: set everything up on a fresh machine and run the tests.
# make walk: set everything up and run the reference walking trial (Table 4.3).
SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
STAMP := $(VENV)/.installed
BUILD_STAMP := ros2_ws/install/.built
SOURCES := $(shell find src config -name '*.py' -o -name 'package.xml' -o -name 'setup.cfg' -o -name '*.urdf' -o -name '*.yaml' 2>/dev/null)
RUN := source ./env.sh &&

.PHONY: all build test test-fast walk bench clean

all: build

$(STAMP): requirements.txt
	@command -v $(PYTHON) >/dev/null || { echo "$(PYTHON) is required (the ROS wheels are built for CPython 3.11)"; exit 1; }
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --disable-pip-version-check -q -r requirements.txt
	touch $@

$(BUILD_STAMP): $(STAMP) $(SOURCES)
	set -o pipefail; $(RUN) cd ros2_ws && colcon --log-base log build --base-paths ../src --symlink-install 2>&1 | tail -n 5
	touch $@

build: $(BUILD_STAMP)

test: build
	$(RUN) python -m pytest -q test

test-fast: build
	$(RUN) python -m pytest -q test -m "not graph"

walk: build
	$(RUN) quadruped trial --out bags/walk_ref_$$(date +%Y%m%d-%H%M%S) --duration 20 --pattern ref

bench: build
	$(RUN) quadruped bench

clean:
	rm -rf ros2_ws/build ros2_ws/install ros2_ws/log
