#!/usr/bin/env bash
# Runs the libFuzzer harnesses of a fuzz build (`make fuzz`; fuzz/README.md).
#
#   scripts/fuzz.sh BUILD_DIR [SECONDS_PER_HARNESS [HARNESS...]]
#
# Every harness listed in BUILD_DIR/fuzz/fuzzers.txt (or only those named)
# runs for SECONDS (default 600) on its working corpus BUILD_DIR/fuzz-corpus/NAME,
# which starts from the committed seeds (fuzz/corpus/NAME, the examples, the
# saved findings) and keeps what libFuzzer adds between runs. Environment:
#   FUZZ_JOBS     harnesses run at once (default 1; the machine's cores are shared)
#   FUZZ_TIMEOUT  seconds one input may take before it counts as a hang (default 10)
#   FUZZ_RSS_MB   memory one run may use before it counts as exhausting memory (default 2560)
#   FUZZ_MAX_LEN  largest input libFuzzer generates, in bytes (default 16384)
#   FUZZ_ARGS     extra libFuzzer flags
# Findings (crash-*, timeout-*, oom-*, leak-*) go to BUILD_DIR/fuzz-findings/NAME/;
# reproduce one with `BUILD_DIR/fuzz/surf2d_fuzz_NAME FILE`, fix it, and keep the
# file in fuzz/regressions/NAME/ (the ctest fuzz_replay.NAME replays it).
# Prints one line per harness (executions, coverage, findings) and exits 1 when
# any harness found something.
set -uo pipefail
build=${1:?usage: scripts/fuzz.sh BUILD_DIR [SECONDS [HARNESS...]]}
seconds=${2:-600}
shift $(( $# >= 2 ? 2 : 1 ))
list="$build/fuzz/fuzzers.txt"
[ -f "$list" ] || { echo "fuzz.sh: $list not found; build with 'make fuzz-build' first" >&2; exit 2; }
jobs=${FUZZ_JOBS:-1}
timeout=${FUZZ_TIMEOUT:-10}
rss=${FUZZ_RSS_MB:-2560}
max_len=${FUZZ_MAX_LEN:-16384}
build=$(cd "$build" && pwd)
logs="$build/fuzz-logs"
mkdir -p "$logs"

run_one() {  # name binary dict regressions seeds...
  local name=$1 bin=$2 dict=$3 regressions=$4
  shift 4
  local corpus="$build/fuzz-corpus/$name" findings="$build/fuzz-findings/$name" log="$logs/$name.log"
  mkdir -p "$corpus" "$findings"
  for s in "$@" "$regressions"; do
    if [ -d "$s" ]; then
      find "$s" -maxdepth 1 -type f ! -name '.*' -exec cp -n {} "$corpus/" \;
    elif [ -f "$s" ]; then
      cp -n "$s" "$corpus/"
    fi
  done
  # (-report_slow_units: an input is reported slow only where it would count as a hang)
  local args=(-max_total_time="$seconds" -timeout="$timeout" -report_slow_units="$timeout" -rss_limit_mb="$rss" -malloc_limit_mb="$rss"
              -max_len="$max_len" -print_final_stats=1 -artifact_prefix="$findings/")
  [ -n "$dict" ] && args+=(-dict="$dict")
  # shellcheck disable=SC2206
  args+=(${FUZZ_ARGS:-})
  (cd "$findings" && "$bin" "${args[@]}" "$corpus") >"$log" 2>&1
  local rc=$?
  local execs cov ft units found
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  units=$(find "$corpus" -type f | wc -l)
  found=$(find "$findings" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' -o -name 'slow-unit-*' \) | wc -l)
  local status=ok
  if [ $rc -ne 0 ] || [ "$found" -gt 0 ]; then status="FINDING (exit $rc; see $log)"; fi
  printf '%-14s %6ss  %10s execs  cov %6s  ft %6s  corpus %5s  findings %3s  %s\n' \
    "$name" "$seconds" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$units" "$found" "$status"
  [ "$status" = ok ]
}

selected=("$@")
ran=()
while IFS='|' read -r name bin dict regressions seeds; do
  [ -n "$name" ] || continue
  if [ ${#selected[@]} -gt 0 ] && [[ ! " ${selected[*]} " == *" $name "* ]]; then continue; fi
  ran+=("$name")
  rm -f "$logs/$name.rc"
  if [ ! -x "$bin" ]; then
    echo "fuzz.sh: $bin is not built" >&2
    echo 1 >"$logs/$name.rc"
    continue
  fi
  # shellcheck disable=SC2086
  { run_one "$name" "$bin" "$dict" "$regressions" $seeds; echo $? >"$logs/$name.rc"; } &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 1; done
done <"$list"
wait
failed=0
for name in "${ran[@]}"; do
  [ "$(cat "$logs/$name.rc" 2>/dev/null)" = 0 ] || failed=1
done
[ ${#ran[@]} -gt 0 ] || { echo "fuzz.sh: no harness matched '${selected[*]}'" >&2; exit 2; }
exit $failed
