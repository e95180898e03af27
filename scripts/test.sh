#!/usr/bin/env bash
# The project's test command (README "Tests"): format, lints, every test in the headless
# build (--no-default-features) and the default build (which adds the explorer's tests:
# kittest snapshots on wgpu's software adapter, and a real window under a private Xvfb
# that tests/app_window.rs starts when DISPLAY is unset), and a quick reproduction of the
# paper (`gearscope reproduce --quick`, figures and report under target/reproduce-quick),
# and the recording baselines (scripts/baselines.sh: rrd verify, deterministic recordings,
# `gearscope compare` with tests/baselines/), and the Slurm test (scripts/slurm-test.sh:
# a single-node cluster runs the README's job array and merge; needs root), and every
# fuzz target for 60 s (scripts/fuzz.sh: AFL++, an instrumented build of the core without
# the gui and record features, in its own target directory). `cargo test` also replays
# the fuzzers' corpus and past crashes. The headless run has neither the explorer nor
# Rerun (`--no-default-features`); the recording tests run in the default one.
set -euo pipefail
cd "$(dirname "$0")/.."
# winit and Mesa want a private runtime directory (mode 700); without one they warn.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/gearscope-xdg-$(id -u)}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
cargo fmt --check
cargo clippy --locked --all-targets --no-default-features -- -D warnings
cargo test --locked --no-default-features
cargo clippy --locked --all-targets -- -D warnings
cargo test --locked
# The binary `cargo test` just built (test profile, dev-dependency features unified):
# `cargo run` would rebuild rerun's and egui's crates with other feature sets.
target="${CARGO_TARGET_DIR:-target}"
out="$target/reproduce-quick"
"$target/debug/gearscope" reproduce --quick --out "$out"
grep -q "Verdicts:" "$out/report.md"
GEARSCOPE="$target/debug/gearscope" OUT_DIR="$target/baselines" bash scripts/baselines.sh
GEARSCOPE="$target/debug/gearscope" bash scripts/slurm-test.sh
bash scripts/fuzz.sh
