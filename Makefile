# Quick start (fresh Debian, as root or with sudo):
#   make demo   install deps, build (Release), render examples/ into out/
#   make test   install deps, build, run the whole test suite
#   make test-sanitize   the whole suite built with ASan + UBSan (clang, build-sanitize/)
#   make fuzz   every libFuzzer harness for FUZZ_SECONDS each (the same build)
#   (.ci/run: make test, make test-sanitize, make fuzz-smoke; times in fuzz/README.md)
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
SANITIZE_BUILD ?= build-sanitize
FUZZ_SECONDS ?= 600
FUZZ_SMOKE_SECONDS ?= 20
FUZZ_SMOKE_JOBS ?= $(JOBS)
# Default per-test time limits (tests without their own TIMEOUT): a hang
# fails one test instead of eating CI's 90 minutes.
TEST_TIMEOUT ?= 600
SANITIZE_TEST_TIMEOUT ?= 1200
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
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout $(TEST_TIMEOUT)

bench: build
	$(BUILD)/bench/surf2d_bench
	$(BUILD)/bench/distance/surf2d_bench_distance
	if [ -x $(BUILD)/bench/surf2d_bench_viewer ]; then $(BUILD)/bench/surf2d_bench_viewer; fi

# One instrumented build serves the sanitizer suite and the fuzzers: clang,
# every target with ASan + UBSan (any report fails the test that triggered
# it) and libFuzzer coverage (cmake/sanitizers.cmake), in its own directory,
# so the normal GCC build is not affected. -O1 with line tables only (what
# ASan's reports need for file:line): 14 % less compile time than -O2 -g on
# apps/cmd_offset.cpp (21.5 s against 24.9 s; GCC -O3: 19.4 s) and smaller
# links; no benchmarks.
SANITIZE_FLAGS ?= -O1 -gline-tables-only -DNDEBUG
sanitize-configure: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSURF2D_FUZZ=ON \
	  -DCMAKE_C_COMPILER=clang-$(CLANG_VERSION) -DCMAKE_CXX_COMPILER=clang++-$(CLANG_VERSION) \
	  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$(SANITIZE_FLAGS)" "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$(SANITIZE_FLAGS)" \
	  -DSURF2D_BUILD_BENCH=OFF $(CMAKE_FLAGS)

# The whole suite, ASan + UBSan (leak suppressions for third-party caches
# only: cmake/lsan.supp).
test-sanitize: sanitize-configure
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=$${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} \
	  LSAN_OPTIONS=$${LSAN_OPTIONS:-suppressions=$(CURDIR)/cmake/lsan.supp:print_suppressions=0} \
	  UBSAN_OPTIONS=$${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} ctest --output-on-failure -j $(JOBS) \
	  --timeout $(SANITIZE_TEST_TIMEOUT)

# The libFuzzer harnesses only (fuzz/README.md).
fuzz-build: sanitize-configure
	cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target surf2d_fuzzers

# Each harness (or those in FUZZERS) for FUZZ_SECONDS; findings in $(SANITIZE_BUILD)/fuzz-findings/.
fuzz: fuzz-build
	bash scripts/fuzz.sh $(SANITIZE_BUILD) $(FUZZ_SECONDS) $(FUZZERS)

# The bounded run .ci/run does: FUZZ_SMOKE_SECONDS (20) per harness, JOBS at a
# time. It looks for crashes, UB, leaks and wrong messages; an input counts as
# a hang only after FUZZ_SMOKE_TIMEOUT (180 s): the offset harness's SIGFPE
# regression seed (Solution 2 on a 9-point curve, 2.4 s in Release) takes
# 40-115 s under ASan. `make fuzz` keeps the 10 s hang limit.
FUZZ_SMOKE_TIMEOUT ?= 180
fuzz-smoke:
	FUZZ_JOBS=$(FUZZ_SMOKE_JOBS) FUZZ_TIMEOUT=$(FUZZ_SMOKE_TIMEOUT) $(MAKE) fuzz FUZZ_SECONDS=$(FUZZ_SMOKE_SECONDS)

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) out
