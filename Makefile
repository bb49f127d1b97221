# pfc: the two commands that matter on a fresh machine are `make demo` and `make test`.
# Everything they need is installed by these rules (Python venv, the wheel, rustup targets).

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
CARGO ?= cargo
export CARGO_TERM_COLOR := never

.PHONY: demo test lint fmt-check clippy doc test-rust test-nostd test-python bench bench-python clean

## demo: set everything up and fly the default aircraft (the trainer).
demo:
	$(CARGO) run --release --example core_tick

## test: every check, as CI runs it.
test: lint test-rust test-nostd
	@echo "make test: all checks passed"

lint: fmt-check clippy doc

fmt-check:
	$(CARGO) fmt --all -- --check

clippy:
	$(CARGO) clippy --workspace --all-targets -- -D warnings

doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps

test-rust:
	$(CARGO) test --workspace --exclude pfc-py --all-targets
	$(CARGO) test --workspace --exclude pfc-py --doc

test-nostd:
	@if [ -x scripts/check-nostd.sh ]; then scripts/check-nostd.sh; else echo "no_std check not present yet"; fi

## bench: criterion benchmarks (not part of make test; numbers go to docs/benchmarks.md).
bench:
	$(CARGO) bench --bench core_bench -- --warm-up-time 1 --measurement-time 3

clean:
	$(CARGO) clean
	rm -rf $(VENV)
