#!/usr/bin/env bash
# Builds the libFuzzer targets (CMake preset `fuzz`: clang-14, ASan + UBSan) and runs every
# target for N seconds (default 60) on its seed corpus, then prints executions and findings per
# target. Findings (crash-*, leak-*, timeout-*, oom-*) are kept in build/fuzz/findings/<target>/;
# turn each into a file of tests/bad_inputs/ once fixed.
#   scripts/fuzz.sh [seconds] [target ...]      e.g. scripts/fuzz.sh 600 carmen_log_fuzzer
# Environment: FUZZ_JOBS (parallel targets, default 2), FUZZ_SKIP_BUILD=1 to reuse the build,
# FUZZ_RUNS=N to stop each target after N executions (the seconds stay a cap), e.g.
#   FUZZ_RUNS=1000000 scripts/fuzz.sh 1800      every target to a million executions
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
if [[ "${FUZZ_SKIP_BUILD:-0}" != 1 ]]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
fi
bin=build/fuzz/fuzz
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  for f in "$bin"/*_fuzzer; do targets+=("$(basename "$f")"); done
fi
run_one() {
  local target="$1" work="build/fuzz/work/$1" findings="build/fuzz/findings/$1"
  mkdir -p "$work/corpus" "$findings"
  # The seeds stay untouched; new inputs go to the work corpus (kept between runs).
  (cd "$work" && ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
     "$OLDPWD/$bin/$target" -max_total_time="$seconds" ${FUZZ_RUNS:+-runs="$FUZZ_RUNS"} \
     -rss_limit_mb=2048 -timeout=10 \
     -max_len=8192 -print_final_stats=1 -artifact_prefix="$OLDPWD/$findings/" \
     corpus "$OLDPWD/tests/fuzz/corpus/$target" >log.txt 2>&1) || true
}
jobs_max="${FUZZ_JOBS:-2}"
for target in "${targets[@]}"; do
  while [[ $(jobs -rp | wc -l) -ge $jobs_max ]]; do sleep 1; done
  echo "fuzzing $target for ${seconds}s ..."
  run_one "$target" &
done
wait
status=0
printf '%-24s %14s %9s\n' target executions findings
for target in "${targets[@]}"; do
  log="build/fuzz/work/$target/log.txt"
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  [[ -z "$execs" ]] && execs=$(grep -o '#[0-9]*' "$log" | tail -1 | tr -d '#' || true)
  found=$(find "build/fuzz/findings/$target" -type f | wc -l)
  printf '%-24s %14s %9s\n' "$target" "${execs:-?}" "$found"
  if [[ "$found" -gt 0 ]]; then
    status=1
    find "build/fuzz/findings/$target" -type f | sed 's/^/    /'
  fi
done
exit $status
