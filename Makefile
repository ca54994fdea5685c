# make test: set everything up on a fresh machine and run the tests.
# make walk: set everything up and run the reference walking trial (Table 4.3).
SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
STAMP := $(VENV)/.installed
BUILD_STAMP := ros2_ws/install/.built
SOURCES := $(shell find src config third_party -name '*.py' -o -name 'package.xml' -o -name 'setup.cfg' -o -name '*.urdf' -o -name '*.yaml' -o -name '*.msg' -o -name 'CMakeLists.txt' 2>/dev/null)
RUN := source ./env.sh &&

.PHONY: all build test test-fast walk bench clean

all: build

$(STAMP): requirements.txt
	@command -v $(PYTHON) >/dev/null || { echo "$(PYTHON) is required (the ROS wheels are built for CPython 3.11)"; exit 1; }
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --disable-pip-version-check -q -r requirements.txt
	$(VENV)/bin/python tools/wheel_cmake_paths.py
	touch $@

# Interface packages (tf2_msgs where the environment has none) are CMake packages: they need a C/C++
# compiler and CMake >= 3.21, and the venv on AMENT_PREFIX_PATH (where the wheels' typesupports are indexed).
$(BUILD_STAMP): $(STAMP) $(SOURCES) Makefile
	@command -v cc >/dev/null && command -v c++ >/dev/null && command -v cmake >/dev/null || { echo "building the \
	interface packages needs a C/C++ compiler and CMake >= 3.21 (e.g. apt install build-essential cmake)"; exit 1; }
	set -o pipefail; $(RUN) export AMENT_PREFIX_PATH="$$VIRTUAL_ENV$${AMENT_PREFIX_PATH:+:$$AMENT_PREFIX_PATH}" && \
	  paths="../src $$(python tools/interface_paths.py)" && cd ros2_ws && \
	  colcon --log-base log build --base-paths $$paths --symlink-install --cmake-args -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=Release 2>&1 | tail -n 5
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
