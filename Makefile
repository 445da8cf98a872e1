# susplab — common tasks. `make` runs the embedded default experiment.
#
# One compiled profile for everything: `release`. `make`, `make test`, the
# benches and the studies all build with it, so a fresh machine compiles the
# dependency tree once. What the tests give up by it: debug assertions and
# overflow checks (the numerical tests check values, not panics).
CARGO ?= cargo
export CARGO_TARGET_DIR ?= $(HOME)/.cache/susplab-target
CARGO_FLAGS = --release --workspace --locked
SUSPLAB = $(CARGO_TARGET_DIR)/release/susplab
PYTHON ?= python3

.PHONY: all run build quick thesis thesis-published thesis-lag thesis-hysteresis controllers controllers-reference controllers-readme range-study pneumatic heavy-vehicle road-estimation road-estimation-reduced robust-design \
        thesis-check check-timing golden test pydeps bench fmt clean \
        slurm-up slurm-down look browserdeps viewerdeps

all: run

## Builds the binary and every test and bench target in the one profile.
build:
	$(CARGO) build $(CARGO_FLAGS) --all-targets

## The embedded default experiment (experiments/quick.yaml): a smoke test.
run: build
	$(SUSPLAB) run

quick: build
	$(SUSPLAB) run experiments/quick.yaml

## The thesis reproduction: data/experiments/thesis/ (tables.md, tables_4.parquet, ...).
thesis: build
	$(SUSPLAB) run experiments/thesis.yaml

## The thesis with Appendix C's published thresholds (a faithful replay).
thesis-published: build
	$(SUSPLAB) run experiments/thesis_published.yaml

## Past the thesis: a 2 s first-order lag on the spring's stiffness changes.
thesis-lag: build
	$(SUSPLAB) run experiments/thesis_lag.yaml

## Past the thesis: 10 % hysteresis on the controller thresholds.
thesis-hysteresis: build
	$(SUSPLAB) run experiments/thesis_hysteresis.yaml

## Controllers side by side (experiments/controllers.yaml): the lookup table
## against the semi-active laws on the thesis car; prints the headline.
controllers: build
	$(SUSPLAB) run experiments/controllers.yaml
	@cat data/experiments/controllers/controllers_headline.md

## Wider damping range against wider stiffness range (experiments/range_study.yaml):
## one field sweep, thresholds pinned, every difference paired by road seed.
range-study: build
	$(SUSPLAB) run experiments/range_study.yaml
	$(SUSPLAB) compare range_study/thesis_box range_study/wide_cs --metric sprung_accel_weighted_rms --metric tire_deflection_rms
	$(SUSPLAB) compare range_study/thesis_box range_study/wide_ks --metric sprung_accel_weighted_rms --metric tire_deflection_rms

## The fixed-spring reference case (experiments/controllers_reference.yaml).
controllers-reference: build
	$(SUSPLAB) run experiments/controllers_reference.yaml
	@cat data/experiments/controllers_reference/controllers_headline.md

## Half car (experiments/half_car.yaml): NSGA-II, one seed at 100 x 100, against
## its scrambled-Sobol' twin, and the lookup table on both axles (once and
## per axle) against the passive car on the courses; prints both reports.
.PHONY: half-car full-car vehicles-compare
half-car: build
	$(SUSPLAB) run experiments/half_car.yaml
	@cat data/experiments/half_car/half_car.md data/experiments/half_car/half_car_lookup.md

## Full car (experiments/full_car.yaml): the 6-variable problem, as half-car.
full-car: build
	$(SUSPLAB) run experiments/full_car.yaml
	@cat data/experiments/full_car/full_car.md

## SH-ADD on every corner of the full car against the passive full car
## (experiments/full_car_laws.yaml); prints the headline.
.PHONY: full-car-laws
full-car-laws: build
	$(SUSPLAB) run experiments/full_car_laws.yaml
	@cat data/experiments/full_car_laws/controllers_headline.md

## Every law on three corners, same roads and seeds (experiments/real_damper.yaml):
## the thesis' linear one, stops with a tyre that leaves the road, and those
## with an asymmetric digressive damper; prints the real damper's headline
## and the laws' ranking on each corner (docs/studies/real_damper.py).
.PHONY: real-damper
real-damper: build
	$(SUSPLAB) run experiments/real_damper.yaml
	@cat data/experiments/real_damper/real_damper/controllers_headline.md
	@python3 docs/studies/real_damper.py || echo "(the ranking needs python3 with polars: pip install polars)"

## NSGA-II against scrambled Sobol' over 10 seeds, half and full car.
vehicles-compare: build
	$(SUSPLAB) run experiments/half_car_compare.yaml
	$(SUSPLAB) run experiments/full_car_compare.yaml
	@cat data/experiments/half_car_compare/half_car.md data/experiments/full_car_compare/full_car.md

## Rewrites the README's controller headline from a run of `controllers`.
controllers-readme: controllers
	@awk -v f=data/experiments/controllers/controllers_headline.md \
	  '/<!-- controllers-headline:begin -->/ {print; while ((getline l < f) > 0) print l; skip=1; next} \
	   /<!-- controllers-headline:end -->/ {skip=0} !skip' README.md > README.md.tmp && mv README.md.tmp README.md

## The pneumatic spring (experiments/pneumatic.yaml): pressure schedule,
## transitions, nonlinear Tables 4-x against the linear spring, volume sweep;
## prints pneumatic.md. heavy-vehicle: the truck corner (experiments/heavy_vehicle.yaml).
pneumatic: build
	$(SUSPLAB) run experiments/pneumatic.yaml
	@cat data/experiments/pneumatic/pneumatic/pneumatic.md

heavy-vehicle: build
	$(SUSPLAB) run experiments/heavy_vehicle.yaml
	@cat data/experiments/heavy_vehicle/pneumatic/pneumatic.md

## Road events and shock metrics (experiments/events.yaml): every law over a
## bump, a pothole, a kerb step, a chirp and a measured profile; prints the
## headline (VDV and minimum tyre load against the passive car).
.PHONY: events events-profile events-readme
events: build
	$(SUSPLAB) run experiments/events.yaml
	@cat data/experiments/events/events_headline.md

## The events on real hardware (experiments/events_hardware.yaml): the
## pothole, kerb, bump and measured profile on stops, a unilateral tyre that
## envelops the obstacle, and an MR damper; prints docs/studies/events.md's table.
.PHONY: events-hardware
events-hardware: build
	$(SUSPLAB) run experiments/events_hardware.yaml
	@python3 docs/studies/events_hardware.py || echo "(the table needs python3 with polars: pip install polars)"

## Rewrites experiments/profiles/generated.csv from its generator (a test).
events-profile:
	SUSPLAB_WRITE_PROFILE=1 $(CARGO) test $(CARGO_FLAGS) --lib -- shipped_profile_is_generated

## Rewrites the README's events result from a run of `events`.
events-readme: events
	@awk -v f=data/experiments/events/events_headline.md \
	  '/<!-- events-headline:begin -->/ {print; while ((getline l < f) > 0) print l; skip=1; next} \
	   /<!-- events-headline:end -->/ {skip=0} !skip' README.md > README.md.tmp && mv README.md.tmp README.md

## Road estimators under sensor noise, speeds and loads
## (experiments/road_estimation.yaml, 1,536 estimation runs); prints
## data/experiments/road_estimation/estimation.md.
road-estimation: build
	$(SUSPLAB) run experiments/road_estimation.yaml
	@cat data/experiments/road_estimation/estimation.md

## The reduced benchmark the test suite runs (64 estimation runs).
road-estimation-reduced: build
	$(SUSPLAB) run experiments/road_estimation_reduced.yaml
	@cat data/experiments/road_estimation_reduced/estimation.md

## Robust designs against the nominal ones (experiments/robust_design.yaml).
robust-design: build
	$(SUSPLAB) run experiments/robust_design.yaml

## The reading notes' §7 criteria on the full reproduction's outputs.
thesis-check: thesis
	$(CARGO) test $(CARGO_FLAGS) --test tests -- --ignored thesis_check_full_run

## A build that recompiles nothing when nothing changed: a copy of the
## checkout in a fresh `git init` repository (no packed-refs), built twice,
## then once after an empty commit (tests/build/rebuild.sh; a few minutes).
.PHONY: check-rebuild
check-rebuild:
	tests/build/rebuild.sh

## Timed checks kept out of the default suite.
check-timing: build
	$(CARGO) test $(CARGO_FLAGS) --test tests -- --ignored impossible_inputs_are_refused_in_under_a_second

## The memory check kept out of the default suite: a 95 MB measured profile
## driven by 10 runs is held once and the run stays under 500 MB (~30 s,
## ~200 MB of temporary files).
.PHONY: check-memory
check-memory: build
	$(CARGO) test $(CARGO_FLAGS) --test tests -- --ignored a_95_mb_profile_is_held_once

## Records the golden values of every study (tests/golden/values/, from
## tests/golden/experiments/) after a deliberate change of a stage's output
## (bump its VERSION first); prints each node whose stage version or values
## moved, new nodes and gone ones.
golden: build
	SUSPLAB_REFRESH_GOLDEN=1 $(CARGO) test $(CARGO_FLAGS) --test tests -- golden:: --nocapture 2>&1 | grep "^golden"

## Every shipped experiment against a build of BASE (default 6494af3): the
## published tables keep every row and value (tests/golden/all.sh).
.PHONY: golden-all
golden-all: build pydeps
	tests/golden/all.sh

## The thesis as a person sees it: runs `thesis`, opens
## data/experiments/thesis/report.html in headless Chromium, saves a
## full-page screenshot to data/look/report.png, and prints the report's
## size and load time (fails past 5 MB or 2 s, or on any console error);
## then a screenshot of one recording in the rerun viewer,
## data/look/recording.png (under Xvfb, Vulkan on Mesa's software driver).
LOOK_RRD ?= data/experiments/thesis/rrd/504.5kg_course1_s0.rrd
look: thesis browserdeps viewerdeps
	@mkdir -p data/look
	$(PYTHON) tests/browser/check_report.py data/experiments/thesis/report.html \
	  data/look/report.png --max-bytes 5000000 --max-load-ms 2000
	@rm -f data/look/recording.png
	@rerun analytics disable >/dev/null 2>&1 || true
	-WGPU_BACKEND=vulkan timeout 120 xvfb-run -a -s "-screen 0 1600x1000x24" \
	  rerun --screenshot-to data/look/recording.png --window-size 1600x1000 $(LOOK_RRD) \
	  >data/look/rerun.log 2>&1
	@test -s data/look/recording.png && echo "viewer screenshot: data/look/recording.png (for the eye; \
	  the pinned viewer exits 102 after writing it, and recording_draws_in_the_rerun_viewer judges its pixels)" || \
	  { echo "look: the viewer wrote no screenshot (data/look/rerun.log)"; exit 1; }

## Debian's chromium and chromium-driver, and selenium, for `look` and the
## browser test (root; apt-get only when they are missing).
SELENIUM ?= selenium==4.51.0
browserdeps:
	@if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then \
	  { [ -n "$${SUSPLAB_APT_UPDATED:-}" ] || apt-get update -qq; } && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null; \
	fi
	@$(PYTHON) -c 'import selenium' 2>/dev/null || \
	  $(PYTHON) -m pip install --quiet --disable-pip-version-check '$(SELENIUM)'

## The rerun viewer of the SDK's version and a virtual display for `look`
## (root; apt-get only when they are missing).
RERUN_SDK ?= rerun-sdk==0.36.3
viewerdeps:
	@if ! command -v xvfb-run >/dev/null || ! dpkg -s mesa-vulkan-drivers >/dev/null 2>&1; then \
	  { [ -n "$${SUSPLAB_APT_UPDATED:-}" ] || apt-get update -qq; } && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq xvfb xauth mesa-vulkan-drivers >/dev/null; \
	fi
	@command -v rerun >/dev/null || \
	  $(PYTHON) -m pip install --quiet --disable-pip-version-check '$(RERUN_SDK)'

## Python readers used by the test suite, and scipy for the MR damper's
## independent check.
pydeps:
	@$(PYTHON) -c 'import polars, pandas, pyarrow, scipy' 2>/dev/null || \
	  $(PYTHON) -m pip install --quiet --disable-pip-version-check polars pandas pyarrow scipy

## The whole test suite (unit, integration, Python readers). Tests that
## need a Slurm cluster or Chromium, or that are timed or read a full run's
## outputs, are not run: the suite ends by listing them with the reason.
test: pydeps
	tests/run_suite.sh $(CARGO) test $(CARGO_FLAGS)

## The tests that need what a plain machine lacks: the Slurm executor's
## (a one-node cluster, `make slurm-up`), the report in headless Chromium
## (`make browserdeps`) and a recording in the pinned rerun viewer under
## Xvfb (`make viewerdeps`); the lake's own Python-reader test (polars,
## pandas, pyarrow: `make pydeps`) and the MR damper's loops against scipy's
## Radau (scipy: `make pydeps`). Each fails when what it needs is missing.
.PHONY: test-external
test-external: pydeps
	$(CARGO) test $(CARGO_FLAGS) --test tests -- --ignored slurm:: report_html_renders_in_chromium \
	  recording_draws_in_the_rerun_viewer mr_loops_agree_with_scipy_radau
	$(CARGO) test $(CARGO_FLAGS) --lib -- --ignored python_reader

## A one-node Slurm cluster on this machine (root; no systemd), for the
## Slurm executor and its tests; state in $SUSPLAB_SLURM_DIR (/tmp/susplab-slurm).
slurm-up:
	tests/slurm/up.sh

slurm-down:
	tests/slurm/down.sh

bench:
	$(CARGO) bench --workspace --locked

fmt:
	$(CARGO) fmt --all

clean:
	rm -rf data/lake data/experiments data/claims data/slurm
