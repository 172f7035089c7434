# nrg: top-level entry points. `make demo` and `make test` each work on a fresh Debian 12
# machine (as root, or with sudo): they install the Debian packages first.
#
#   make demo    install deps, build (Release), run the main job on the built-in demo
#   make test    install deps, build, run every test: Release (with the Python module and MPI), ASan+UBSan
#                (built without MPI: the mpirun half of the batch test runs in Release only; it skips 19
#                end-to-end checks, see NRG_SANITIZER_SKIPPED_TESTS in tests/CMakeLists.txt), and a fuzz run
#   make build   configure and build the Release tree only (no package install)
#   make bench   build and run the benchmarks
#   make format  clang-format the sources

JOBS        ?= $(shell nproc)
BUILD       ?= build
FUZZ_SECONDS ?= 20
CMAKE_FLAGS ?=
# The sanitizer tree at -O1 with line tables only: it compiles 30-55% faster than -O2 -g (measured
# on mesh_io.cpp, shape_correspondence.cpp, detect_structure_test.cpp), which is most of make test.
ASAN_OPT    ?= -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"

RELEASE_DIR := $(BUILD)/release
ASAN_DIR    := $(BUILD)/asan
FUZZ_DIR    := $(BUILD)/fuzz
NRG         := $(RELEASE_DIR)/bin/nrg

.PHONY: all deps build demo test test-release test-asan test-fuzz bench format tidy clean

all: build

deps:
	@bash scripts/install-deps.sh

build:
	cmake -S . -B $(RELEASE_DIR) -DCMAKE_BUILD_TYPE=Release -DNRG_BUILD_TESTS=ON -DNRG_BUILD_BENCH=ON $(CMAKE_FLAGS)
	cmake --build $(RELEASE_DIR) -j $(JOBS)

demo: deps build
	$(NRG) detect

test: deps
	$(MAKE) test-release
	$(MAKE) test-asan
	$(MAKE) test-fuzz
	@echo "make test: all suites passed (release, asan+ubsan, fuzz)"

test-release: build
	ctest --test-dir $(RELEASE_DIR) --output-on-failure -j $(JOBS)

test-asan:
	cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo $(ASAN_OPT) -DNRG_SANITIZE=ON -DNRG_BUILD_BENCH=OFF \
	  -DNRG_WITH_MPI=OFF $(CMAKE_FLAGS)
	cmake --build $(ASAN_DIR) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN_DIR) --output-on-failure -j $(JOBS)

test-fuzz:
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNRG_BUILD_FUZZ=ON \
	  -DNRG_BUILD_TESTS=OFF -DNRG_BUILD_BENCH=OFF -DNRG_BUILD_VIEWER=OFF -DNRG_FUZZ_SECONDS=$(FUZZ_SECONDS) $(CMAKE_FLAGS)
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target fuzz_obj fuzz_off fuzz_ply fuzz_stl  # the mesh core only
	ctest --test-dir $(FUZZ_DIR) --output-on-failure -j $(JOBS)

bench: build
	@set -e; for b in $(RELEASE_DIR)/bin/bench_*; do echo "== $$b"; "$$b"; done

format:
	git ls-files '*.h' '*.cpp' | xargs clang-format -i

tidy: build
	git ls-files 'src/*.cpp' 'apps/*.cpp' | xargs clang-tidy -p $(RELEASE_DIR) --quiet

clean:
	rm -rf $(BUILD)
