#!/usr/bin/env bash
# The explorer's soak test (docs/guide/src/testing.md, "Soak"): a 10-minute session under Xvfb with
# --compare-healthy; resident memory after 2 and 10 min within 5 %, no frame interval
# over 100 ms after the first second; prints the figures. GEARSCOPE_SOAK_S shortens it.
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/gearscope-xdg-$(id -u)}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
cargo test --locked --release --test app_soak -- --ignored --nocapture
