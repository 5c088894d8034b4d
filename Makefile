# Quick start (fresh Debian, as root or with sudo):
#   make demo   install deps, build (Release), render examples/ into out/
#   make test   install deps, build, run the whole test suite
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test bench clean

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	bash scripts/demo.sh $(BUILD)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD)/bench/surf2d_bench
	$(BUILD)/bench/distance/surf2d_bench_distance
	if [ -x $(BUILD)/bench/surf2d_bench_viewer ]; then $(BUILD)/bench/surf2d_bench_viewer; fi

clean:
	rm -rf $(BUILD) out
