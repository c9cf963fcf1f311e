#!/usr/bin/env bash
# Issue 19's scale figures, side by side with earlier builds, one after the
# other (run it on an otherwise idle machine):
#  - one CCP of 100 iterations on four_agent_4x4 (ccp_bench) with each build
#    given and with this checkout's;
#  - the default `hush synthesize` (5 starts, 10,000 episodes) of
#    four_agent_crossing_7x7 with this checkout's build, and with the first
#    build given when --crossing-both.
# Each line is followed by /usr/bin/time's wall seconds and peak memory.
#   bash bench/scale_bench.sh [--crossing-both] [EARLIER_BUILD_DIR ...]
set -euo pipefail
cd "$(dirname "$0")/.."
both=0
if [ "${1:-}" = --crossing-both ]; then
  both=1
  shift
fi
builds=("$@" build)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
T=(/usr/bin/time -f "wall=%e s, maxrss=%M KB")

for b in "${builds[@]}"; do
  echo "== $b: ccp_bench worlds/four_agent_4x4.yaml 100 --no-ipopt --fast-only 1"
  "${T[@]}" "$b/bench/ccp_bench" worlds/four_agent_4x4.yaml 100 --no-ipopt --fast-only 1 2>&1 | tail -2
done
crossing=(build)
if [ "$both" = 1 ] && [ $# -gt 0 ]; then crossing=("$1" build); fi
for b in "${crossing[@]}"; do
  echo "== $b: hush synthesize worlds/four_agent_crossing_7x7.yaml (default)"
  "${T[@]}" "$b/app/hush" synthesize worlds/four_agent_crossing_7x7.yaml --out "$work/crossing" \
    --force --quiet 2>&1 | tail -2
  python3 -c "import json,sys; t=json.load(open(sys.argv[1])); print('starts:', ', '.join('%s %.0f s' % (s['start'], s['seconds']) for s in t['starts']))" \
    "$work/crossing/timings.json"
done
