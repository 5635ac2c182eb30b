# The README's commands. Each target installs the Debian packages it needs (apt-get update only
# when something is missing), configures and builds the release preset, then does its job.
# Everything is idempotent: with all installed and built, `make test` starts testing in seconds.

SHELL := /bin/bash
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= 2

# Core libraries, test/bench tools, benchmark peers (perf/ only), openssl (vantage security
# init) and three.js (report.html's viewer). See DEPENDENCIES.md.
PACKAGES := cmake ninja-build g++ pkg-config libeigen3-dev libsimbody-dev libembree-dev libtbb-dev \
  libsuitesparse-dev cyclonedds-dev cyclonedds-tools libyaml-cpp-dev libcli11-dev libpng-dev \
  libtinyobjloader-dev liburdfdom-dev liborocos-kdl-dev libgtest-dev libgmock-dev libbenchmark-dev \
  libboost-dev liboctomap-dev libompl-dev libboost-serialization-dev libboost-filesystem-dev \
  libboost-system-dev zlib1g-dev openssl libjs-three
# The browser test of report.html (make test): headless Chromium driven over WebDriver.
TEST_PACKAGES := chromium chromium-driver
# The fuzz build (make fuzz): clang with libFuzzer and the sanitizer runtimes.
FUZZ_PACKAGES := clang libclang-rt-14-dev
FUZZ_SECONDS ?= 60
FUZZ_SEED ?=

RUN_CONFIG ?= config/simenv1_free_flyer.yaml
export CYCLONEDDS_URI ?= file://$(CURDIR)/config/dds/loopback.xml

.PHONY: deps test-deps fuzz-deps configure build test run bench tsan asan asan-ci fuzz soak format clean

deps:
	@$(MAKE) --no-print-directory install-packages WANTED="$(PACKAGES)"
test-deps: deps
	@$(MAKE) --no-print-directory install-packages WANTED="$(TEST_PACKAGES)"
fuzz-deps: deps
	@$(MAKE) --no-print-directory install-packages WANTED="$(FUZZ_PACKAGES)"

.PHONY: install-packages
install-packages:
	@missing=$$(dpkg-query -W -f='$${Package} $${Status}\n' $(WANTED) 2>/dev/null \
	    | awk '$$NF != "installed" {print $$1}'; \
	  for p in $(WANTED); do dpkg-query -W $$p >/dev/null 2>&1 || echo $$p; done); \
	missing=$$(echo $$missing | tr ' ' '\n' | sort -u | tr '\n' ' '); \
	if [ -n "$${missing// /}" ]; then \
	  echo "installing Debian packages: $$missing"; \
	  SUDO=; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(BUILD_DIR)/build.ninja: CMakeLists.txt CMakePresets.json | deps
	cmake --preset $(PRESET)

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build --preset $(PRESET) -j $(JOBS)

test: build test-deps
	ctest --preset $(PRESET)

run: build
	$(BUILD_DIR)/bin/vantage run $(RUN_CONFIG)

bench: build
	@for b in $(BUILD_DIR)/bin/bench_*; do echo "== $$b"; $$b || exit 1; done

# The concurrency tests under ThreadSanitizer (.ci/run calls this after `make test`): the runtime's,
# the map snapshots', and short threaded closed loops of every component (no DDS in this build).
tsan: deps
	cmake --preset tsan
	cmake --build --preset tsan -j $(JOBS)
	ctest --preset tsan

# 200 reduced closed loops in one process: memory, descriptors, threads (tests/integration).
soak: build
	ctest --preset soak

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer (well over an hour here: the
# end-to-end runs take about 8 x longer than in release, and the tests whose simulated robot runs
# against the wall clock slow it by as much: kSanitizerSlowdown, tests/testing/sanitizers.hpp).
asan: fuzz-deps test-deps
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan

# CI's share of it (.ci/run): every test but these long end-to-end runs (1-15 min each under
# ASan; soak_short runs in `make test`). Their code paths run under ASan in CI all the same, in
# shorter runs: results_test's writers, the injected-fault loops, the controller's fault tests.
ASAN_LONG_TESTS := ClosedLoopTest\.(DistanceToCam|RandomFrontier)CompletesSimenv1|ClosedLoopTest\.GlobalTourCompletesApartment|ClosedLoopTest\.Arm|ObjectLoopTest\.|TelemetryRunTest\.ObjectStats|experiment_smoke_suite|ExperimentCommandTest\.Smoke|ControllerTest\.(TwoProcesses|DrivesTheArm)|DdsSecurityTest\.TheAuthorisedPair|soak_short
asan-ci: fuzz-deps test-deps
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -E '$(ASAN_LONG_TESTS)'

# Every libFuzzer target for FUZZ_SECONDS each, one per core at a time (CI: 15 s, FUZZ_SEED=1).
# docs/fuzzing.md.
fuzz: fuzz-deps
	cmake --preset asan
	cmake --build --preset fuzz -j $(JOBS)
	FUZZ_SEED=$(FUZZ_SEED) tests/fuzz/run_fuzzers.sh build/asan $(FUZZ_SECONDS)

format:
	@git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i

clean:
	rm -rf build
