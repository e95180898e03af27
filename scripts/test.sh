#!/usr/bin/env bash
# The project's test command (README "Tests"): format, lints, and every test, in the
# headless build (--no-default-features) and the default build.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --check
cargo clippy --locked --all-targets --no-default-features -- -D warnings
cargo test --locked --no-default-features
cargo clippy --locked --all-targets -- -D warnings
cargo test --locked
