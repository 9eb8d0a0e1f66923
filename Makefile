# CAN-DYN backseat navigation: the four entry points a new user needs.
#   make deps   install the Debian packages (idempotent, quiet when present)
#   make build  catkin_make the workspace (Release, -Wall -Wextra)
#   make test   every gtest and rostest plus lint; ends with "N passed, N failed"
#   make demo   navigate the bundled dive with every estimator variant; table + figures
#               (GUI=1: then replay it through the can_nav nodelet in rviz; RATE=10)
#   make robustness  can_dyn with two identified models on the dives and 23 harder copies
#   make bench  a benchmark, not a test: evaluate and identify wall times, the nodelet at real
#               time (CPU, RSS, latency); one table (REALTIME=0 skips the 5 min real-time part)
#   make fuzz   build and run every libFuzzer target (ASan + UBSan) for FUZZ_S seconds each
#               (default 60; FUZZ_PARALLEL=1 runs them at once; docs/fuzzing.md). Needs no
#               catkin build; installs clang and its sanitizer runtimes when they are missing
#   make dives  unpack the dives shipped in data/dives/ into $(WS)/build/dives (make build does it)
# The dives come from data/dives/ (unpacked once into the build tree), with any other dive in
# ../shared/datasets linked in beside them. DATASETS=/path (or CAN_DATASETS=/path) reads a
# folder of dives instead; DIVE=/path/to/dive picks the demo's dive.
SHELL := /bin/bash
# catkin needs Debian's python3 (with catkin_pkg), not whatever python3 is first on PATH.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)

WS       ?= catkin_ws
DIVES_DIR := $(abspath $(WS)/build/dives)
DATASETS ?= $(or $(CAN_DATASETS),$(DIVES_DIR))
DIVE     ?= $(DATASETS)/lawnmower_a
OUT      ?= out/demo
JOBS     ?= $(shell nproc)

FUZZ_S   ?= 60

.PHONY: deps build dives test demo robustness bench lint format fuzz clean

deps:
	@scripts/install_deps.sh

build: deps
	@scripts/build.sh $(WS) $(JOBS)
	@scripts/dives.sh $(DIVES_DIR)

dives:
	@scripts/dives.sh $(DIVES_DIR)

test: build
	@CAN_DATASETS="$(DATASETS)" scripts/run_tests.sh $(WS)

demo: build
	@scripts/demo.sh $(WS) "$(DIVE)" "$(OUT)"

robustness: build
	@scripts/robustness.sh $(WS) "$(DATASETS)" out/robustness

bench: build
	@scripts/bench.sh $(WS) "$(DATASETS)" out/bench

lint:
	@scripts/lint.sh

fuzz:
	@FUZZ_S="$(FUZZ_S)" scripts/fuzz.sh

format:
	@find $(WS)/src -regex '.*\.\(h\|cpp\)' | xargs clang-format -i

clean:
	rm -rf $(WS)/build $(WS)/devel $(WS)/install
