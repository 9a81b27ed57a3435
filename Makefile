# netfrac - top-level commands. `make run` and `make test` are all a newcomer needs.
BUILD ?= build
JOBS ?= 2

.PHONY: all deps deps-petsc build run test bench report clean format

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

bench: build
	python3 bench/core_table.py

# doc/report.md and doc/figures/*.png from the sweeps examples/sweep_report.ini
# and examples/sweep_size.ini (niced, resumable; about 15 minutes on 2 cores)
report: build
	python3 bench/report.py --jobs $(JOBS)

format:
	clang-format -i include/netfrac/*.h src/*.c src/*.h src/cli/*.c tests/*.c

clean:
	rm -rf $(BUILD) out
