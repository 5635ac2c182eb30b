#!/usr/bin/env bash
# Runs every libFuzzer binary of the fuzz build for a bounded time (`make fuzz` calls this).
#   tests/fuzz/run_fuzzers.sh BUILD_DIR SECONDS_PER_TARGET
# Each target starts from its committed seeds (tests/fuzz/corpus/<name>) and regression inputs
# (tests/fuzz/regressions/<name>) and keeps what it finds under BUILD_DIR/fuzz-corpus/<name>; a
# crash, leak, hang (10 s) or out-of-memory input is saved under BUILD_DIR/fuzz-artifacts/<name>/.
# Prints executions and executions per second per target; exits 1 if any target found something.
# FUZZ_SEED=N fixes libFuzzer's seed (CI: the same mutations each run, so a failure is the code's).
# FUZZ_JOBS=N runs N targets at a time (default: the number of cores).
set -uo pipefail
build=$1
seconds=$2
src=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$src/../.." && pwd)
cd "$root"  # mesh paths of fuzzed scenes resolve in the source tree
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$src/lsan.supp}  # third-party leaks only
jobs=${FUZZ_JOBS:-$(nproc)}
seed=()
[[ -n ${FUZZ_SEED:-} ]] && seed=(-seed="$FUZZ_SEED")

# One target: its log and exit status under BUILD_DIR/fuzz-artifacts/<name>/.
run_target() {
  local bin=$1 name=$2 out="$build/fuzz-artifacts/$2"
  local dirs=("$build/fuzz-corpus/$name" "$src/corpus/$name")
  [[ -d $src/regressions/$name ]] && dirs+=("$src/regressions/$name")
  timeout $((seconds + 120)) "$bin" "${seed[@]}" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$out/" "${dirs[@]}" \
    >"$out/log.txt" 2>&1
  echo $? >"$out/rc"
}

# FUZZ_JOBS targets at a time (default: one per core); each is single-threaded.
names=()
for bin in "$build"/bin/fuzz_*; do
  name=${bin##*/fuzz_}
  [[ $name == *_replay || $name == make_seeds ]] && continue
  names+=("$name")
  mkdir -p "$build/fuzz-corpus/$name" "$build/fuzz-artifacts/$name"
  rm -f "$build/fuzz-artifacts/$name/rc"
  while (($(jobs -rp | wc -l) >= jobs)); do wait -n; done
  run_target "$bin" "$name" &
done
wait

failed=0
total=0
printf '%-12s %12s %10s  %s\n' target executions exec/s result
for name in "${names[@]}"; do
  log="$build/fuzz-artifacts/$name/log.txt"
  rc=$(cat "$build/fuzz-artifacts/$name/rc" 2>/dev/null || echo "?")
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  total=$((total + ${runs:-0}))
  if [[ $rc == 0 ]]; then
    result=ok
  else
    failed=1
    found=$(ls "$build/fuzz-artifacts/$name" | grep -v -e '^log.txt$' -e '^rc$' | head -1)
    result="FOUND (exit $rc): $build/fuzz-artifacts/$name/$found; see $log"
  fi
  printf '%-12s %12s %10s  %s\n' "$name" "${runs:-?}" "${rate:-?}" "$result"
done
echo "total executions: $total"
if [[ $failed -ne 0 ]]; then
  echo "A target found an input that breaks its contract. Fix the code, then copy the input into"
  echo "tests/fuzz/regressions/<target>/ so that the test suite replays it (docs/fuzzing.md)."
fi
exit $failed
