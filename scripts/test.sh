#!/usr/bin/env bash
# The project's test command, and exactly what CI runs after scripts/setup.sh (.ci/run).
# The guide's chapter "Validation, tests and the soak" explains each stage and
# docs/performance.md gives its cost on a cold 2-core machine. In order:
#  1. formatting; clippy -D warnings over every target of the default build (features
#     `gui` and `record`), and over the library and the binary of the headless build
#     (--no-default-features: no explorer, no Rerun; the fuzz crate builds that library
#     too). The headless build's tests are not built: its code is the default build's
#     less the `gui` and `record` modules, and the two things only it does are functions
#     the default build's unit tests call (src/cli: no command, recordings refused);
#  2. one test build, the default features: every test, the explorer's included (kittest
#     snapshots on wgpu's software adapter, a real window under a private Xvfb that
#     tests/app_window.rs starts when DISPLAY is unset), the recordings', and
#     tests/docs.rs (the documents' links, nothing outside the repository, their
#     runnable blocks);
#  3. the API docs (`cargo doc`, warnings denied, from the clippy build's metadata) and
#     the user guide (`mdbook build docs/guide`);
#  4. `gearscope reproduce --quick` (figures and report under target/reproduce-quick), a
#     single-node Slurm cluster (scripts/slurm-test.sh, needs root), every fuzz target
#     for FUZZ_SECONDS (default 10 here: a smoke run; scripts/fuzz.sh alone defaults to
#     60) on an AFL++ build at AFL_OPT_LEVEL (default 1 here, 3 in scripts/fuzz.sh
#     alone), and the recording baselines (scripts/baselines.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
# winit and Mesa want a private runtime directory (mode 700); without one they warn.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/gearscope-xdg-$(id -u)}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
stage() { echo "test.sh: $1 (at ${SECONDS} s)" >&2; }
stage "fmt"
cargo fmt --check
stage "clippy, default build"
cargo clippy --locked --all-targets -- -D warnings
stage "clippy, headless build"
cargo clippy --locked --no-default-features --lib --bins -- -D warnings
stage "tests, default build"
cargo test --locked
stage "API docs"
RUSTDOCFLAGS="-D warnings" cargo doc --locked --no-deps
stage "user guide"
mdbook build docs/guide
# The binary `cargo test` just built (test profile, dev-dependency features unified):
# `cargo run` would rebuild rerun's and egui's crates with other feature sets.
target="${CARGO_TARGET_DIR:-target}"
out="$target/reproduce-quick"
stage "reproduce --quick"
"$target/debug/gearscope" reproduce --quick --out "$out"
grep -q "Verdicts:" "$out/report.md"
stage "Slurm"
GEARSCOPE="$target/debug/gearscope" bash scripts/slurm-test.sh
stage "fuzzing"
FUZZ_SECONDS="${FUZZ_SECONDS:-10}" AFL_OPT_LEVEL="${AFL_OPT_LEVEL:-1}" bash scripts/fuzz.sh
stage "baselines"
GEARSCOPE="$target/debug/gearscope" OUT_DIR="$target/baselines" bash scripts/baselines.sh
stage "done"
