# The two set-up commands of the README:
#   make demo   installs what is missing, builds, and runs the main job on the bundled model
#   make test   installs what is missing, builds, and runs every test (CTest)
# and, for developers: make bench, make figures, make asan, make fuzz, make format.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: setup build demo test bench figures asan fuzz examples format format-check tidy clean

setup:
	@scripts/setup

build: setup
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/lightpaint demo --out out/demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The library as a package: installed from the Release build into build/install, then
# examples/ configured against it with find_package(lightpaint) alone and each program run.
EXAMPLES_PREFIX := $(CURDIR)/$(BUILD)/install
examples: build
	rm -rf $(EXAMPLES_PREFIX) $(BUILD)-examples
	cmake --install $(BUILD) --prefix $(EXAMPLES_PREFIX)
	cmake -S examples -B $(BUILD)-examples -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_PREFIX_PATH=$(EXAMPLES_PREFIX)
	cmake --build $(BUILD)-examples -j $(JOBS)
	$(BUILD)-examples/slice_model $(EXAMPLES_PREFIX)/share/lightpaint/data/dino.off
	$(BUILD)-examples/plan_and_read $(EXAMPLES_PREFIX)/share/lightpaint/data/dino.off \
	  $(BUILD)-examples/plan.json
	$(BUILD)-examples/live_replay $(BUILD)-examples/plan.json 3
	$(BUILD)-examples/own_operator_new
	$(EXAMPLES_PREFIX)/bin/lightpaint info $(EXAMPLES_PREFIX)/share/lightpaint/data/dino.off

# Release benchmarks (README, "Performance"): slicing with CGAL's slicer as the anchor in the
# same run, then path planning, then calibration accuracy (every hand-eye method side by side).
bench: build
	mkdir -p out
	$(BUILD)/bench/slicing_bench --benchmark_out=out/slicing_bench.json --benchmark_out_format=json
	scripts/bench_tables.py out/slicing_bench.json
	$(BUILD)/bench/planning_bench --benchmark_out=out/planning_bench.json --benchmark_out_format=json
	scripts/plan_table.py out/planning_bench.json
	$(BUILD)/lightpaint calibrate bench --scenes 50 --poses 20 --noise-px 0.3
	$(BUILD)/lightpaint calibrate bench --scenes 50 --poses 5 --noise-px 1
	$(BUILD)/lightpaint calibrate bench --scenes 50 --poses 20 --noise-px 0.3 --setup camera-on-robot
	$(BUILD)/bench/preview_bench --benchmark_out=out/preview_bench.json --benchmark_out_format=json
	scripts/preview_table.py out/preview_bench.json
	scripts/robot_table.py $(BUILD)/lightpaint --exposure 20
	scripts/robot_feasibility.py $(BUILD)/lightpaint
	$(BUILD)/bench/live_bench --benchmark_out=out/live_bench.json --benchmark_out_format=json
	scripts/live_table.py out/live_bench.json
	scripts/frame_log_delay.py $(BUILD)/lightpaint
	/usr/bin/python3 tests/live/browser_test.py $(BUILD)/lightpaint data out/live-browser shoot
	/usr/bin/python3 tests/live/browser_test.py $(BUILD)/lightpaint data out/live-photo photo

# The README's simulated photos: every preview mode and imperfection on the demo's plan; and the
# table of plans made for the camera (11 models x 4 views and the camera-free plan: 10 minutes), the
# kinetic, colour and captured-calibration tables, and the programs a real controller runs (sizes
# for 11 models x 3 arms x 3 exposures, rehearsals on the faithful simulator: about 15 minutes).
figures: demo
	scripts/preview_figures.py $(BUILD)/lightpaint out/demo/plan.json docs/images
	scripts/camera_figures.py $(BUILD)/lightpaint --out out/camera_figures.json --images docs/images
	scripts/kinetic_figures.py $(BUILD)/lightpaint --out out/kinetic_figures.json --images docs/images
	scripts/colour_figures.py $(BUILD)/lightpaint --out out/colour_figures.json --images docs/images
	scripts/capture_figures.py $(BUILD)/lightpaint --out out/capture_figures.json
	scripts/program_figures.py $(BUILD)/lightpaint --out out/program_figures.json

# The library's test suite under AddressSanitizer and UndefinedBehaviorSanitizer. Built with clang
# at -O1 -g1 (line tables): the build takes half the time of GCC's -O2 -g and the reports still
# name file and line; CGAL's templates uninstrumented (CMakeLists.txt says why). Left out: the
# command-line program and its tests (LIGHTPAINT_APP=OFF: the program parses and prints over the
# library the other tests run here; its tests were half of this run's time), two tests that
# repeat, on every sample model or place, planning and placement that lighter tests run under the
# sanitizers too, and two planner tests of a property of the plan (the display's turn, the lit
# stations' content) on the same tube the other planner tests plan under the sanitizers (40 s of
# this run); the largest size that fits (arithmetic on a plan, 48 s) and the camera plan's
# optimised bent tube (36 s; the other camera-plan tests plan for cameras here); the two kinetic
# photo tests (whole exposures and a real-time live run; the kinetic planning, figures and file
# tests run here). The Release run (make test) runs them all.
ASAN_SKIP := Planner.every_sample_model_plans|Placement.the_chosen_heading_passes|Planner.the_displays_turn_accelerates|Planner.every_lit_station_shows_content|Planner.a_display_too_small|CameraPlan.a_path_that_would_turn|Kinetic.the_kinetic_photo_agrees|Kinetic.a_kinetic_shoots_frame_log
asan: setup
	CC=clang CXX=clang++ cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DLIGHTPAINT_SANITIZE=ON \
	  -DLIGHTPAINT_BENCH=OFF -DLIGHTPAINT_APP=OFF
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j $(JOBS) \
	  -E '$(ASAN_SKIP)'

# libFuzzer on the model loaders, briefly (FUZZ_SECONDS), from the seed corpus in fuzz/corpus.
# Assimp 5.2 leaks on its own error paths for malformed STL (inside libassimp, not our code):
# fuzz/lsan.supp suppresses leaks allocated from libassimp only, so leaks in our code, crashes,
# hangs (-timeout) and undefined behaviour all fail the run.
FUZZ_SECONDS ?= 60
fuzz: setup
	CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DLIGHTPAINT_FUZZ=ON -DLIGHTPAINT_TESTS=OFF -DLIGHTPAINT_BENCH=OFF
	cmake --build build-fuzz -j $(JOBS) --target load_model_fuzz
	mkdir -p build-fuzz/corpus
	LSAN_OPTIONS=suppressions=$(CURDIR)/fuzz/lsan.supp:print_suppressions=0 \
	  build-fuzz/fuzz/load_model_fuzz -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=4096 \
	  -timeout=10 -artifact_prefix=build-fuzz/ build-fuzz/corpus fuzz/corpus

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

# The library's sources through .clang-tidy's few bug-finding checks (the program's and the tests'
# files use GCC's precompiled headers, which clang-tidy cannot read). A few minutes; not in CI.
tidy: build
	clang-tidy -p $(BUILD) --quiet $$(git ls-files 'src/*.cpp')

# CI: every C++ file as .clang-format writes it (make format fixes it).
format-check:
	clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) build-asan build-fuzz out
