#!/usr/bin/env bash
# Remakes the pictures in docs/images/ with this checkout's hush: a run of the
# default world (its page, a heatmap, the success plot), a frame of a
# three-robot video with its imagined teammates, and a small sweep (its page),
# the pages screenshotted by headless Chromium with their videos playing.
#
#   bash scripts/screenshots.sh [BUILD_DIR]     (default build/, made by scripts/build.sh)
#
# Installs Debian's chromium when it is missing (as scripts/install-deps.sh
# installs the rest). Writes docs/images/ only; its scratch work is a temporary
# directory, removed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
hush="$build/app/hush"
if [ ! -x "$hush" ]; then
  echo "screenshots: $hush not found: run scripts/build.sh first" >&2
  exit 2
fi
if ! command -v chromium >/dev/null; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends chromium
fi
python=/usr/bin/python3  # Debian's, whatever python3 is first on PATH
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
images=docs/images
mkdir -p "$images"

# A page as Chromium shows it, its videos autoplaying for 4 s of page time.
screenshot() {  # url png width height
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$work/chrome" --autoplay-policy=no-user-gesture-required \
    --hide-scrollbars --virtual-time-budget=4000 --window-size="$3,$4" \
    --screenshot="$2" "$1" 2>/dev/null
  echo "screenshots: $2"
}

echo "screenshots: hush run worlds/paper_two_agent.yaml"
"$hush" run worlds/paper_two_agent.yaml --out "$work/run" --quiet
screenshot "file://$work/run/index.html" "$images/run_index.png" 1400 2400
cp "$work/run/heatmap_pi_MD_robot1_grid.png" "$work/run/heatmap_pi_MD_robot1_physics.png" \
  "$work/run/plot_success_vs_q.png" "$images/"

echo "screenshots: hush run worlds/paper_three_agent.yaml (one video)"
"$hush" run worlds/paper_three_agent.yaml --out "$work/three" --quiet --videos one \
  --physics-episodes 50
# A frame a third into the first recorded episode without communication:
# the robots apart, each with its imagined teammates.
read -r episode frame < <("$python" - "$work/three" <<'PY'
import json, pathlib, sys
for path in sorted(pathlib.Path(sys.argv[1]).glob("record_*.json")):
    saved = json.loads(path.read_text())
    if saved["communication"] == "none":
        frames = saved["record"]["frame_count"]
        print(path.stem.split("_")[1], frames // 3)
        break
PY
)
"$hush" render "$work/three" --episode "$episode" --frame "$frame" --out "$work/still" >/dev/null
cp "$work"/still/*_frame"$frame".png "$images/video_frame_three_robots.png"
cp "$work/run/video_pi_MD_none.png" "$images/video_pi_MD_none.png"

echo "screenshots: hush sweep (beta and link)"
cat > "$work/sweep.yaml" <<YAML
name: screenshot
description: pi_MD's success against beta and q on the paper's two-robot map.
worlds: [$PWD/worlds/paper_two_agent.yaml]
episodes: 200
vary:
  policy: [baseline, min_dependency]
  correlation_weight: [0.1, 0.2, 0.4]
  comm: [none, "bernoulli:0.5", full]
YAML
"$hush" sweep "$work/sweep.yaml" --out "$work/sweep" --quiet
screenshot "file://$work/sweep/results/index.html" "$images/sweep_index.png" 1400 1800
echo "screenshots: done"
