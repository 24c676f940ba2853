#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz for a bounded time each, from the committed seeds
# plus the corpus grown by earlier runs, and prints one line per target: executions, exec/s,
# corpus size, and the outcome (ok, or the crash / leak / timeout / out-of-memory / property
# failure libFuzzer reported, with the saved input). Exit code 1 when any target failed.
#
#   tests/fuzz/run_fuzzers.sh BUILD_DIR SECONDS_PER_TARGET [TARGET...]
#   tests/fuzz/run_fuzzers.sh --merge BUILD_DIR [TARGET...]
#
# BUILD_DIR is the fuzz preset's build folder (build/fuzz). Grown corpora, logs and crash
# inputs go to $MGCD_FUZZ_WORK (default BUILD_DIR/fuzz-work): keep it between runs to
# accumulate executions. --merge adds to tests/fuzz/corpus/<target> only the grown inputs that
# cover something the committed seeds do not (libFuzzer -merge=1): that is how the committed
# corpus stays small.
#
# Limits every run gets (docs/reliability.md): -timeout=10 (an input that runs 10 s is a hang),
# -rss_limit_mb=2048, -malloc_limit_mb=64 (no single allocation above 64 MiB from an input of at
# most -max_len bytes), leak detection on (ASan's default).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
targets_all=(scenario boxes_csv pairs_csv npy initial_csv lammps_data checkpoint pvd detect)

merge=0
if [ "${1:-}" = "--merge" ]; then merge=1; shift; fi
build="${1:?usage: run_fuzzers.sh [--merge] BUILD_DIR [SECONDS] [TARGET...]}"; shift
seconds=0
if [ "$merge" = 0 ]; then seconds="${1:?seconds per target}"; shift; fi
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${targets_all[@]}")
work="${MGCD_FUZZ_WORK:-$build/fuzz-work}"
mkdir -p "$work/artifacts"

max_len() {
  case "$1" in
    checkpoint) echo 16384 ;;
    detect|npy) echo 2048 ;;
    *) echo 4096 ;;
  esac
}
dict() {
  case "$1" in
    boxes_csv|pairs_csv|initial_csv) echo "$here/dict/csv.dict" ;;
    detect) echo "" ;;
    *) echo "$here/dict/$1.dict" ;;
  esac
}

failed=0
printf '%-12s %8s %12s %9s %7s  %s\n' target seconds executions "exec/s" corpus outcome
for t in "${targets[@]}"; do
  exe="$build/tests/fuzz/fuzz_$t"
  [ -x "$exe" ] || { echo "run_fuzzers: $exe is not built (cmake --build --preset fuzz)" >&2; exit 2; }
  mkdir -p "$work/corpus/$t"
  limits=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=64 -max_len="$(max_len "$t")")
  d="$(dict "$t")"
  [ -n "$d" ] && limits+=(-dict="$d")
  if [ "$merge" = 1 ]; then
    "$exe" -merge=1 "${limits[@]}" "$here/corpus/$t" "$work/corpus/$t" > "$work/$t.merge.log" 2>&1
    echo "$t: $(grep -o 'MERGE-OUTER: [0-9]* new files.*' "$work/$t.merge.log" | tail -1)"
    continue
  fi
  log="$work/$t.log"
  rc=0
  "$exe" "${limits[@]}" -max_total_time="$seconds" -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/$t-" "$work/corpus/$t" "$here/corpus/$t" > "$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
  corpus=$(find "$work/corpus/$t" -type f | wc -l)
  outcome=ok
  if [ "$rc" != 0 ]; then
    failed=1
    what=$(grep -m1 -o 'PROPERTY FAILED: .*\|runtime error: .*\|ERROR: AddressSanitizer: [a-z-]*\|ERROR: LeakSanitizer: [a-z ]*\|ERROR: libFuzzer: [a-z-]*' "$log" | head -1 | cut -c1-100 || true)
    input=$(grep -o 'Test unit written to .*' "$log" | tail -1 | sed 's/Test unit written to //' || true)
    outcome="FAILED (${what:-exit $rc}); input: ${input:-none}; log: $log"
  fi
  printf '%-12s %8s %12s %9s %7s  %s\n' "$t" "$seconds" "${execs:-?}" "${rate:-?}" "$corpus" "$outcome"
done
exit "$failed"
