# wcmps: `make test` builds and tests everything on a fresh machine (it installs what is missing).
SHELL := /bin/bash
CARGO ?= cargo
CASE ?= cases/thesis-dam-break.yaml
OUT ?= runs/thesis-dam-break

.PHONY: all build test deps lint run clean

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

# Unit, validation and CLI tests, optimised (physics tests are too slow unoptimised).
test: build
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets -- -D warnings
	$(CARGO) test

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets -- -D warnings

# The main job: the thesis case (0 deg, instant gate, l0 = 0.01 m, 20 s).
run: build
	./target/release/wcmps run $(CASE) --out $(OUT)

clean:
	$(CARGO) clean
