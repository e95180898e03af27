#!/usr/bin/env bash
# The project's test command (README "Tests"): format, lints, every test in the headless
# build (--no-default-features) and the default build, and a quick reproduction of the
# paper (`gearscope reproduce --quick`, figures and report under target/reproduce-quick).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --check
cargo clippy --locked --all-targets --no-default-features -- -D warnings
cargo test --locked --no-default-features
cargo clippy --locked --all-targets -- -D warnings
cargo test --locked
out="${CARGO_TARGET_DIR:-target}/reproduce-quick"
cargo run --locked --profile test -- reproduce --quick --out "$out"
grep -q "Verdicts:" "$out/report.md"
