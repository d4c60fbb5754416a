# thin wrapper around cmake: make demo | test | bench | snapshots-update
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

FUZZ_SECONDS ?= 60

.PHONY: deps configure build demo test bench snapshots-update fuzz fuzz-corpus sanitize mutants clean

deps:
	@./scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	./$(BUILD)/workbench/beams simulate scenes/eurobot.json --turns 5

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	./$(BUILD)/bench/beams_bench

# SNAPSHOT_FLAGS=--remove-obsolete also deletes baselines that have no scene.
snapshots-update: build
	./scripts/snapshots-update $(BUILD) $(SNAPSHOT_FLAGS)

# every libFuzzer target for FUZZ_SECONDS each (clang, engine only, build-fuzz/).
fuzz: deps
	@cmake -S . -B build-fuzz -DBEAMS_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo > build-fuzz.configure.log 2>&1 || (cat build-fuzz.configure.log; exit 1)
	@cmake --build build-fuzz -j $(JOBS)
	./scripts/run-fuzzers build-fuzz $(FUZZ_SECONDS)

# as `make fuzz`, then merge what reached new coverage into the committed corpora
# (tests/fuzz/corpus/<name>, minimised by libFuzzer -merge=1); commit them.
fuzz-corpus: deps
	@cmake -S . -B build-fuzz -DBEAMS_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo > build-fuzz.configure.log 2>&1 || (cat build-fuzz.configure.log; exit 1)
	@cmake --build build-fuzz -j $(JOBS)
	./scripts/run-fuzzers build-fuzz $(FUZZ_SECONDS) --merge

# the mutant suite (docs/validation.md "Mutants"): every deliberate bug in tests/mutants/
# applied alone to a scratch worktree of HEAD (MUTANTS_DIR, kept for incremental rebuilds),
# its test binaries rebuilt and run; fails if any mutant survives.
MUTANTS_DIR ?= /tmp/beams-mutants
mutants:
	MUTANT_JOBS=$(JOBS) ./scripts/run-mutants $(MUTANTS_DIR)

# the whole suite under AddressSanitizer + UndefinedBehaviorSanitizer + LeakSanitizer
# (build-asan/; -O1 -g1 and no benchmarks, to keep the build short; tests/lsan.supp lists
# the system libraries' own process-lifetime allocations).
sanitize: deps
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	  -DBEAMS_SANITIZE=ON -DBEAMS_BENCH=OFF $(CMAKE_FLAGS) \
	  > build-asan.configure.log 2>&1 || (cat build-asan.configure.log; exit 1)
	@cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log build-fuzz build-asan *.configure.log
