# wcmps: `make test` builds and tests everything on a fresh machine (it installs what is missing).
SHELL := /bin/bash
CARGO ?= cargo
CASE ?= cases/thesis-dam-break.yaml
OUT ?= runs/thesis-dam-break
CAMPAIGN ?= runs/thesis
CAMPAIGN_FILE ?= campaigns/thesis.yaml
REPORT ?= report
PYTHON ?= python3
VENV := .venv
VENV_STAMP := $(VENV)/.installed

.PHONY: all build test deps lint run clean venv report campaign convergence

all: build

# System packages the crate links against (HDF5 from issue 3 on); installed only when missing.
# `apt-get update` first: without it a fresh machine reports held broken packages.
deps:
	@if ! command -v pkg-config >/dev/null 2>&1 || ! pkg-config --exists hdf5 2>/dev/null; then \
	  echo "installing libhdf5-dev pkg-config"; \
	  (apt-get update -qq && apt-get install -y -qq libhdf5-dev pkg-config) || \
	    (sudo apt-get update -qq && sudo apt-get install -y -qq libhdf5-dev pkg-config); \
	fi

build: deps
	$(CARGO) build --release

# Format, clippy, then the unit, validation and CLI tests, optimised (physics tests are too slow
# unoptimised; Cargo.toml's [profile.test]), then post/tests (the report, and the docs' link
# checker). 14.8 min measured on 2 cores with the release rebuild (2026-12-24). The checks and their figures: docs/validation.md.
test: build
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets -- -D warnings
	$(CARGO) test
	$(MAKE) --no-print-directory venv
	$(VENV)/bin/python -m pytest -q post/tests

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets -- -D warnings

# No input may panic: random case files and --set values through the parser and the builder
# (tests/fuzz_config.rs; `make test` runs 2 000 of them). make fuzz FUZZ_CASES=N FUZZ_SEED=S
FUZZ_CASES ?= 100000
FUZZ_SEED ?= 0x5eed0007
.PHONY: fuzz
fuzz: deps
	WCMPS_FUZZ_CASES=$(FUZZ_CASES) WCMPS_FUZZ_SEED=$(FUZZ_SEED) \
	  $(CARGO) test --test fuzz_config random_case_files -- --nocapture

# One case: the thesis case (0 deg, instant gate, l0 = 0.01 m, 20 s) into $(OUT).
run: build
	./target/release/wcmps run $(CASE) --out $(OUT)

# The thesis's study: ten cases (slopes 0-24 deg x gate instant|lift, l0 = 0.01 m, 20 s) side by
# side into $(CAMPAIGN)/<case>/ with the manifest $(CAMPAIGN)/campaign.json, then the report.
# Resumable: after an interruption run it again; finished cases are skipped. See
# `wcmps campaign $(CAMPAIGN_FILE) --dry-run` for the cases and the estimated wall time, and
# docs/campaigns.md for campaign files, the report and Slurm.
campaign: build
	./target/release/wcmps campaign $(CAMPAIGN_FILE) --out $(CAMPAIGN)
	$(MAKE) report CAMPAIGN=$(CAMPAIGN)

# The resolution study: 0 and 24 deg x gate instant|lift x three schemes (WC-MPS with explicit and
# implicit viscosity, the semi-implicit pressure) at l0 = 0.02 ... 0.005 m, and the semi-implicit
# pressure alone at 0.0025 m, into runs/convergence, then its report (convergence, GCI, speed against
# error, the schemes against explicit viscosity) in report/convergence. 64 cases, an estimated 75 min
# on 2 cores (the four at 0.0025 m take 270-430 s each on one core).
# The water dam-break at three spacings (campaigns/water.yaml, about 2 min) runs into runs/water and
# goes in the same report against Martin & Moyce (any report takes it with WATER=runs/water).
# A failed case does not stop the others or the report (it says so); the exit status is the campaign's.
# CONVERGENCE=convergence-quick runs the study without its two finest spacings (48 cases, about 30 min);
# CONVERGENCE=convergence-semi-implicit the semi-implicit scheme alone to 0.0025 m (24 cases, 14.5 min).
CONVERGENCE ?= convergence
convergence: build
	-./target/release/wcmps campaign campaigns/water.yaml --out runs/water
	./target/release/wcmps campaign campaigns/$(CONVERGENCE).yaml --out runs/$(CONVERGENCE); rc=$$?; \
	  $(MAKE) --no-print-directory report CAMPAIGN=runs/$(CONVERGENCE) REPORT=report/$(CONVERGENCE) WATER=runs/water; \
	  exit $$rc

# The hard-case suite (issue 7, campaigns/hard.yaml: water impact to T = 8, 24 deg with the lifting
# gate, mu x 10, l0 = 0.02 m, a three-layer fill, 100 s on 6 deg, a gate ten times faster) in full
# into runs/hard (6 min 40 s measured on 2 cores), then its table of checks (`wcmps campaign runs/hard
# --check`, outflow volume included): the exit status is the checker's. Each case states what it
# expects (`expect: finish` by default, or `guard_stop`; `max_outflow:`, 0 by default): a guard's
# stop of a case expected to finish fails, so a suite that blew up is red.
# `make test` runs it at reduced size (tests/hard.rs). The cases and the checks: docs/hard-cases.md.
.PHONY: hard
hard: build
	./target/release/wcmps campaign campaigns/hard.yaml --out runs/hard; rc=$$?; \
	  ./target/release/wcmps campaign runs/hard --check || exit $$?; \
	  if [ $$rc -ne 0 ] && [ $$rc -ne 5 ]; then exit $$rc; fi

clean:
	$(CARGO) clean

# The post-processing package (post/) in a virtual environment at the repository root, installed
# once; reinstalled only when post/pyproject.toml changes.
venv: $(VENV_STAMP)

$(VENV_STAMP): post/pyproject.toml
	@if ! $(PYTHON) -c 'import ensurepip, venv' >/dev/null 2>&1; then \
	  echo "installing python3-venv"; \
	  (apt-get update -qq && apt-get install -y -qq python3-venv) || sudo apt-get install -y python3-venv; \
	fi
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q -e 'post[test]'
	touch $@

# The study's report (report/index.html) from a campaign folder: make report CAMPAIGN=runs/thesis
report: build venv
	MPLBACKEND=Agg VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow \
	  $(VENV)/bin/python -m wcmps_post report $(CAMPAIGN) --out $(REPORT) --wcmps ./target/release/wcmps $(if $(WATER),--water $(WATER))

# The flume in 3D beside the 2D model (issue 33): campaigns/flume-3d.yaml into runs/flume-3d (24
# cases at l0 = 0.02 and 0.01 m, about 40 min on 2 cores; resumable), then
# report/flume-3d/flume3d.html: the fronts and depth profiles of the three models, the table at 1,
# 5 and 20 s, and the 3D flow rendered off screen.
.PHONY: flume-3d
flume-3d: build venv
	./target/release/wcmps campaign campaigns/flume-3d.yaml --out runs/flume-3d
	MPLBACKEND=Agg $(VENV)/bin/python -m wcmps_post flume3d runs/flume-3d --out report/flume-3d

# The rest state side by side (issue 32): the still tank (cases/hydrostatic.yaml), water and syrup,
# under numerics.boundary thesis and extrapolated with the weakly-compressible pressure and thesis with
# the semi-implicit one (extrapolated has none), to 10 s into runs/rest (a run only where its folder is
# missing: delete runs/rest to rerun; about 75 s on 2 cores), then report/rest/rest.html: pressure
# against depth at 0, 1 and 10 s, the surface's drift, KE/PE.
.PHONY: rest
rest: build venv
	MPLBACKEND=Agg $(VENV)/bin/python -m wcmps_post rest runs/rest --out report/rest --wcmps ./target/release/wcmps
