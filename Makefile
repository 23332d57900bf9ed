# Thin wrapper over the CMake presets (CMakePresets.json). Every target installs what it
# needs first (toolchain/deps.sh), so a fresh Debian machine needs nothing else.
#   make sim       the main job: the closed-loop simulation (see README)
#   make test      every test of every build, one ctest summary at the end
#   make firmware  the Zynq and myRIO images, with their sizes
#   make pil       the step scenario with the Zynq image in QEMU against the plant (PIL)
#   make flash-zynq  load and run the Zynq image over JTAG (OpenOCD); DRY_RUN=1 prints it
#   make deploy-myrio HOST=...  copy, install at boot and start the myRIO binary; DRY_RUN=1
#   make golden    regenerate the committed golden files from the host build
#   make soak      HOURS of simulated operation with random faults (default 1)
#   make campaign  the default Monte Carlo campaign (about 27 min on two cores) and its report
#   make compare   every controller, then every estimator, on the same 150 spread platforms,
#                  side by side (about 9 min)
#   make frf       the closed loop's frequency response per axis and controller, Bode plots
#   make bench-plant  the plant's throughput against the reference plant (BENCH_HOURS each)
#   make docs      regenerate the documentation pages generated from firmware tables (faults,
#                  parameters, the link tables of protocol.md)
#   make docs-site the documentation site of docs/ (MkDocs), in build/site/
#   make asan      the host tests under AddressSanitizer + UndefinedBehaviorSanitizer
#   make bench     the slow-loop and byte-level benchmarks (medians of 10 repetitions)
#   make bench-hmi the browser HMI's latency, frame rate and memory (HMI_BENCH_SECONDS)
#   make docs-hmi  the README's screenshot of the browser HMI, docs/hmi.png
#   make docs-workspace  the workspace page's slices, docs/workspace_*.png
#   make docs-motion  the motion page's plots, docs/motion_*.png (each source run on the SIL)
#   make docs-frames  the frames page's plot, docs/frames_pivot.png (a wobble about a pivot, SIL)
#   make fuzz      each fuzz target for FUZZ_SECONDS (default 60) with a kept corpus
#   make format    format every C++ file by .clang-format (make test checks it)
#   make clean     remove build/
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
JOBS ?= 2
# Every build whose tests `make test` runs. station builds the operator's side alone, without
# the simulator's packages; host-asan is part of it: UB-clean is a promise;
# fuzz runs each libFuzzer target for a fixed number of inputs.
TEST_PRESETS := host station host-asan armhf zynq zynq-pil myrio fuzz
# CI builds with warnings as errors.
export STEWART_WERROR ?= $(if $(CI),ON,OFF)

.PHONY: format all sim soak campaign compare frf bench-plant test firmware pil flash-zynq deploy-myrio golden docs docs-site docs-hmi docs-workspace docs-motion docs-frames asan bench bench-link bench-hmi fuzz clean deps $(addprefix build-,$(TEST_PRESETS))

all: test

deps:
	@bash toolchain/deps.sh

# ccache keys on paths relative to the checkout, so that a second checkout of the same
# sources (a worktree, the controller guide's test) finds the objects of the first.
export CCACHE_BASEDIR := $(CURDIR)

# The operator-only build is configured and built with the simulator's packages hidden
# (tools/without_simulator.sh): what it proves is that a lab PC needs none of them.
HIDE_SIMULATOR_station := bash tools/without_simulator.sh
# Configuring again is cheap when nothing changed; it keeps presets and cache in step.
$(addprefix build-,$(TEST_PRESETS)): build-%: deps
	@echo "== build $*"
	@$(HIDE_SIMULATOR_$*) cmake --preset $* --log-level=WARNING > build-$*.log 2>&1 || { cat build-$*.log; rm -f build-$*.log; exit 1; }
	@rm -f build-$*.log
	@$(HIDE_SIMULATOR_$*) cmake --build --preset $* -j $(JOBS)

# The main job: the paper's step scenario in closed loop with the ODE plant (default
# profile), its figures next to the paper's, and the plots in out/step/. Debian's python3
# (the one with python3-matplotlib), whatever python3 comes first on PATH.
SIM_OUT ?= out/step
sim: build-host
	@mkdir -p $(SIM_OUT)
	build/host/bin/stewart_sim --scenario step --out $(SIM_OUT)
	@/usr/bin/python3 tools/plot_run.py $(SIM_OUT)
	@/usr/bin/python3 tools/sim_table.py $(SIM_OUT)/summary.json

# Long soaks on demand: HOURS of simulated time over JOBS workers, random faults.
HOURS ?= 1
soak: build-host
	build/host/bin/stewart_soak --hours $(HOURS) --jobs $(JOBS) --faults random

# A campaign (tools/campaign, the README's "Campaigns"): plan the spec, run it JOBS runs at
# a time, merge and report. Run again, it goes on where it stopped (finished runs are kept).
CAMPAIGN_SPEC ?= tools/campaign/specs/default.toml
CAMPAIGN_OUT ?= out/campaign/$(basename $(notdir $(CAMPAIGN_SPEC)))
campaign: build-host
	@build/host/bin/stewart_campaign plan $(CAMPAIGN_SPEC) --out $(CAMPAIGN_OUT)/manifest.jsonl
	@build/host/bin/stewart_campaign run $(CAMPAIGN_OUT)/manifest.jsonl --jobs $(JOBS)
	@build/host/bin/stewart_campaign merge $(CAMPAIGN_OUT)/manifest.jsonl

# Every controller of the firmware's table on the same spread platforms, side by side
# (tools/campaign/specs/controllers.toml; the report's "Controllers side by side"), then
# every estimator likewise (specs/estimators.toml, with FL-LQR).
compare: build-host
	@$(MAKE) --no-print-directory campaign CAMPAIGN_SPEC=tools/campaign/specs/controllers.toml
	@$(MAKE) --no-print-directory campaign CAMPAIGN_SPEC=tools/campaign/specs/estimators.toml

# The closed loop's frequency response per axis and per controller (tools/frf.py): the
# multisine scenario on the SIL once per controller of the table, side by side in
# $(FRF_OUT)/bode.png and table.md.
# Each beside its linearised loop's model (tools/frf_model.py, dashed). FRF_SIM_ARGS goes to
# every run: FRF_SIM_ARGS="--ideal backlash" FRF_OUT=out/frf-ideal is where the model holds
# (docs/controllers_bode_ideal.png; docs/controllers_bode.png is the default platform's).
FRF_OUT ?= out/frf
FRF_SIM_ARGS ?=
frf: build-host
	@mkdir -p $(FRF_OUT)
	@runs=""; for c in $$(/usr/bin/python3 -c "import sys; sys.path.insert(0, 'tools/campaign'); import campaign_spec; print(' '.join(campaign_spec.CONTROLLERS))"); do \
	  build/host/bin/stewart_sim --scenario multisine --controller $$c $(FRF_SIM_ARGS) --out $(FRF_OUT)/$$c --quiet > $(FRF_OUT)/$$c.json || exit 1; \
	  runs="$$runs $$c=$(FRF_OUT)/$$c"; done; \
	/usr/bin/python3 tools/frf.py $$runs --out $(FRF_OUT) --model

# The plant's throughput: the same soak (seed, faults, JOBS workers) on the reference plant
# (two bodies per leg, every step solved) and on the one the simulator uses, in one run.
BENCH_HOURS ?= 0.5
bench-plant: build-host
	@mkdir -p out
	@for plant in reference fast; do \
	  build/host/bin/stewart_soak --hours $(BENCH_HOURS) --jobs $(JOBS) --seed 1 --faults random --plant $$plant \
	    | tail -n 1 | sed "s/^/$$plant: /"; done | tee out/bench_plant.txt
	@/usr/bin/python3 tools/plant_bench_ratio.py out/bench_plant.txt

# Processor in the loop: the zynq-pil image in QEMU (-icount shift=0) in lockstep with the
# plant, the paper's step scenario from boot, once per controller of the firmware's table
# (about a minute each), and each one's instruction counts against the budgets.
PIL_OUT ?= out/pil
pil: build-host build-zynq-pil
	@/usr/bin/python3 tools/pil_budget.py --sim build/host/bin/stewart_sim \
	   --image build/zynq-pil/bin/stewart_fw_pil.elf --out $(PIL_OUT)
	@/usr/bin/python3 tools/sim_table.py $(PIL_OUT)/fl-lqr/summary.json

flash-zynq: build-zynq
	@bash tools/flash_zynq.sh

deploy-myrio: build-myrio
	@HOST="$(HOST)" USER_NAME="$(or $(MYRIO_USER),admin)" bash tools/deploy_myrio.sh

firmware: build-zynq build-myrio
	@echo "== image sizes (bytes)"
	@arm-none-eabi-size build/zynq/bin/stewart_fw.elf
	@arm-linux-gnueabi-size build/myrio/bin/stewart_fw
	@echo "== Zynq: worst-case stacks and the 256 KiB OCM"
	@/usr/bin/python3 tools/image_budget.py build/zynq build/zynq/bin/stewart_fw.elf
	@echo "images: build/zynq/bin/stewart_fw.elf  build/myrio/bin/stewart_fw"

# One ctest run over every build: build/all/CTestTestfile.cmake lists their trees, and
# test names carry the build they belong to.
test: $(addprefix build-,$(TEST_PRESETS))
	@mkdir -p build/all
	@{ echo "# written by make test: every build's tests in one run"; \
	   for p in $(TEST_PRESETS); do echo "subdirs(\"$(CURDIR)/build/$$p\")"; done; } \
	   > build/all/CTestTestfile.cmake
	@ctest --test-dir build/all -j $(JOBS) --output-on-failure --timeout 900 \
	   | tee build/all/ctest.log \
	   | grep -vE '^\s*(Start|[0-9]+/[0-9]+ Test)|tests passed|Total Test time' || true
	@echo "== checks run by the fixed-point suites"
	@awk '/^[0-9]+\/[0-9]+ Testing: /{name=$$3} /^fixedpoint: .* checks run/{print "  " name ": " $$2 " checks"}' \
	   build/all/Testing/Temporary/LastTest.log
	@grep -E "tests passed|tests failed|Total Test time" build/all/ctest.log
	@! grep -qE "[1-9][0-9]* tests failed|No tests were found" build/all/ctest.log

asan: build-host-asan
	@ctest --preset host-asan -j $(JOBS)

bench: build-host
	@for b in bench_slow_loop bench_fast_loop; do \
	   build/host/bin/$$b --benchmark_repetitions=10 --benchmark_report_aggregates_only=true \
	     --benchmark_display_aggregates_only=true; \
	 done

# The link's figures (tools/link_bench.py): command round trip, latency to three Foxglove
# clients, stewartctl's memory; LINK_BENCH_SECONDS=3600 for the hour.
LINK_BENCH_SECONDS ?= 60
bench-link: build-host
	@/usr/bin/python3 tools/link_bench.py build/host/bin $(LINK_BENCH_SECONDS)

# The browser HMI's figures (tools/node/hmi_bench.mjs): telemetry-to-pixels latency, frame
# rate with three tabs, the page's memory; HMI_BENCH_SECONDS=1800 (the default) for 30 minutes,
# HMI_BENCH_LAYOUT=windows for three windows that all draw (tabs: one in front).
HMI_BENCH_SECONDS ?= 1800
HMI_BENCH_LAYOUT ?= tabs
bench-hmi: build-host
	@node tools/node/hmi_bench.mjs build/host/bin/stewartctl $(HMI_BENCH_SECONDS) $(HMI_BENCH_LAYOUT)

FUZZ_SECONDS ?= 60
fuzz: build-fuzz
	@for f in build/fuzz/bin/fuzz_*; do t=$${f##*/fuzz_}; \
	   mkdir -p build/fuzz/corpus/$$t; \
	   echo "== fuzz $$t for $(FUZZ_SECONDS) s"; \
	   build/fuzz/bin/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -print_final_stats=1 \
	     build/fuzz/corpus/$$t 2>&1 | grep -E "stat::number_of_executed_units|stat::peak_rss|ERROR|SUMMARY" ; \
	 done

# Only the page generator is built (from a configured or a fresh host build), so that a
# table's change is a page's change in seconds.
docs:
	@cmake --preset host --log-level=WARNING > build-docs.log 2>&1 || { cat build-docs.log; rm -f build-docs.log; exit 1; }
	@rm -f build-docs.log
	@cmake --build --preset host -j $(JOBS) --target stewart_docs
	build/host/bin/stewart_docs faults > docs/faults.md
	build/host/bin/stewart_docs parameters > docs/parameters.md
	build/host/bin/stewart_docs protocol docs/protocol.md > build/protocol.md && mv build/protocol.md docs/protocol.md
	build/host/bin/stewart_docs controllers docs/controllers.md > build/controllers.md && mv build/controllers.md docs/controllers.md
	build/host/bin/stewart_docs estimators docs/estimators.md > build/estimators.md && mv build/estimators.md docs/estimators.md
	@echo "docs: review with git diff docs before committing"

# The README's screenshot of the browser HMI, from the twin (tools/node/hmi_docs_shot.mjs).
docs-site: deps
	mkdocs build --strict -f mkdocs.yml
	@echo "site: build/site/index.html"

docs-hmi: build-host
	node tools/node/hmi_docs_shot.mjs build/host/bin/stewartctl docs/hmi.png

# The workspace page's pictures (docs/workspace.md), from the firmware's own check.
docs-workspace: build-host
	/usr/bin/python3 tools/workspace_slice.py docs/workspace_xy_home.png
	/usr/bin/python3 tools/workspace_slice.py docs/workspace_xy_raised.png --centre 0 0 0.42 0 0 0.349
	/usr/bin/python3 tools/workspace_slice.py docs/workspace_roll_yaw.png --axes roll,yaw --half 0.5 1.6

# The motion page's pictures (docs/motion.md): each source made, run on the SIL, and plotted.
MOTION_DIR := build/docs-motion
docs-motion: build-host
	mkdir -p $(MOTION_DIR)
	/usr/bin/python3 tools/synthetic_quake.py $(MOTION_DIR)/quake.csv
	build/host/bin/stewartctl motion earthquake $(MOTION_DIR)/quake.csv --axis x --out $(MOTION_DIR)/quake_x.csv --series $(MOTION_DIR)/quake_x_series.csv
	build/host/bin/stewart_sim --trajectory $(MOTION_DIR)/quake_x.csv --quiet --out $(MOTION_DIR)/sim_quake_x > /dev/null
	/usr/bin/python3 tools/motion_plot.py $(MOTION_DIR)/quake_x_series.csv docs/motion_earthquake.png --run $(MOTION_DIR)/sim_quake_x/run.csv --axis x
	build/host/bin/stewartctl motion sea --hs 1 --tp 7 --duration 60 --out $(MOTION_DIR)/sea.csv --series $(MOTION_DIR)/sea_series.csv
	build/host/bin/stewart_sim --trajectory $(MOTION_DIR)/sea.csv --quiet --out $(MOTION_DIR)/sim_sea > /dev/null
	/usr/bin/python3 tools/motion_plot.py $(MOTION_DIR)/sea_series.csv docs/motion_sea.png --run $(MOTION_DIR)/sim_sea/run.csv
	/usr/bin/python3 tools/synthetic_drive.py $(MOTION_DIR)/drive.csv
	build/host/bin/stewartctl motion washout $(MOTION_DIR)/drive.csv --out $(MOTION_DIR)/wash.csv --series $(MOTION_DIR)/wash_series.csv
	build/host/bin/stewart_sim --trajectory $(MOTION_DIR)/wash.csv --quiet --out $(MOTION_DIR)/sim_wash > /dev/null
	/usr/bin/python3 tools/motion_plot.py $(MOTION_DIR)/wash_series.csv docs/motion_washout.png --run $(MOTION_DIR)/sim_wash/run.csv
	# Live over UDP on the real-time twin: the test's run (about 30 s), its plot the page's.
	/usr/bin/python3 tests/host_sim/motion_live_test.py build/host/bin/stewartctl $(MOTION_DIR)/live
	cp $(MOTION_DIR)/live/live.png docs/motion_live.png

# The frames page's picture (docs/frames.md): a wobble about an off-centre pivot on the SIL.
docs-frames: build-host
	/usr/bin/python3 tools/pivot_demo.py docs/frames_pivot.png --dir build/docs-frames

golden: build-host
	build/host/bin/pi_trace > tests/golden/pi_trace.txt
	build/host/bin/fastloop_vectors --write > tests/golden/fastloop_vectors.txt
	build/host/bin/pl_fastloop_params --write > bsp/zynq/pl/pl_fastloop_params.vh
	@cat tests/golden/pi_trace.txt
	@echo "golden: review with git diff tests/golden before committing"

format: deps
	tools/check_format.sh --fix

clean:
	rm -rf build
