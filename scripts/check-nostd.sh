#!/usr/bin/env bash
# Prove that pfc-core builds, links and runs without std.
#
# 1. Host staticlib: crates/nostd-check is a #![no_std] staticlib with its own panic handler and
#    allocator that validates an aircraft and runs one tick. It needs no extra target, so it always
#    runs. Where a C compiler exists, the library is linked into a tiny C program and run.
# 2. Bare-metal: pfc-core for thumbv7em-none-eabihf, which has no std at all, so any std use in the
#    core (even through a dependency) fails here. Skipped, with the reason, when the target cannot be
#    installed.
#
# Exits non-zero on any real build or run failure.
set -euo pipefail

cd "$(dirname "$0")/.."
THUMB=thumbv7em-none-eabihf

echo "== no_std staticlib (host)"
cargo build --manifest-path crates/nostd-check/Cargo.toml --target-dir target/nostd-check

if command -v cc >/dev/null 2>&1; then
    echo "== running the staticlib from C"
    probe="target/nostd-check/probe"
    cc crates/nostd-check/probe.c target/nostd-check/debug/libnostd_check.a -lm -o "$probe"
    "$probe"
else
    echo "== no C compiler (cc) found: the staticlib was built and linked by cargo but not run"
fi

echo "== pfc-core for $THUMB"
thumb_ok=1
if ! command -v rustup >/dev/null 2>&1; then
    echo "SKIPPED the $THUMB build: rustup is not installed, so the target cannot be added."
    thumb_ok=0
elif ! rustup target add "$THUMB"; then
    echo "SKIPPED the $THUMB build: 'rustup target add $THUMB' failed (offline, or no rustup" \
        "toolchain). The host staticlib check above still ran."
    thumb_ok=0
fi
if [ "$thumb_ok" = 1 ]; then
    cargo build -p pfc-core --no-default-features --features libm --target "$THUMB"
fi

echo "== no_std checks passed"
