#!/usr/bin/env bash
# Coverage-guided fuzzing (docs/guide/src/fuzzing.md): builds fuzz/ with `cargo afl` (AFL++ on
# stable Rust; install it once with `cargo install --locked cargo-afl --version 0.18.2`),
# runs every target of
# gearscope::fuzz::TARGETS for FUZZ_SECONDS (default 60) from its seed corpus in
# fuzz/corpus/TARGET, prints the executions per target and fails on any crash or hang,
# listing the inputs (copy them into fuzz/crashes/TARGET/, fix, and they become
# regression cases of tests/fuzz_corpus.rs).
#
#   bash scripts/fuzz.sh                      # every target, 60 s each
#   FUZZ_SECONDS=600 bash scripts/fuzz.sh csv # one target, longer
#
# Environment: FUZZ_SECONDS, FUZZ_OUT (AFL++'s output folder; default a temporary one),
# FUZZ_TARGET_DIR (the instrumented build; default /var/cache/gearscope-fuzz-target),
# AFL_OPT_LEVEL (cargo-afl's opt-level, default 3; scripts/test.sh's smoke run builds at 1:
# cargo-afl compiles with one codegen unit, and gearscope's step loop at 3 is most of the
# build).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-60}"
out="${FUZZ_OUT:-$(mktemp -d /tmp/gearscope-fuzz.XXXXXX)}"
export CARGO_TARGET_DIR="${FUZZ_TARGET_DIR:-/var/cache/gearscope-fuzz-target}"
targets=("$@")
[ "${#targets[@]}" -gt 0 ] || targets=(preset wav csv sweep_file fault_spec options)
command -v cargo-afl >/dev/null || {
  echo "fuzz.sh: cargo-afl not found: cargo install --locked cargo-afl --version 0.18.2" >&2
  exit 1
}
(cd fuzz && cargo afl build --release --locked)
bin="$CARGO_TARGET_DIR/release/gearscope-fuzz"
# No UI, no CPU-governor or core-pattern checks (a container may not allow them), and
# AFL++'s own crash handling (exit on a crash rather than waiting for a core dump).
export AFL_NO_UI=1 AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1
export AFL_QUIET=1 AFL_NO_AFFINITY=1
status=0
for t in "${targets[@]}"; do
  [ -d "fuzz/corpus/$t" ] || { echo "fuzz.sh: no corpus fuzz/corpus/$t" >&2; exit 1; }
  # The targets' scratch files (src/fuzz.rs) go to this run's folder: AFL++ kills its
  # target at the end of the run, and the file of the input then in flight stays.
  mkdir -p "$out/$t.tmp"
  TMPDIR="$out/$t.tmp" \
    cargo afl fuzz -i "fuzz/corpus/$t" -o "$out/$t" -V "$seconds" -- "$bin" "$t" > "$out/$t.log" 2>&1 \
    || { echo "fuzz.sh: afl-fuzz failed on $t:" >&2; tail -n 30 "$out/$t.log" >&2; exit 1; }
  stats="$out/$t/default/fuzzer_stats"
  execs="$(awk -F: '/^execs_done/ {gsub(/ /, "", $2); print $2}' "$stats")"
  crashes="$(find "$out/$t/default/crashes" -type f ! -name README.txt | wc -l)"
  hangs="$(find "$out/$t/default/hangs" -type f | wc -l)"
  echo "fuzz.sh: $t: $execs executions in ${seconds} s, $crashes crashes, $hangs hangs"
  if [ "$crashes" -gt 0 ] || [ "$hangs" -gt 0 ]; then
    find "$out/$t/default/crashes" "$out/$t/default/hangs" -type f ! -name README.txt >&2
    status=1
  fi
done
exit "$status"
