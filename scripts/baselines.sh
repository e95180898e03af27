#!/usr/bin/env bash
# Recordings as regression baselines (docs/guide/src/recordings.md):
# records the paper's three 237-rpm runs (p = 0, 0.2, 1; short: 0.1 s), verifies each
# with Rerun's own `rerun rrd verify`, checks that a second identical recording passes
# `rerun rrd compare` (ordered) and `gearscope compare`, and compares each run with its
# committed baseline in tests/baselines/ (`gearscope compare`, exit 1 on any difference).
#
#   bash scripts/baselines.sh            # check (what scripts/test.sh and docs/ci run)
#   bash scripts/baselines.sh --update   # rewrite the baselines after a deliberate change
#
# Environment: GEARSCOPE (the binary; default `gearscope` on PATH), RERUN (Rerun's CLI,
# 0.36.3; default /opt/gearscope-rerun/bin/rerun as scripts/setup.sh installs it, else
# `rerun` on PATH), OUT_DIR (where the new recordings go; default a temporary folder).
set -euo pipefail
cd "$(dirname "$0")/.."
GEARSCOPE="${GEARSCOPE:-gearscope}"
RERUN="${RERUN:-/opt/gearscope-rerun/bin/rerun}"
[ -x "$RERUN" ] || RERUN="$(command -v rerun || true)"
OUT_DIR="${OUT_DIR:-$(mktemp -d)}"
mkdir -p "$OUT_DIR"
update=0
[ "${1:-}" = "--update" ] && update=1
if [ -z "$RERUN" ]; then
  if [ "${CI:-}" = "true" ]; then
    echo "baselines.sh: Rerun's CLI not found (scripts/setup.sh installs it)" >&2
    exit 1
  fi
  echo "baselines.sh: Rerun's CLI not found: skipping rrd verify/compare (gearscope compare still runs)" >&2
fi
record() { # p out
  "$GEARSCOPE" record --speed 237 --breakage "$1" --duration 0.1 --analyze-from 0.05 \
    --out "$2" 2>/dev/null
}
SECONDS=0
for p in 0 0.2 1; do
  new="$OUT_DIR/p$p.rrd"
  record "$p" "$new"
  [ -n "$RERUN" ] && "$RERUN" rrd verify "$new"
  if [ "$update" = 1 ]; then
    cp "$new" "tests/baselines/p$p.rrd"
    echo "baselines.sh: updated tests/baselines/p$p.rrd"
  else
    "$GEARSCOPE" compare "tests/baselines/p$p.rrd" "$new"
  fi
done
# Determinism: the same command twice gives recordings equal by Rerun's ordered rules.
record 1 "$OUT_DIR/p1-again.rrd"
[ -n "$RERUN" ] && "$RERUN" rrd compare "$OUT_DIR/p1.rrd" "$OUT_DIR/p1-again.rrd"
"$GEARSCOPE" compare "$OUT_DIR/p1.rrd" "$OUT_DIR/p1-again.rrd" > /dev/null
echo "baselines.sh: all recordings verified and equal to their baselines (${SECONDS} s)"
