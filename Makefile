# netfrac - top-level commands. `make run` and `make test` are all a newcomer needs.
BUILD ?= build
JOBS ?= 2

.PHONY: all deps build run test bench clean format

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/netfrac run --out out

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	python3 bench/core_table.py

format:
	clang-format -i include/netfrac/*.h src/*.c src/*.h src/cli/*.c tests/*.c

clean:
	rm -rf $(BUILD) out
