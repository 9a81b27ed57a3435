# netfrac - top-level commands. `make run` and `make test` are all a newcomer needs.
BUILD ?= build
JOBS ?= 2

.PHONY: all deps deps-petsc deps-fuzz build run test fuzz check-sanitize bench report clean format

all: build

deps:
	@bash scripts/install-deps.sh

# the optional PETSc/MPI backend (solver.backend = petsc) and its MPI tests
deps-petsc:
	@bash scripts/install-deps.sh --petsc

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/netfrac run --out out

# with the PETSc backend: reconfigure so a freshly installed PETSc is found
test: deps-petsc build
	cmake -S . -B $(BUILD) >/dev/null
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# libFuzzer on the four parsers (case file and --set, strand table, measured
# curve, sweep file), each FUZZ_SECONDS from the seed corpus in fuzz/corpus, under
# ASan + UBSan; a crash, a leak or a timeout fails (the input is left in build-fuzz)
FUZZ_SECONDS ?= 30
FUZZ_FLAGS ?=
FUZZERS = fuzz_case fuzz_table fuzz_curve fuzz_sweep
SAN = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
fuzz: deps-fuzz
	cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Debug \
	  -DNETFRAC_FUZZ=ON -DNETFRAC_PETSC=OFF -DBUILD_TESTING=OFF \
	  -DCMAKE_C_FLAGS="-O1 -g -fsanitize=fuzzer-no-link $(SAN)" >/dev/null
	cmake --build build-fuzz -j $(JOBS) --target $(FUZZERS)
	cd build-fuzz && for t in $(FUZZERS); do \
	  mkdir -p corpus/$$t && \
	  ./fuzz/$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 $(FUZZ_FLAGS) \
	    -print_final_stats=1 corpus/$$t ../fuzz/corpus/$${t#fuzz_} 2>$$t.log || \
	  { tail -40 $$t.log; echo "make fuzz: $$t failed (build-fuzz/$$t.log)"; exit 1; }; \
	  grep -h "stat::number_of_executed_units" $$t.log | sed "s/^/$$t: /"; done

# the test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (gcc,
# without the MPI backend, whose libraries are not instrumented)
check-sanitize: deps
	cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DNETFRAC_PETSC=OFF \
	  -DCMAKE_C_FLAGS="-O1 -g $(SAN)" >/dev/null
	cmake --build build-sanitize -j $(JOBS)
	cd build-sanitize && UBSAN_OPTIONS=print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	  ctest --output-on-failure -j $(JOBS)

deps-fuzz:
	@bash scripts/install-deps.sh --fuzz

bench: build
	python3 bench/core_table.py

# doc/report.md and doc/figures/*.png from the sweeps examples/sweep_report.ini
# and examples/sweep_size.ini (niced, resumable; about 15 minutes on 2 cores)
report: build
	python3 bench/report.py --jobs $(JOBS)

format:
	clang-format -i include/netfrac/*.h src/*/*.c src/*/*.h tests/*.c

clean:
	rm -rf $(BUILD) build-fuzz build-sanitize out
