# The README's commands. Each target installs the Debian packages it needs (apt-get update only
# when something is missing), configures and builds the release preset, then does its job.
# Everything is idempotent: with all installed and built, `make test` starts testing in seconds.

SHELL := /bin/bash
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= 2

# Core libraries, test/bench tools, and benchmark peers (perf/ only). See DEPENDENCIES.md.
PACKAGES := cmake ninja-build g++ pkg-config libeigen3-dev libsimbody-dev libembree-dev libtbb-dev \
  libsuitesparse-dev cyclonedds-dev cyclonedds-tools libyaml-cpp-dev libcli11-dev libpng-dev \
  libtinyobjloader-dev liburdfdom-dev liborocos-kdl-dev libgtest-dev libgmock-dev libbenchmark-dev \
  libboost-dev liboctomap-dev libompl-dev libboost-serialization-dev libboost-filesystem-dev \
  libboost-system-dev zlib1g-dev

RUN_CONFIG ?= config/simenv1_free_flyer.yaml
export CYCLONEDDS_URI ?= file://$(CURDIR)/config/dds/loopback.xml

.PHONY: deps configure build test run bench tsan format clean

deps:
	@missing=$$(dpkg-query -W -f='$${Package} $${Status}\n' $(PACKAGES) 2>/dev/null \
	    | awk '$$NF != "installed" {print $$1}'; \
	  for p in $(PACKAGES); do dpkg-query -W $$p >/dev/null 2>&1 || echo $$p; done); \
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

test: build
	ctest --preset $(PRESET)

run: build
	$(BUILD_DIR)/bin/vantage run $(RUN_CONFIG)

bench: build
	@for b in $(BUILD_DIR)/bin/bench_*; do echo "== $$b"; $$b || exit 1; done

# The runtime's concurrency tests under ThreadSanitizer (.ci/run calls this after `make test`).
tsan: deps
	cmake --preset tsan
	cmake --build --preset tsan -j $(JOBS)
	ctest --preset tsan

format:
	@git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i

clean:
	rm -rf build
