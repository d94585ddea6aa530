#!/usr/bin/env bash
# Runs the libFuzzer executables of the fuzz build (scripts/build.sh fuzz) for RUNS executions
# each, PARALLEL targets at a time, and prints a table per target: executions, wall seconds, rate,
# libFuzzer's final coverage (cov: edges, ft: features), corpus size and peak RSS. Not part of
# ctest or CI (minutes per target); the committed corpus is replayed there (basso_fuzz_tests).
#
# usage: scripts/fuzz.sh [RUNS] [TARGET...]     (default 1000000, every target)
# env:   TABLE_ONLY=1 prints the table of the runs already in OUT; BIN (the executables' folder, default build/fuzz/tests), PARALLEL (default 2), OUT (default build/fuzz/runs), MAX_TIME (seconds per target, 0 =
#        no limit: a target stopped by it shows fewer executions than RUNS)
#
# Each target starts from a copy of tests/fuzz/corpus/<target>/ in OUT/<target>/corpus (what
# libFuzzer adds stays there, never in the tree); a crash, hang (-timeout=10 s per input), leak
# or sanitizer report stops that target with exit != 0 and leaves OUT/<target>/crash-*: add it to
# tests/fuzz/corpus/<target>/ once fixed (replayed in ctest). Exits 1 when any target failed.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(gcode_linuxcnc gcode_grbl job_document multipart http_request picture mesh heightmap
           grbl_reply modbus_registers)
fi
out=${OUT:-build/fuzz/runs}
parallel=${PARALLEL:-2}
max_time=${MAX_TIME:-0}
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

run_one() {
  local t=$1 dir="$out/$1"
  local exe=${BIN:-build/fuzz/tests}/fuzz_$t
  [ -x "$exe" ] || { echo "fuzz.sh: $exe missing (scripts/build.sh fuzz)" >&2; return 2; }
  rm -rf "$dir" && mkdir -p "$dir/corpus"
  cp tests/fuzz/corpus/"$t"/* "$dir/corpus/"
  local start rc=0
  start=$(date +%s.%N)
  # In a subshell whose `times` then gives the fuzzer's CPU time (second line: children).
  (
    "$exe" -runs="$runs" -max_total_time="$max_time" -timeout=10 -print_final_stats=1 \
      -artifact_prefix="$dir/" "$dir/corpus" >"$dir/log" 2>&1 || echo $? >"$dir/rc"
    times >"$dir/times"
  )
  [ -f "$dir/rc" ] && rc=$(cat "$dir/rc")
  echo "$rc $(date +%s.%N) $start" >"$dir/status"
}

if [ -z "${TABLE_ONLY:-}" ]; then
  for t in "${targets[@]}"; do
    run_one "$t" &
    while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do sleep 1; done
  done
  wait
fi

failed=0
printf '| target | executions | wall s | CPU s | exec/s (wall) | cov | ft | corpus | peak RSS MB | result |\n'
printf '|---|---|---|---|---|---|---|---|---|---|\n'
for t in "${targets[@]}"; do
  dir="$out/$t"
  read -r rc end start <"$dir/status"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log")
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$dir/log")
  last=$(grep -E '^#[0-9]+' "$dir/log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\/[0-9a-zA-Z]*\).*/\1/p' <<<"$last")
  wall=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.0f", b - a }')
  rate=$(awk -v n="${execs:-0}" -v s="$wall" 'BEGIN { printf "%.0f", (s > 0 ? n / s : 0) }')
  # `times`' children line, "0m12.340s 0m0.560s": user + system.
  cpu=$([ -f "$dir/times" ] && awk 'NR == 2 { split($1, u, /[ms]/); split($2, k, /[ms]/); printf "%.1f", u[1] * 60 + u[2] + k[1] * 60 + k[2] }' "$dir/times" || true)
  result="ok"
  if [ "$rc" -ne 0 ]; then result="FAILED (exit $rc, $dir/log)"; failed=1; fi
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$t" "${execs:-?}" "$wall" "${cpu:-?}" "$rate" \
    "${cov:-?}" "${ft:-?}" "${corp:-?}" "${rss:-?}" "$result"
done
exit $failed
