# Quick start (fresh Debian, as root or with sudo):
#   make demo   install deps, build (Release), render examples/ into out/
#   make test   install deps, build, run the whole test suite
#   make test-sanitize   the whole suite built with ASan + UBSan (clang, build-sanitize/)
#   make fuzz   every libFuzzer harness for FUZZ_SECONDS each (the same build)
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
SANITIZE_BUILD ?= build-sanitize
FUZZ_SECONDS ?= 600
FUZZ_SMOKE_SECONDS ?= 30
FUZZERS ?=
CLANG_VERSION ?= 14

.PHONY: all deps configure build demo test bench clean sanitize-configure test-sanitize fuzz-build fuzz fuzz-smoke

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

# One instrumented build serves the sanitizer suite and the fuzzers: clang,
# RelWithDebInfo, every target with ASan + UBSan (any report fails the test
# that triggered it) and libFuzzer coverage (cmake/sanitizers.cmake), in its
# own directory, so the normal GCC build is not affected.
sanitize-configure: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSURF2D_FUZZ=ON \
	  -DCMAKE_C_COMPILER=clang-$(CLANG_VERSION) -DCMAKE_CXX_COMPILER=clang++-$(CLANG_VERSION) \
	  -DSURF2D_BUILD_BENCH=OFF $(CMAKE_FLAGS)

# The whole suite, ASan + UBSan.
test-sanitize: sanitize-configure
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=$${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} \
	  UBSAN_OPTIONS=$${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} ctest --output-on-failure -j $(JOBS)

# The libFuzzer harnesses only (fuzz/README.md).
fuzz-build: sanitize-configure
	cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target surf2d_fuzzers

# Each harness (or those in FUZZERS) for FUZZ_SECONDS; findings in $(SANITIZE_BUILD)/fuzz-findings/.
fuzz: fuzz-build
	bash scripts/fuzz.sh $(SANITIZE_BUILD) $(FUZZ_SECONDS) $(FUZZERS)

# The bounded run .ci/run does: FUZZ_SMOKE_SECONDS (30) per harness.
fuzz-smoke:
	$(MAKE) fuzz FUZZ_SECONDS=$(FUZZ_SMOKE_SECONDS)

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) out
