#!/usr/bin/env bash
# Physics against grid on every world given (default: the shipped worlds but
# four_agent_4x4, whose run takes about 20 minutes, and this folder's own: a
# pond crossing, a bridge, a dead-end arm): one `hush run` each into
# OUT/<world>, then the table of bench/agreement/table.py.
# Usage: bench/agreement/run.sh [--hush PATH] [--out DIR] [--episodes N] [WORLD...]
set -euo pipefail
cd "$(dirname "$0")/../.."
hush=build/app/hush
out=$(mktemp -d)
episodes=300
while [ $# -gt 0 ]; do
  case "$1" in
    --hush) hush=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --episodes) episodes=$2; shift 2 ;;
    *) break ;;
  esac
done
worlds=("$@")
if [ ${#worlds[@]} -eq 0 ]; then
  worlds=(worlds/paper_two_agent.yaml worlds/paper_three_agent.yaml worlds/long_valley.yaml
          worlds/paper_three_agent_5x5.yaml worlds/paper_two_agent_continuous.yaml
          worlds/lake_bridge.yaml worlds/ridge_crossing.yaml bench/agreement/*.yaml)
fi
mkdir -p "$out"
runs=()
for world in "${worlds[@]}"; do
  name=$(basename "$world" .yaml)
  "$hush" run "$world" --out "$out/$name" --physics-episodes "$episodes" --quiet >&2
  runs+=("$out/$name")
done
python3 bench/agreement/table.py "${runs[@]}"
