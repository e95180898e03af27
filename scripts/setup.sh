#!/usr/bin/env bash
# Installs everything gearscope needs on a fresh Debian machine (idempotent): the system
# packages, Rerun's CLI, cargo-afl and mdbook.
# Rust 1.95 (rustup) is expected to be present: it is the project's only toolchain.
# The simulation core and headless commands need only the Rust toolchain and a C
# compiler; the display packages are for the desktop explorer under Xvfb.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
packages=(build-essential pkg-config ca-certificates xvfb mesa-vulkan-drivers libvulkan1 libegl1
  libegl-mesa0 libgl1-mesa-dri libxkbcommon-x11-0 libxkbcommon0 libx11-xcb1 libxcursor1
  libxrandr2 libxi6 x11-utils
  slurm-wlm munge)  # a single-node Slurm cluster for scripts/slurm-test.sh
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Rerun's CLI (`rerun rrd verify`, `rerun rrd compare`), the version of the SDK gearscope
# records with, in a virtual environment of its own: scripts/baselines.sh checks the
# recordings with it (a 160-MB wheel from PyPI).
RERUN_VENV="${RERUN_VENV:-/opt/gearscope-rerun}"
if ! "$RERUN_VENV/bin/rerun" --version 2>/dev/null | grep -q "0\.36\.3"; then
  if ! python3 -m venv --help >/dev/null 2>&1 || ! python3 -c "import ensurepip" 2>/dev/null; then
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq --no-install-recommends python3 python3-venv
  fi
  $SUDO python3 -m venv "$RERUN_VENV"
  $SUDO "$RERUN_VENV/bin/pip" install -q --disable-pip-version-check rerun-sdk==0.36.3
fi
"$RERUN_VENV/bin/rerun" --version
command -v cargo >/dev/null || { echo "setup.sh: cargo (Rust 1.95) not found; install it with rustup" >&2; exit 1; }
cargo --version
# AFL++ on stable Rust for the fuzzers (scripts/fuzz.sh, docs/guide/src/fuzzing.md): cargo-afl
# builds AFL++ 4.40c while it installs (≈ 1 min on 2 cores).
if ! cargo afl --version 2>/dev/null | grep -q "cargo-afl 0\.18\.2"; then
  cargo install --locked cargo-afl --version 0.18.2
fi
cargo afl --version
# mdBook for the user guide (docs/guide; scripts/test.sh builds it), without its
# `serve` and `watch` features (a web server and a file watcher the build does not need).
if ! mdbook --version 2>/dev/null | grep -q "v0\.5\.4"; then
  cargo install --locked mdbook --version 0.5.4 --no-default-features --features search
fi
mdbook --version
