# The two commands of the README: `make run` (main job) and `make test` (the test suite).
# Both install the Debian packages they need first (scripts/setup.sh; a no-op when present).
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all setup build run test test-asan clean format

all: build

setup:
	@bash scripts/setup.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: setup $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

run: build
	bash scripts/run.sh $(BUILD)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer, in its own build directory.
# -O1 (the sanitizers' usual level): CGAL under ASan at -O3 is the slowest compile of the project.
# Every ctest process inherits ASAN_OPTIONS/UBSAN_OPTIONS (scripts/sanitizer_env.sh explains them).
ASAN_BUILD ?= build-asan
$(ASAN_BUILD)/CMakeCache.txt:
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Release -DFORMBENCH_SANITIZE=ON \
	  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG"

test-asan: setup $(ASAN_BUILD)/CMakeCache.txt
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	. scripts/sanitizer_env.sh && cd $(ASAN_BUILD) && ctest --output-on-failure -j $(JOBS)

format:
	git ls-files '*.h' '*.cc' | xargs clang-format -i

clean:
	rm -rf $(BUILD)
