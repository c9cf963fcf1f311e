#!/usr/bin/env bash
# Issue 19's scale figures, side by side with earlier builds:
#  - one CCP of 100 iterations on four_agent_4x4 (ccp_bench): the builds in
#    turn (each given, then this checkout's), ROUNDS rounds, so that all see
#    the same drift of a shared machine;
#  - the default `hush synthesize` (5 starts, 10,000 episodes) of
#    four_agent_crossing_7x7 with this checkout's build (and with the first
#    build given, first, when --crossing-both; not at all with --no-crossing).
# Each run prints /usr/bin/time's wall seconds and peak memory and, where
# perf is installed, the processor time and cycles it used: on a virtual
# machine whose host takes time away, cycles vary less than wall time.
#   bash bench/scale_bench.sh [--rounds N] [--crossing-both | --no-crossing] [EARLIER_BUILD_DIR ...]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=1
both=0
crossing_runs=1
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds=$2; shift 2 ;;
    --crossing-both) both=1; shift ;;
    --no-crossing) crossing_runs=0; shift ;;
    *) break ;;
  esac
done
builds=("$@" build)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

measure() {
  local perf=()
  if command -v perf >/dev/null; then
    perf=(perf stat -x, -e task-clock,cycles -o "$work/perf")
  fi
  /usr/bin/time -f "wall=%e s, maxrss=%M KB" "${perf[@]}" "$@" 2>&1 | tail -2
  if [ -f "$work/perf" ]; then
    awk -F, '/task-clock/ {printf "processor %.1f s, ", $1 / 1000} /cycles/ {printf "cycles %.3g\n", $1}' \
      "$work/perf"
    rm -f "$work/perf"
  fi
}

for ((r = 1; r <= rounds; ++r)); do
  for b in "${builds[@]}"; do
    echo "== round $r, $b: ccp_bench worlds/four_agent_4x4.yaml 100 --no-ipopt --fast-only 1"
    measure "$b/bench/ccp_bench" worlds/four_agent_4x4.yaml 100 --no-ipopt --fast-only 1
  done
done
crossing=(build)
if [ "$both" = 1 ] && [ $# -gt 0 ]; then crossing=("$1" build); fi
if [ "$crossing_runs" = 0 ]; then crossing=(); fi
for b in ${crossing[@]+"${crossing[@]}"}; do
  echo "== $b: hush synthesize worlds/four_agent_crossing_7x7.yaml (default)"
  measure "$b/app/hush" synthesize worlds/four_agent_crossing_7x7.yaml --out "$work/crossing" \
    --force --quiet
  python3 -c "import json,sys; t=json.load(open(sys.argv[1])); print('starts:', ', '.join('%s %.0f s' % (s['start'], s['seconds']) for s in t['starts']))" \
    "$work/crossing/timings.json"
done
