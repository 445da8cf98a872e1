# susplab — common tasks. `make` runs the embedded default experiment.
CARGO ?= cargo
export CARGO_TARGET_DIR ?= $(HOME)/.cache/susplab-target
SUSPLAB = $(CARGO_TARGET_DIR)/release/susplab
PYTHON ?= python3

.PHONY: all run quick thesis thesis-published thesis-lag thesis-hysteresis thesis-check test pydeps bench clean build

all: run

build:
	$(CARGO) build --release -p susplab

## The embedded default experiment (experiments/quick.yaml).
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

## The reading notes' §7 criteria on the full reproduction's outputs.
thesis-check: thesis
	$(CARGO) test --release -p susplab --test tests -- --ignored thesis_check_full_run

## Python readers used by the test suite.
pydeps:
	@$(PYTHON) -c 'import polars, pandas, pyarrow' 2>/dev/null || \
	  $(PYTHON) -m pip install --quiet --disable-pip-version-check polars pandas pyarrow

## The whole test suite (unit, integration, Python readers).
test: pydeps
	$(CARGO) test --workspace

bench:
	$(CARGO) bench --workspace

clean:
	rm -rf data/lake data/experiments
