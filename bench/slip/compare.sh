#!/usr/bin/env bash
# Physics against grid success of the baseline with full communication, 500
# episodes, for the worlds of the slip comparison (bench/RESULTS.md, "One
# slip"): bash bench/slip/compare.sh BEFORE_HUSH AFTER_HUSH
set -euo pipefail
before=$1 after=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# lake_bridge without its `slip: 0.05` line: calibrated by default.
grep -v '^  slip: 0.05' "$root/worlds/lake_bridge.yaml" > "$scratch/lake_bridge_calibrated.yaml"
worlds=("$here/dead_end_arms.yaml" "$here/dead_end_arms_grid.yaml"
        "$root/worlds/paper_two_agent_continuous.yaml" "$root/worlds/lake_bridge.yaml"
        "$scratch/lake_bridge_calibrated.yaml" "$root/worlds/paper_two_agent.yaml")
for world in "${worlds[@]}"; do
  for side in before after; do
    hush=$before
    [ "$side" = after ] && hush=$after
    HUSH_CACHE_DIR="$scratch/cache" "$hush" evaluate "$world" --policy baseline --comm full \
        --episodes 500 --quiet > "$scratch/out.txt" 2> /dev/null
    printf '%-28s %-6s %s | %s\n' "$(basename "$world" .yaml)" "$side" \
        "$(grep '^success' "$scratch/out.txt" | cut -c32-)" \
        "$(grep '^stuck' "$scratch/out.txt" | cut -c32-58)"
  done
done
