# pfc: the two commands that matter on a fresh machine are `make demo` and `make test`.
# Everything they need is installed by these rules: the Python virtual environment, the wheel
# (`pip install .`, which fetches maturin), the extras, and the rustup target of the no_std check.

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
CARGO ?= cargo
# The wheel builds in its own target dir so that maturin's PYO3_BUILD_EXTENSION_MODULE and plain
# cargo do not rebuild pyo3 back and forth.
PY_TARGET := $(CURDIR)/target/py
export CARGO_TERM_COLOR := never

.PHONY: demo test lint check-imports fmt-check clippy doc test-rust test-determinism test-nostd test-python \
	venv install-cli install-dev bench bench-python pictures validate soak fuzz fuzz-smoke fuzz-install test-fuzz test-bevy bevy-checks bench-bevy bevy-screenshot clean

## demo: set everything up and fly the default aircraft (the trainer): takeoff, climb, 180° turn.
demo: install-cli
	$(VENV)/bin/pfc fly --plot flight.png --csv flight.csv

## test: every check, as CI runs it.
test: lint test-rust test-determinism test-nostd test-fuzz test-bevy test-python
	@echo "make test: all checks passed"

lint: check-imports fmt-check clippy doc

## check-imports: no import cycle between the modules of any crate (ARCHITECTURE.md); the checker's
## own self-test first.
check-imports:
	$(PYTHON) scripts/check_imports.py --self-test
	$(PYTHON) scripts/check_imports.py

fmt-check:
	$(CARGO) fmt --all -- --check

clippy:
	$(CARGO) clippy --workspace --all-targets -- -D warnings

doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps

## test-rust: every Rust test and doctest, then the own_scene example (a rapier scene of your own
## flying 60 s; it exits non-zero if the altitude drifts). The dev profile runs it in about 0.1 s
## (deps at opt-level 2) and reuses the test build, so no release build is needed.
## The snapshot-bytes test needs the `serde` feature: it builds rapier once more with
## `serde-serialize` (about 3.5 min on a cold target, seconds once warm).
test-rust:
	$(CARGO) test --workspace --exclude pfc-py --all-targets
	$(CARGO) test --workspace --exclude pfc-py --doc
	$(CARGO) test -p pfc --features serde --test rapier_snapshot_bytes
	$(CARGO) run --example own_scene

## Bit-identical replays under rapier's enhanced-determinism, with a golden digest. Separate
## target dir: the feature rebuilds rapier and nalgebra with libm.
test-determinism:
	$(CARGO) test -p pfc --features enhanced-determinism --test rapier_determinism --target-dir target/det

test-nostd:
	scripts/check-nostd.sh

$(VPY):
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install --quiet --upgrade pip

venv: $(VPY)

install-cli: $(VPY)
	CARGO_TARGET_DIR=$(PY_TARGET) $(VPY) -m pip install --quiet ".[cli]"

install-dev: $(VPY)
	CARGO_TARGET_DIR=$(PY_TARGET) $(VPY) -m pip install --quiet ".[dev]"

## The Python suite runs against the wheel that `pip install .` built and installed. The `dev` extra
## brings Ray for tests/python/test_ray.py (a 2-node Ray cluster on this machine, about 75 s under
## load); installing Ray adds about 13 s and 263 MB to the venv.
test-python: install-dev
	$(VPY) -m pytest -q -p no:cacheprovider tests/python
	$(VPY) -m mypy.stubtest pfc

## test-rl: the learners' doors, in a venv of their own (target/rl-venv) with the `rl` extra: torch,
## stable-baselines3 and ray[rllib]: 6.3 GB installed (torch's CUDA wheels from PyPI), too big for
## `make test`. A first run took 9 min on the shared 2 cores: about 5 of install, then the tests.
## The SB3 contract test (skipped in make test), PPO from SB3 for 20 000 steps through
## pfc.gym.sb3.Sb3VecEnv, then one RLlib PPO iteration on the vector entry point.
.PHONY: test-rl
RL_VENV := target/rl-venv
test-rl:
	test -x $(RL_VENV)/bin/python || $(PYTHON) -m venv $(RL_VENV)
	CARGO_TARGET_DIR=$(PY_TARGET) $(RL_VENV)/bin/python -m pip install --quiet ".[rl,dev]"
	$(RL_VENV)/bin/python -m pytest -q -p no:cacheprovider -rs tests/python/test_gym_sb3.py
	$(RL_VENV)/bin/python examples/python/train_sb3.py --steps 20000
	$(RL_VENV)/bin/python examples/python/train_rllib.py --iterations 1

## pictures: regenerate the figures in docs/ from the installed wheel (docs/chase.png needs the gym extra, in dev).
pictures: install-dev
	cd docs && ../$(VENV)/bin/pfc fly --plot flight.png --csv /dev/null > /dev/null
	cd docs && ../$(VENV)/bin/pfc polar --plot polar.png > /dev/null
	$(VPY) scripts/chase_png.py docs/chase.png > /dev/null

## validate: fly the trainer beside JSBSim's c172p (the `jsbsim` wheel of the dev extra) and the
## Cessna 172P handbook, and write docs/validation.md and its plots (docs/validation/*.png). About
## 10 s of flying on an idle machine once the wheel is built; tests/python/test_validation.py checks
## the same numbers.
validate: install-dev
	$(VPY) scripts/validate.py

## bench: criterion benchmarks (not part of make test; numbers go to docs/benchmarks.md).
bench:
	$(CARGO) bench --bench core_bench -- --warm-up-time 1 --measurement-time 3
	$(CARGO) bench --bench rapier_bench -- --warm-up-time 1 --measurement-time 3

## soak: a Fleet of 4096 trainers for 10⁷ aircraft-steps with faults injected between steps
## (teleports, NaN and 1e30 velocities and spins, resets, snapshot/restore, engine failures in a
## companion Sim); fails on any non-finite output, a fault not refused cleanly, or RSS growth past
## its bound (scripts/soak.py). Not part of make test: about 60 s on the 2-core machine under load
## (tests/python/test_soak.py runs the same code for 10⁵ aircraft-steps). Figures: docs/reliability.md.
soak: install-dev
	$(VPY) scripts/soak.py --aircraft 4096 --aircraft-steps 1e7

## bench-python: pfc against JSBSim, side by side, in its own virtual environment.
bench-python:
	$(PYTHON) benches/python/bench_vs_jsbsim.py

## fuzz: coverage-guided fuzzing (libFuzzer through cargo-fuzz, nightly), each target of
## crates/pfc-fuzz in turn for FUZZ_SECONDS, adding what finds new coverage to fuzz/corpus/<target>/
## (minimize it before committing, `cargo +nightly fuzz cmin <target>`, to at most 40 inputs a
## target). A crash lands in fuzz/artifacts/<target>/: fix it, copy it to
## fuzz/regressions/<target>/ (the stable corpus test replays both folders). Not part of make test.
## fuzz-smoke: each target for FUZZ_SMOKE_SECONDS, starting from a copy of the committed corpus, so
## the tree stays as it is.
##
## --sanitizer none: pfc-core and pfc-rapier are #![forbid(unsafe_code)] (and so is pfc-fuzz), so
## the memory errors AddressSanitizer finds cannot start in pfc's code; what the fuzzer hunts is
## panics and broken properties, and without ASan's instrumentation it runs more inputs a second.
## --debug-assertions: overflow checks, slice bounds and pfc's own debug_asserts (the tick's SafeNum
## check, the flight body's mass check) fire as crashes.
FUZZ_TARGETS := toml_definition model_step signal_decode world_ops
FUZZ_SECONDS ?= 1800
FUZZ_SMOKE_SECONDS ?= 30
FUZZ := $(CARGO) +nightly fuzz
FUZZ_BUILD_FLAGS := --sanitizer none --debug-assertions
# A hang is an input that runs for more than 20 s; 8 KiB holds the largest preset's TOML (2.8 KiB)
# with room for the fuzzer to grow it.
FUZZ_RUN_FLAGS := -timeout=20 -max_len=8192

fuzz-install:
	@$(CARGO) fuzz --version >/dev/null 2>&1 || $(CARGO) install cargo-fuzz --locked

fuzz: fuzz-install
	$(FUZZ) build $(FUZZ_BUILD_FLAGS)
	set -e; for t in $(FUZZ_TARGETS); do \
		mkdir -p fuzz/corpus/$$t fuzz/regressions/$$t; \
		$(FUZZ) run $(FUZZ_BUILD_FLAGS) $$t fuzz/corpus/$$t fuzz/regressions/$$t -- \
			$(FUZZ_RUN_FLAGS) -max_total_time=$(FUZZ_SECONDS); \
	done

## test-fuzz (in make test): fuzz-smoke where a nightly toolchain exists; rustup's servers are out
## of reach here, so without nightly it says so and leaves the corpus to the stable replay test
## (crates/pfc-fuzz/tests/corpus.rs, in test-rust). Costs about 3.5 min of nightly build on a cold
## tree, then 4 × FUZZ_SMOKE_SECONDS.
test-fuzz:
	@if rustup toolchain list 2>/dev/null | grep -q '^nightly'; then \
		$(MAKE) --no-print-directory fuzz-smoke; \
	else \
		echo "test-fuzz: no nightly toolchain, so no fuzzing; the corpus replays on stable in test-rust"; \
	fi

fuzz-smoke: fuzz-install
	$(FUZZ) build $(FUZZ_BUILD_FLAGS)
	set -e; tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; \
	for t in $(FUZZ_TARGETS); do \
		mkdir -p "$$tmp/$$t" fuzz/regressions/$$t; \
		cp fuzz/corpus/$$t/* "$$tmp/$$t/"; \
		$(FUZZ) run $(FUZZ_BUILD_FLAGS) $$t "$$tmp/$$t" fuzz/regressions/$$t -- \
			$(FUZZ_RUN_FLAGS) -max_total_time=$(FUZZ_SMOKE_SECONDS); \
	done

## test-bevy (in make test): crates/pfc-bevy, the Bevy plugin on bevy_rapier3d, its own workspace
## (like fuzz/). bevy 0.20 declares rust-version 1.97.1, newer than this machine's stable
## toolchain, so until stable Rust 1.97.1 is the machine's toolchain it builds on nightly with
## --ignore-rust-version, in its own target dir (target/bevy). Where no nightly toolchain exists it
## says so and skips. fmt, clippy -D warnings, the headless tests, the docs, the README's quick
## start (examples/quick_start.rs), and the bevy_fly example checked (clippy, no render build) with
## the `render` feature, which also checks PfcDebugPlugin (`debug-gizmos`). Measured on a cold
## target/bevy with the shared 2 cores at load average 7-14: the test build 21 min (10.4 min of
## CPU), clippy 1.5 min, the example's render stack checked 5 min (4.5 min of CPU); warm, 7 s.
BEVY_DIR := crates/pfc-bevy
BEVY_CARGO := $(CARGO) +nightly
BEVY_FLAGS := --ignore-rust-version --target-dir $(CURDIR)/target/bevy
test-bevy:
	@if rustup toolchain list 2>/dev/null | grep -q '^nightly'; then \
		$(MAKE) --no-print-directory bevy-checks; \
	else \
		echo "test-bevy: no nightly toolchain (bevy 0.20 needs rust 1.97.1), so crates/pfc-bevy is not built"; \
	fi

bevy-checks:
	cd $(BEVY_DIR) && $(BEVY_CARGO) fmt -- --check
	cd $(BEVY_DIR) && $(BEVY_CARGO) clippy $(BEVY_FLAGS) --all-targets -- -D warnings
	cd $(BEVY_DIR) && $(BEVY_CARGO) test $(BEVY_FLAGS)
	cd $(BEVY_DIR) && RUSTDOCFLAGS="-D warnings" $(BEVY_CARGO) doc $(BEVY_FLAGS) --no-deps
	cd $(BEVY_DIR) && $(BEVY_CARGO) run $(BEVY_FLAGS) --example quick_start
	cd $(BEVY_DIR) && $(BEVY_CARGO) clippy $(BEVY_FLAGS) --example bevy_fly --features render -- -D warnings

## bench-bevy: the plugin against pfc-rapier's World at 256 aircraft (numbers in docs/benchmarks.md).
## BEVY_BENCH_PROFILE=bench (the default, as the recorded numbers) builds Bevy once more in release
## (6 min of wall time on the shared 2 cores, into target/bevy/release); BEVY_BENCH_PROFILE=dev
## reuses test-bevy's build.
BEVY_BENCH_PROFILE ?= bench
bench-bevy:
	cd $(BEVY_DIR) && $(BEVY_CARGO) bench $(BEVY_FLAGS) --profile $(BEVY_BENCH_PROFILE) --bench plugin_bench -- --warm-up-time 1 --measurement-time 5

## bevy-screenshot: docs/bevy.png, a frame of the bevy_fly example (the trainer rolling at full
## throttle after BEVY_SHOT_SECONDS) under Xvfb with Mesa's software Vulkan (Debian's `xvfb` and
## `mesa-vulkan-drivers`, installed here with apt-get when missing). The full render build; not
## part of make test.
BEVY_SHOT_SECONDS ?= 6
bevy-screenshot:
	command -v xvfb-run >/dev/null || (apt-get update && apt-get install -y xvfb mesa-vulkan-drivers)
	cd $(BEVY_DIR) && $(BEVY_CARGO) build $(BEVY_FLAGS) --example bevy_fly --features render
	xvfb-run -a -s "-screen 0 1280x720x24" env WGPU_BACKEND=vulkan \
		$(CURDIR)/target/bevy/debug/examples/bevy_fly --screenshot $(CURDIR)/docs/bevy.png --seconds $(BEVY_SHOT_SECONDS)

clean:
	$(CARGO) clean
	rm -rf $(VENV)
