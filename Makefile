# Entry points, all self-contained on a fresh Debian 12 machine (run as root):
#   make render     installs missing packages, builds build/lanes, renders the bundled scene
#   make test       same set-up, then runs every test
#   make test-asan  every test again, built with clang, ASan + UBSan, into build-asan/
#   make fuzz       each libFuzzer target for FUZZ_SECONDS (60) from the seed corpus in fuzz/
#   make perf-report  measures on this machine and writes docs/performance.md (quiet machine!)
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
PACKAGES := cmake g++ make pkg-config libtbb-dev libhwy-dev libopenexr-dev \
            libtinyobjloader-dev libgtest-dev libbenchmark-dev libpugixml-dev libpng-dev \
            libembree-dev libxxhash-dev zlib1g-dev python3-matplotlib libopenmpi-dev openmpi-bin
# Only the sanitizer and fuzz builds need these (libFuzzer and the clang sanitizer runtimes).
FUZZ_PACKAGES := clang libclang-rt-14-dev
DEFAULT_SCENE := scenes/default/default.xml
ASAN_DIR ?= build-asan
FUZZ_SECONDS ?= 60
# libFuzzer seed: 0 picks a fresh one each run (exploration); CI fixes one so a run is repeatable.
FUZZ_SEED ?= 0
FUZZ_TARGETS := scene_xml obj ply serialized ray_files
# Any sanitizer report fails the run; leaks are checked (LeakSanitizer) at every exit. A
# failed huge allocation throws std::bad_alloc as in the normal build instead of aborting.
SANITIZER_ENV := ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1:allocator_may_return_null=1 \
                 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# Debian's interpreter, which has python3-matplotlib; a pyenv or venv python3 on PATH may not.
PYTHON ?= /usr/bin/python3

.PHONY: perf-report
.PHONY: all deps deps-fuzz install-packages configure build render test bench clean configure-asan build-asan test-asan fuzz

all: build

deps:
	@$(MAKE) --no-print-directory install-packages WANT="$(PACKAGES)"

deps-fuzz: deps
	@$(MAKE) --no-print-directory install-packages WANT="$(FUZZ_PACKAGES)"

install-packages:
	@missing=$$(for p in $(WANT); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "Installing: $$missing"; \
	    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	  else \
	    echo "Missing packages (run as root or install them): $$missing" >&2; exit 1; \
	  fi; \
	fi

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

render: build
	./$(BUILD_DIR)/lanes render $(DEFAULT_SCENE)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	./$(BUILD_DIR)/lanes_bench

perf-report: build
	$(PYTHON) tools/perf_report.py --build $(BUILD_DIR)

# One clang build serves both: the test suite under ASan + UBSan and the fuzz targets.
# -O1 with line tables: a fraction of -O2's compile time, readable sanitizer stacks.
configure-asan: deps-fuzz
	cmake -S . -B $(ASAN_DIR) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DLANES_FUZZ=ON

build-asan: configure-asan
	cmake --build $(ASAN_DIR) -j $(JOBS)

test-asan: build-asan
	cd $(ASAN_DIR) && $(SANITIZER_ENV) ctest --output-on-failure -j $(JOBS) $(ASAN_CTEST_ARGS)

# Each target runs from a scratch corpus seeded with fuzz/corpus and fuzz/regressions (when the
# target has any), so the checked-in seeds stay small; crashes land in $(ASAN_DIR)/fuzz-artifacts/ and fail the run.
fuzz: build-asan
	@set -e; for t in $(FUZZ_TARGETS); do \
	  work=$(ASAN_DIR)/fuzz-corpus/$$t; art=$(ASAN_DIR)/fuzz-artifacts/$$t/; mkdir -p $$work $$art; \
	  dict=; if [ -f fuzz/$$t.dict ]; then dict=-dict=fuzz/$$t.dict; fi; \
	  regs=; if [ -d fuzz/regressions/$$t ]; then regs=fuzz/regressions/$$t; fi; \
	  echo "fuzz: $$t for $(FUZZ_SECONDS) s"; \
	  $(SANITIZER_ENV) ./$(ASAN_DIR)/lanes_fuzz_$$t $$work fuzz/corpus/$$t $$regs $$dict \
	    -max_total_time=$(FUZZ_SECONDS) -seed=$(FUZZ_SEED) -timeout=10 -rss_limit_mb=4096 -max_len=65536 \
	    -artifact_prefix=$$art -print_final_stats=1 2> $(ASAN_DIR)/fuzz-$$t.log \
	    || { tail -n 60 $(ASAN_DIR)/fuzz-$$t.log; echo "fuzz: $$t failed; reproducer in $$art"; exit 1; }; \
	  grep -E 'stat::number_of_executed_units|Done' $(ASAN_DIR)/fuzz-$$t.log | tr '\n' ' '; echo; \
	done

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR)
