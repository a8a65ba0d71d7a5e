# The two-command quick start: `make demo` and `make test` (see README.md).
BUILD ?= build
ASAN_BUILD ?= build-asan
JOBS ?= $(shell nproc)
DEMO_OUT ?= demo-out
CMAKE_FLAGS ?=

.PHONY: deps build demo test test-asan fuzz clean format pathtracer

deps:
	bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/bin/meridian demo --out $(DEMO_OUT)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The full ambient light at 40 town probes against Cycles (Blender), an independent path tracer:
# about 10-30 minutes on 2 cores (docs/baker.md, "Against Cycles"). PATHTRACER_ARGS: more options
# of bench/pathtracer/ambient_vs_cycles.py.
PATHTRACER_ARGS ?=
pathtracer: build
	bash scripts/install-deps.sh --pathtracer
	/usr/bin/python3 bench/pathtracer/ambient_vs_cycles.py --meridian $(BUILD)/bin/meridian \
	  --work $(BUILD)/pathtracer --json $(BUILD)/pathtracer/results.json $(PATHTRACER_ARGS)

# The same tests built with AddressSanitizer and UBSan (benchmarks are left out of this build).
# Line tables only (-g1): enough for the sanitizers' file:line stack traces, and about a quarter
# less compile time than full debug information, which CI pays twice (this build and fuzz).
DEBUG_LINES = -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG"
test-asan: deps
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo $(DEBUG_LINES) -DMERIDIAN_SANITIZE=ON -DMERIDIAN_BENCH=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS)

# The libFuzzer targets (glTF loader, weather loader), each for a bounded time (FUZZ_SECONDS).
FUZZ_SECONDS ?= 60
fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo $(DEBUG_LINES) \
	  -DMERIDIAN_FUZZ=ON -DMERIDIAN_TESTS=OFF -DMERIDIAN_BENCH=OFF
	cmake --build build-fuzz -j $(JOBS) --target fuzz_gltf fuzz_weather fuzz_bake
	mkdir -p build-fuzz/corpus build-fuzz/corpus-weather
	cp -n tests/data/gltf/*.gl* build-fuzz/corpus/ 2>/dev/null || true
	build-fuzz/tests/fuzz/fuzz_gltf -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=4096 -max_len=65536 build-fuzz/corpus
	cp -n data/weather/*.json build-fuzz/corpus-weather/ 2>/dev/null || true
	build-fuzz/tests/fuzz/fuzz_weather -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=4096 -max_len=65536 build-fuzz/corpus-weather
	mkdir -p build-fuzz/corpus-bake
	cp -n tests/data/example/*.mbake build-fuzz/corpus-bake/ 2>/dev/null || true
	build-fuzz/tests/fuzz/fuzz_bake -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=4096 -max_len=131072 build-fuzz/corpus-bake

format:
	clang-format -i $$(git ls-files '*.cpp' '*.h' '*.glsl')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) build-fuzz
